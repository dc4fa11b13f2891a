<?xml version="1.0" encoding="UTF-8" ?>
<!-- The pipeline across ECUs (hosts on a vehicle network): UDPv4 only (shared memory does not
     cross hosts), every interface, multicast discovery (SPDP) on the network.
     Datagrams of at most 32000 bytes: a datagram travels as IPv4 fragments of 1480 bytes on a
     1500-byte MTU and is lost when any fragment is, so on a link losing 1 % of its frames a 64 KB
     datagram is lost 36 % of the time, a 32 KB one 20 %. Measured with three hosts on a virtual
     switch, 1 % frame loss, 2 ms delay (tests/integration/across_hosts.sh): a 10 s replay of five
     radars took 10.8-12.5 s with 32000 and 13.3-16.0 s with the 65500 default (docs/dds.md
     "Across ECUs"). 4 MiB socket buffers (one grid and the scans behind it fit while the reader's
     thread is busy); the hosts' kernels must allow that size: net.core.rmem_max and wmem_max at
     least 4194304 (Linux caps a larger request silently). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>rdogm_udp_ecu</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>32000</maxMessageSize>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="rdogm_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rdogm_udp_ecu</transport_id>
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
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
