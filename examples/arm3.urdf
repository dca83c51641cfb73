<?xml version="1.0"?>
<!--
  An example URDF for `--robot`: a 3-axis arm (waist about z, shoulder and elbow about y), 0.3 m and
  0.25 m links, a 1 kg tool at the elbow link's end. Velocity and effort limits come from <limit>; URDF has
  no acceleration limits, so give them (--max-acceleration, or a MoveIt joint_limits.yaml with
  Robot.from_urdf(joint_limits=...)).
    pathpacer plan --robot examples/arm3.urdf --waypoints examples/arm3_waypoints.csv \
        --max-acceleration 20 --out arm3.csv
-->
<robot name="arm3">
  <link name="base_link"/>
  <link name="turret">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="3.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.008" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.001" iyy="0.016" izz="0.016" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.001" iyy="0.012" izz="0.012" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="tool0"/>

  <joint name="waist" type="revolute">
    <parent link="base_link"/>
    <child link="turret"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="3.0" effort="40"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="turret"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.6" upper="1.6" velocity="2.5" effort="40"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.4" upper="2.4" velocity="3.0" effort="20"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="forearm"/>
    <child link="tool0"/>
    <origin xyz="0.25 0 0"/>
  </joint>
</robot>
