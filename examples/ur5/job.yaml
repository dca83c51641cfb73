# The UR5 of example-robot-data (pip install example-robot-data) with Cartesian limits on two frames: the tool
# at 0.25 m/s and the forearm at a speed that falls from 0.3 to 0.15 m/s along the path (docs/frame-limits.md).
# Run: pathpacer plan examples/ur5/job.yaml, then
# pathpacer check examples/ur5/ur5.csv --job examples/ur5/job.yaml   (the job's robot and every frame's limits)
robot: example-robot-data:ur_description/urdf/ur5_robot.urdf
path:
  waypoints_file: waypoints.csv
limits:
  tool: {linear_speed: 0.25}              # m/s, of tool0: the last link of the chain
  frames:
    - frame: forearm_link
      linear_speed: {s: [0, 1], value: [0.3, 0.15]}    # m/s, piecewise linear along the path
output:
  trajectory: ur5.csv
