<?xml version="1.0"?>
<!-- A parallel-linkage gripper written for graspsynth (README "Bundled hands"): the kinematics of
     a Robotiq 2F-85-style finger, a four-bar per side written as URDF mimic joints, with
     primitive collision geometry. Metres and radians; z is the approach axis, y the closing axis.
     Per side the driver bar (actuated, pivot 3.6 cm off the centre line, 5.5 cm up) and the
     follower bar (mimic x1, pivot 1.2 cm further out and up) are parallel and 5 cm long; the
     finger hangs on the driver's tip with a mimic x-1 joint, so it keeps its orientation and its
     pad moves on a 5 cm arc (a parallelogram: the follower's tip stays on the finger's tab).
     Joint angle -0.4 rad (open) gives 8.5 cm between the pads, 0.45 rad (closed) 2.5 mm, the pads
     rising 0.6 cm in between. The URDF leaves the loop open (the follower's tip is not joined to
     the finger); both drivers are actuated joints in the hand config, so each side closes until
     its pad touches, as the real gripper's compliant linkage centres on the object. -->
<robot name="linkage_gripper">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.05 0.1 0.05"/></geometry>
    </collision>
  </link>
  <link name="tcp"/>
  <joint name="tcp_joint" type="fixed">
    <parent link="base_link"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.135" rpy="0 0 0"/>
  </joint>
  <!-- left side: driver and follower bars (5 cm, parallel), the finger their coupler -->
  <link name="left_driver">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <link name="left_follower">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.012 0.006 0.05"/></geometry>
    </collision>
  </link>
  <link name="left_finger">
    <collision>
      <origin xyz="0 -0.007 0.0225" rpy="0 0 0"/>
      <geometry><box size="0.022 0.012 0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.006 0.012" rpy="0 0 0"/>
      <geometry><box size="0.012 0.014 0.008"/></geometry>
    </collision>
  </link>
  <joint name="left_driver_joint" type="revolute">
    <parent link="base_link"/>
    <child link="left_driver"/>
    <origin xyz="0 0.036 0.055" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.5" effort="100" velocity="2"/>
  </joint>
  <joint name="left_follower_joint" type="revolute">
    <parent link="base_link"/>
    <child link="left_follower"/>
    <origin xyz="0 0.048 0.067" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.5" effort="100" velocity="2"/>
    <mimic joint="left_driver_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="left_finger_joint" type="revolute">
    <parent link="left_driver"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.4" effort="100" velocity="2"/>
    <mimic joint="left_driver_joint" multiplier="-1" offset="0"/>
  </joint>
  <!-- right side: driver and follower bars (5 cm, parallel), the finger their coupler -->
  <link name="right_driver">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <link name="right_follower">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.012 0.006 0.05"/></geometry>
    </collision>
  </link>
  <link name="right_finger">
    <collision>
      <origin xyz="0 0.007 0.0225" rpy="0 0 0"/>
      <geometry><box size="0.022 0.012 0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.006 0.012" rpy="0 0 0"/>
      <geometry><box size="0.012 0.014 0.008"/></geometry>
    </collision>
  </link>
  <joint name="right_driver_joint" type="revolute">
    <parent link="base_link"/>
    <child link="right_driver"/>
    <origin xyz="0 -0.036 0.055" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.4" upper="0.5" effort="100" velocity="2"/>
  </joint>
  <joint name="right_follower_joint" type="revolute">
    <parent link="base_link"/>
    <child link="right_follower"/>
    <origin xyz="0 -0.048 0.067" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.4" upper="0.5" effort="100" velocity="2"/>
    <mimic joint="right_driver_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="right_finger_joint" type="revolute">
    <parent link="right_driver"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="0.4" effort="100" velocity="2"/>
    <mimic joint="right_driver_joint" multiplier="-1" offset="0"/>
  </joint>
</robot>
