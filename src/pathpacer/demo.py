"""``pathpacer demo``: plan a default Racer3 path, export it, plot it and check the export."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import robots
from .check import check_samples, passed
from .path import JointPath
from .planner import plan
from .plot import plot_result

#: A Racer3 joint path [rad], one row per waypoint: every joint moves substantially (joint 1 by 2.3 rad)
#: and the interpolating spline stays well inside the joint ranges of racer3.urdf.
DEMO_WAYPOINTS = np.array([
    [-1.0, -0.3, -0.5, -1.2, -0.8, -1.5],
    [-0.5, 0.2, -1.0, -0.4, -0.2, -0.5],
    [0.0, 0.6, -1.4, 0.4, 0.5, 0.5],
    [0.5, 0.9, -1.0, 1.0, 1.0, 1.2],
    [0.9, 0.5, -0.6, 0.6, 0.4, 0.4],
    [1.3, 0.1, -0.2, 0.0, -0.3, -0.6],
])
DEMO_GRID = 100
DEMO_DT_S = 1e-3


def write_waypoints(file, waypoints, joint_names=None) -> Path:
    """Waypoints (m, n) as CSV, one row per waypoint, with a header line of joint names if given."""
    file = Path(file)
    with open(file, "w", newline="") as handle:
        if joint_names:
            handle.write(",".join(joint_names) + "\n")
        np.savetxt(handle, np.asarray(waypoints, dtype=float), delimiter=",", fmt="%.17g")
    return file


def run_demo(out_dir="pathpacer-demo", tolerance: float = 1e-3, echo=print) -> int:
    """Plan DEMO_WAYPOINTS on the Racer3 with its own limits, write trajectory.csv, waypoints.csv and
    plot.png into ``out_dir``, check the CSV as ``pathpacer check`` does; 0 if the check passes, else 1."""
    from .cli import format_findings, load_trajectory  # the same printout as `pathpacer check`

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    robot = robots.racer3()
    path = JointPath.from_waypoints(DEMO_WAYPOINTS, joint_names=list(robot.joint_names))
    result = plan(path, robot=robot, grid=DEMO_GRID)
    write_waypoints(folder / "waypoints.csv", DEMO_WAYPOINTS, robot.joint_names)
    trajectory_file = result.sample(DEMO_DT_S).save(folder / "trajectory.csv")
    plot_result(result, folder / "plot.png",
                title=f"pathpacer demo: Racer3, {result.method} method, grid {DEMO_GRID}: duration "
                      f"{result.duration_s:.4f} s")
    echo(result.summary())
    for note in result.notes:
        echo(f"note: {note}")
    echo(f"wrote waypoints.csv, trajectory.csv ({1e3 * DEMO_DT_S:g} ms samples) and plot.png to "
         f"{folder.resolve()}")
    samples = load_trajectory(trajectory_file)
    limits = robot.limits().replace(jerk=None, min_jerk=None)
    findings = check_samples(samples, robot, limits, tolerance)
    echo(f"independent check of {trajectory_file} (as `pathpacer check {trajectory_file} --robot racer3`):")
    echo(format_findings(findings))
    ok = passed(findings)
    echo("check passed" if ok else "check FAILED")
    return 0 if ok else 1
