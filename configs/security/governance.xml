<?xml version="1.0" encoding="UTF-8"?>
<!--
  teleprog DDS Security governance (OMG DDS Security 1.1, Fast DDS 2.9 built-in
  Access-Permissions plugin). One rule for every domain the executables may use (0-232, the
  range of their domain flags) and every teleprog topic:
   - no unauthenticated participant joins (allow_unauthenticated_participants false,
     join access control on): a participant without a certificate of this deployment's CA
     never discovers, reads or writes anything;
   - discovery and liveliness of teleprog endpoints are encrypted (topic names and QoS are not
     readable on the wire), and so are every sample's submessages and payload
     (metadata_protection_kind, data_protection_kind ENCRYPT: AES-GCM);
   - read and write access are checked against each participant's signed permissions.
  scripts/make-certs signs this file with the test CA into DIR/governance.p7s (S/MIME, the
  form the plugin reads). A real deployment signs it with its own permissions CA.
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>teleprog/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
