# The Panda of example-robot-data (pip install example-robot-data) from its unmodified URDF: the arm's seven
# joints planned, the fingers locked; Franka's accelerations and jerks from joint_limits.yaml; a 1 kg payload in
# the hand. Run: pathpacer plan examples/panda/job.yaml, then
# pathpacer check examples/panda/panda.csv --robot example-robot-data:panda_description/urdf/panda.urdf \
#     --joint-limits examples/panda/joint_limits.yaml   (docs/robots.md: panda.csv records the locks and payload)
robot:
  model: example-robot-data:panda_description/urdf/panda.urdf
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  joint_limits: joint_limits.yaml
  payload: {mass_kg: 1.0, com_m: [0, 0, 0.05], frame: panda_hand}
path:
  waypoints_file: waypoints.csv     # a header names the joints: columns are taken by name
  shape: monotone
limits:
  acceleration: 80%       # of the joint_limits.yaml's accelerations
method: bspline
output:
  trajectory: panda.csv
