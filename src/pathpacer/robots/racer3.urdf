<?xml version="1.0"?>
<!--
  Comau Racer3 (Racer-3-0.63): 6 axes, 3 kg payload, 630 mm reach.

  Written for pathpacer from public figures: the kinematic chain, joint limits and inertial
  parameters published in Comau's public ROS 2 description package (racer3_0_63_description,
  BSD-2-Clause), cross-checked against the Comau datasheet. It is not a copy of that file. The
  source rounds pi/2 to 1.5708 and pi to 3.1416; here they are written out exactly
  (1.5707963267948966, 3.141592653589793).

  Caveats:
  * The inertial parameters look CAD-rounded, not identified; the link_5 and link_6 inertia
    tensors look small for their masses (they may come from another variant).
  * Effort limits are the values given in the description, not measured motor/gear limits.
  * Comau publishes no acceleration, jerk or friction figures; none are given here, and any
    such limits used by pathpacer are illustrative defaults, not identified values.
  * No visual or collision meshes (none available).

  At q = 0 the arm points straight up and the flange (ee_link) sits at z = 1.021 m.
-->
<robot name="racer3">

  <link name="base_link">
    <inertial>
      <origin xyz="0.003 0 0.154" rpy="0 0 0"/>
      <mass value="9.843"/>
      <inertia ixx="0.034" iyy="0.052" izz="0.042" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <link name="link_1">
    <inertial>
      <origin xyz="0.043 -0.089 -0.005" rpy="0 0 0"/>
      <mass value="6.612"/>
      <inertia ixx="0.058" iyy="0.044" izz="0.039" ixy="0.004" ixz="0" iyz="-0.001"/>
    </inertial>
  </link>

  <link name="link_2">
    <inertial>
      <origin xyz="0.117 -0.010 -0.016" rpy="0 0 0"/>
      <mass value="7.479"/>
      <inertia ixx="0.031" iyy="0.103" izz="0.088" ixy="0.001" ixz="0.005" iyz="0"/>
    </inertial>
  </link>

  <link name="link_3">
    <inertial>
      <origin xyz="0.022 -0.002 0" rpy="0 0 0"/>
      <mass value="3.32"/>
      <inertia ixx="0.008" iyy="0.009" izz="0.006" ixy="0" ixz="0.002" iyz="0"/>
    </inertial>
  </link>

  <link name="link_4">
    <inertial>
      <origin xyz="-0.001 0.182 -0.003" rpy="0 0 0"/>
      <mass value="4.162"/>
      <inertia ixx="0.022" iyy="0.007" izz="0.022" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <link name="link_5">
    <inertial>
      <origin xyz="0 0 0.038" rpy="0 0 0"/>
      <mass value="0.979"/>
      <inertia ixx="1.3885e-4" iyy="2.7115e-4" izz="2.6254e-4" ixy="0" ixz="-9.13e-6" iyz="0"/>
    </inertial>
  </link>

  <link name="link_6">
    <inertial>
      <origin xyz="0 0 0.076" rpy="0 0 0"/>
      <mass value="0.073"/>
      <inertia ixx="4.08e-7" iyy="3.99e-7" izz="7.34e-7" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <link name="ee_link"/>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.242" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.966" upper="2.966" velocity="7.679" effort="151"/>
  </joint>

  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.05 -0.123 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.657" upper="2.355" velocity="7.854" effort="178"/>
  </joint>

  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.27 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.704" upper="1.570" velocity="8.727" effort="74"/>
  </joint>

  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.05 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.489" upper="3.489" velocity="10.472" effort="34"/>
  </joint>

  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0.306 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.181" upper="2.181" velocity="10.472" effort="23"/>
  </joint>

  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0.08" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-47.1" upper="47.1" velocity="15.708" effort="18"/>
  </joint>

  <joint name="flange" type="fixed">
    <parent link="link_6"/>
    <child link="ee_link"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>

</robot>
