<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of the identity "bridge".
     dogm_bridge publishes radar scans; with --ros2-input it reads the ROS 2 radar topics and
     odometry.
     make_test_pki.sh fills in the subject name of its certificate and the validity, then signs
     it with the permissions CA. Topics not listed are denied (default DENY). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="bridge">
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
        <publish>
          <topics>
            <topic>rt/radar/scan</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>rt/radar/points</topic>
            <topic>rt/radar/returns</topic>
            <topic>rt/odom</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
