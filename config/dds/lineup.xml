<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Lineup's Fast DDS profiles. Every process of the project (hosts, tools, tests, benchmarks)
  creates its participant from this file unless a deployment names another.

  lineup_loopback (the default): shared memory between processes of one machine, plus UDP bound
    to 127.0.0.1 only, unicast discovery through initial peers on 127.0.0.1, no multicast at all.
  lineup_shm: shared memory only; opens no socket. It does NOT discover participants that use
    lineup_loopback (Fast DDS 2.9): use one profile for every process of a deployment.

  SHM segments are sized for stereo frames (2 x 640x480 mono8 + calibration, ~620 KB): a 16 MiB
  segment and 1 MiB messages, so a frame is never fragmented.
  For the robot's two computers see robot_two_computers.xml.template beside this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>lineup_shm_transport</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <maxMessageSize>1048576</maxMessageSize>
        <port_queue_capacity>512</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>lineup_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- the default (4) lets only 4 participants per address find each other -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="lineup_loopback" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>lineup_shm_transport</transport_id>
          <transport_id>lineup_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- an explicit unicast metatraffic locator: no 239.255.0.1 multicast locator -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="lineup_shm">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>lineup_shm_transport</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
