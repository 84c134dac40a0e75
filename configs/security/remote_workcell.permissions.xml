<?xml version="1.0" encoding="UTF-8"?>
<!--
  DDS Security permissions of remote_workcell: the remote site (domain B): publishes the downlink, reads the uplink and the link's statistics.
  Everything else is denied. scripts/make-certs replaces @SUBJECT_NAME@ with the subject of
  remote_workcell's certificate in RFC 2253 order (openssl x509 -noout -subject -nameopt RFC2253; any
  other order fails silently) and signs the result with the permissions CA into
  DIR/remote_workcell.permissions.p7s. Validity: narrow it in a real deployment.
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="remote_workcell">
      <subject_name>@SUBJECT_NAME@</subject_name>
      <validity>
        <not_before>2020-01-01T00:00:00</not_before>
        <not_after>2100-01-01T00:00:00</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
        <publish>
          <topics>
            <topic>teleprog/CommandStatus</topic>
            <topic>teleprog/WorkcellState</topic>
            <topic>teleprog/EnvironmentUpdate</topic>
            <topic>teleprog/Alert</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>teleprog/CommandStream</topic>
            <topic>teleprog/OperatorControl</topic>
            <topic>teleprog/LinkStatistics</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
