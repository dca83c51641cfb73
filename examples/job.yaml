# A complete job (docs/job-file.md): pathpacer plan examples/job.yaml
# Relative file names are taken from this file's folder: the outputs are written next to it.
robot: racer3                    # built-in name (racer3, planar2) or the path of a URDF file
path:
  waypoints_file: waypoints.csv  # one row per waypoint, one column per joint [rad]
limits:
  velocity: {scale: 0.8}         # 80 % of the robot's own (URDF) velocity limits
  acceleration: [30, 30, 40, 50, 50, 80]   # rad/s², one per joint
  torque: 90%                    # 90 % of the URDF effort limits
method: linear                   # linear | socp | bspline
grid: 100                        # number of intervals, or a list of grid points
row_rule: safe
tolerance: 0.001                 # 0.1 % allowed excess on the dense check
start_speed: 0.0                 # path speed ṡ at the start [1/s]; 0 = rest
end_speed: 0.0
output:
  rate_hz: 1000                  # or dt_s: 0.001
  trajectory: [trajectory.csv, trajectory.yaml]   # format by extension; .yaml = ROS 2 JointTrajectory
  plot: plot.png
  frame_id: base_link            # header.frame_id of the ROS document
