# A sweep: one job file standing for 3 x 2 = 6 jobs (docs/batch.md).
#   pathpacer batch examples/sweep.yaml --results out.csv
robot: racer3
path:
  paper: A                       # the paper's joint path A (pathpacer.paths.paper)
method: linear
output:
  rate_hz: 250
  trajectory: trajectory.csv     # written to pathpacer-batch/<job's content hash>/trajectory.csv
sweep:                           # every combination of these values; the first key varies slowest
  limits.torque: [70%, 80%, 90%] # shares of the Racer3's own effort limits
  grid: [100, 200]
