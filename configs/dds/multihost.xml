<?xml version="1.0" encoding="UTF-8" ?>
<!--
  teleprog DDS profile for real deployments across hosts (station, link gateway and workcell on
  different machines). Discovery by unicast to the initial peers listed below: replace the
  addresses with the hosts of your deployment, and restrict interfaceWhiteList to the interface
  that faces them. Same QoS as loopback.xml. Never used by tests or the demo.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>teleprog_multihost_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>192.0.2.10</address> <!-- this host on the deployment network -->
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="teleprog_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>teleprog_multihost_udp</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <!-- one locator per peer host (documentation addresses, RFC 5737) -->
            <locator><udpv4><address>192.0.2.10</address></udpv4></locator>
            <locator><udpv4><address>192.0.2.20</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="teleprog_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <!-- Payloads are allocated at their real size: the IDL maxima (a stream of 128 commands)
           are far above what a history slot usually holds. -->
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_writer>

    <data_reader profile_name="teleprog_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
