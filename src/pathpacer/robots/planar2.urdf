<?xml version="1.0"?>
<!--
  2-DOF planar test arm in the vertical x-z plane, for tests whose dynamics are known in closed
  form (see tests/planar_arm.py). Both joints rotate about +y; each link lies along its local +x.
  By the right-hand rule a positive joint angle turns a link's tip towards -z.

  link_1: l1 = 0.5 m, m1 = 2.0 kg, COM at (l1/2, 0, 0)
  link_2: l2 = 0.4 m, m2 = 1.5 kg, COM at (l2/2, 0, 0)
  Inertia about the COM (thin rod): iyy = izz = m l^2 / 12; ixx = 1e-4 (a rod has no moment about
  its own axis, but a positive value keeps the tensor valid).
  m1 l1^2 / 12 = 2.0 * 0.25 / 12 = 0.041666666666666664
  m2 l2^2 / 12 = 1.5 * 0.16 / 12 = 0.02
-->
<robot name="planar2">

  <link name="base_link"/>

  <link name="link_1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="1e-4" iyy="0.041666666666666664" izz="0.041666666666666664"
               ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <link name="link_2">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="1e-4" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <link name="ee_link"/>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" velocity="3.0" effort="60"/>
  </joint>

  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" velocity="4.0" effort="25"/>
  </joint>

  <joint name="ee_fixed" type="fixed">
    <parent link="link_2"/>
    <child link="ee_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>

</robot>
