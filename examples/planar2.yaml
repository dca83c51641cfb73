# Inline waypoints on the built-in planar arm: pathpacer plan examples/planar2.yaml
robot: planar2
path:
  waypoints:
    - [0.2, -0.5]
    - [0.8, 0.3]
    - [1.4, 0.9]
  s: [0.0, 0.4, 1.0]
limits:
  velocity: [2.0, 3.0]
  acceleration: 10
output:
  dt_s: 0.004
  trajectory: planar2_trajectory.yaml   # ROS 2 JointTrajectory, next to this file
