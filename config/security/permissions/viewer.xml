<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of the identity "viewer".
     a viewer (rviz2, a logger, the tests) reads every output, writes nothing.
     make_test_pki.sh fills in the subject name of its certificate and the validity, then signs
     it with the permissions CA. Topics not listed are denied (default DENY). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="viewer">
      <subject_name>@SUBJECT_NAME@</subject_name>
      <validity>
        <not_before>@NOT_BEFORE@</not_before>
        <not_after>@NOT_AFTER@</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range>
            <min>0</min>
            <max>232</max>
          </id_range>
        </domains>
        <subscribe>
          <topics>
            <topic>rt/dogm/grid</topic>
            <topic>rt/dogm/objects</topic>
            <topic>rt/dogm/occupancy</topic>
            <topic>rt/dogm/markers</topic>
            <topic>rt/static_map/octomap</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
