# The paper's path A on the Racer3 (pathpacer.paths.paper): pathpacer plan examples/paper_a.yaml
robot: racer3
path:
  paper: A
output:
  trajectory: path_a.csv
  plot: path_a.png
