# A weld seam for the UR5 of example-robot-data (pip install example-robot-data): three straight lines through
# four points, each corner blended 3 cm before and after, tool0 kept at the orientation it has in the seed
# configuration, at 0.25 m/s and 2 m/s² (docs/job-file.md, path.task_space). Run: pathpacer plan examples/ur5/seam.yaml
robot: example-robot-data:ur_description/urdf/ur5_robot.urdf
path:
  task_space:
    seed: [0.0, -1.6, 1.6, -1.57, -1.57, 0.0]        # rad: the IK starts here and stays on its branch
    points: [[0.474, 0.109, 0.432], [0.674, 0.109, 0.432], [0.674, 0.309, 0.432], [0.474, 0.309, 0.432]]   # m
    blend_m: 0.03
limits:
  tool: {linear_speed: 0.25, linear_acceleration: 2.0}   # m/s, m/s², of tool0
grid: 200
output:
  trajectory: seam.csv
