<?xml version="1.0" encoding="UTF-8" ?>
<!-- UDP over loopback only: the transport is whitelisted to 127.0.0.1 and the builtin transports
     (which include shared memory and every interface) are off. 4 MiB socket buffers: with the
     defaults, multi-MB grids lost fragments and reliable delivery took 23-55 ms (docs/dds.md).
     This is the profile for talking to another DDS vendor (Cyclone, ROS 2 rmw_cyclonedds), since
     shared memory is Fast-DDS-only. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>rdogm_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- initial peers: probe the unicast ports of participant ids 0..31 on 127.0.0.1 -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="rdogm_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rdogm_udp_loopback</transport_id>
        </userTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <!-- Announce quickly at start: one lost announcement otherwise costs the 3 s period. -->
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <leaseDuration><sec>10</sec></leaseDuration>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
