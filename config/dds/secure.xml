<?xml version="1.0" encoding="UTF-8" ?>
<!-- DDS Security through a profiles file, for users who select participants with the profiles
     option instead of the components' secure option (docs/security.md). The same transports as
     shm_large.xml plus the properties that enable PKI-DH authentication, Access-Permissions
     access control and AES-GCM-GMAC cryptography; these are exactly the properties the secure
     option sets (components/dds, securityProperties()). One file per identity: this one is for
     dogm_node with its folder installed as /etc/rdogm/security/dogm_node (the layout of
     config/security/make_test_pki.sh); copy it and change the six paths for another component.
     Fast DDS reads file:// followed by a path (here absolute: file:///etc/...). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>rdogm_shm_large</transport_id>
        <type>SHM</type>
        <segment_size>67108864</segment_size>
        <port_queue_capacity>1024</port_queue_capacity>
      </transport_descriptor>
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
          <transport_id>rdogm_shm_large</transport_id>
          <transport_id>rdogm_udp_loopback</transport_id>
        </userTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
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
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file:///etc/rdogm/security/dogm_node/identity_ca.cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file:///etc/rdogm/security/dogm_node/cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file:///etc/rdogm/security/dogm_node/key.pem</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file:///etc/rdogm/security/dogm_node/permissions_ca.cert.pem</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file:///etc/rdogm/security/dogm_node/governance.p7s</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file:///etc/rdogm/security/dogm_node/permissions.p7s</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
