<?xml version="1.0"?>
<!-- The example gripper of graspsynth (README "Hand config fields"): a parallel jaw with a
     cylindrical palm (primitive geometry) and two fingers from meshes/finger.obj (found through
     package://example_gripper, the config's package_dirs). Metres and radians. The right finger
     mimics the left one; the TCP sits between the pads, 1.5 cm from the fingertips. -->
<robot name="example_gripper">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="left_finger">
    <collision>
      <geometry><mesh filename="package://example_gripper/meshes/finger.obj"/></geometry>
    </collision>
  </link>
  <link name="right_finger">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
      <geometry><mesh filename="package://example_gripper/meshes/finger.obj"/></geometry>
    </collision>
  </link>
  <link name="tcp"/>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="70" velocity="0.1"/>
  </joint>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="70" velocity="0.1"/>
    <mimic joint="left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="base_link"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.085" rpy="0 0 0"/>
  </joint>
</robot>
