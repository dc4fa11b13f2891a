<?xml version="1.0" encoding="UTF-8"?>
<!-- rdogm domain governance (OMG DDS Security 1.1, builtin Access-Permissions plugin).
     Signed with the permissions CA by make_test_pki.sh into governance.p7s; a deployment signs the
     same document with its own permissions CA. Every participant of a domain must hold the same
     governance document (the handshake compares the resulting attributes).
     - Only authenticated participants (PKI-DH) whose permissions allow the domain may join.
     - Discovery (SEDP) and liveliness are encrypted, so topic names, types and QoS of the
       endpoints are hidden from outsiders; SPDP participant announcements stay in clear text
       (the standard requires it: that is how peers find each other).
     - Every topic: read and write access control, metadata (submessage) and data (payload)
       encrypted with AES-GCM; the RTPS message as a whole is not protected again (it would
       encrypt every byte twice). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range>
          <min>0</min>
          <max>232</max>
        </id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <!-- The project's and ROS 2's topics. -->
        <topic_rule>
          <topic_expression>rt/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <!-- Anything else (ROS 2 services rq/, rr/, ros_discovery_info): the same protection. -->
        <topic_rule>
          <topic_expression>*</topic_expression>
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
