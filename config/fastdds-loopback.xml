<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Fast DDS profile for ROS 2 peers (rmw_fastrtps_cpp) in the tests and on a dev
     machine: one UDPv4 transport on 127.0.0.1, no shared memory, no multicast, discovery by
     unicast to 127.0.0.1 (ports follow the RTPS formula), so it finds config/cyclonedds-loopback.xml
     participants and nothing leaves loopback. Jazzy (Fast DDS 2.14) reads
     FASTRTPS_DEFAULT_PROFILES_FILE, Kilted (3.x) FASTDDS_DEFAULT_PROFILES_FILE: set both. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>loopback_udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="loopback_only" is_default_profile="true">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>loopback_udp</transport_id>
      </userTransports>
      <defaultUnicastLocatorList>
        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
      </defaultUnicastLocatorList>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
