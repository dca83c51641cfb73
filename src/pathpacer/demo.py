"""``pathpacer demo``: plan a default Racer3 path as a job file, export it, plot it and check the export."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import robots
from .check import check_samples, format_findings, passed
from .inputs import load_trajectory, robot_limits
from .job import Job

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


def demo_job(folder) -> Job:
    """The demo as a job: the waypoints file in ``folder``, the Racer3's own limits, CSV + ROS YAML + plot."""
    return Job.from_dict({"robot": "racer3", "path": {"waypoints_file": "waypoints.csv"}, "grid": DEMO_GRID,
                          "output": {"dt_s": DEMO_DT_S, "trajectory": ["trajectory.csv", "trajectory.yaml"],
                                     "plot": "plot.png", "frame_id": "base_link"}},
                         base_dir=Path(folder).resolve(), source=None)


def run_demo(out_dir="pathpacer-demo", tolerance: float = 1e-3, echo=print) -> int:
    """Write DEMO_WAYPOINTS and a job file (job.yaml) into ``out_dir``, run the job (the Racer3 with its own
    limits: trajectory.csv, trajectory.yaml for ROS 2, plot.png), and check the CSV as ``pathpacer check``
    does; 0 if the check passes, else 1. ``pathpacer plan out_dir/job.yaml`` replays it."""
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    robot = robots.racer3()
    write_waypoints(folder / "waypoints.csv", DEMO_WAYPOINTS, robot.joint_names)
    job = demo_job(folder)
    job_file = folder / "job.yaml"
    job_file.write_text(_relative_job_text(job, folder))
    result = job.plan()
    samples = job.sample(result)
    from .plot import plot_result
    written = [samples.save(file, frame_id=job.output.frame_id) for file in job.output.trajectory]
    written.append(plot_result(result, job.output.plot, title=f"pathpacer demo: Racer3, {result.method} method, "
                                                              f"grid {DEMO_GRID}: duration {result.duration_s:.4f} s"))
    echo(result.summary())
    for note in result.notes:
        echo(f"note: {note}")
    echo(f"wrote waypoints.csv, job.yaml, {', '.join(f.name for f in written)} ({1e3 * DEMO_DT_S:g} ms samples) "
         f"to {folder.resolve()}; replay with `pathpacer plan {job_file}`")
    trajectory_file = job.output.trajectory[0]
    samples = load_trajectory(trajectory_file, robot)
    findings = check_samples(samples, robot, robot_limits(robot), tolerance)
    echo(f"independent check of {trajectory_file} (as `pathpacer check {trajectory_file} --robot racer3`):")
    echo(format_findings(findings, robot.joint_names))
    ok = passed(findings)
    echo("check passed" if ok else "check FAILED")
    return 0 if ok else 1


def _relative_job_text(job: Job, folder: Path) -> str:
    """The job as YAML with its file names relative to ``folder`` (the job file's own folder)."""
    import yaml

    data = job.to_dict()
    root = str(Path(folder).resolve())
    data["path"]["waypoints_file"] = str(Path(data["path"]["waypoints_file"]).relative_to(root))
    data["output"]["trajectory"] = [str(Path(f).relative_to(root)) for f in data["output"]["trajectory"]]
    data["output"]["plot"] = str(Path(data["output"]["plot"]).relative_to(root))
    return "# pathpacer demo job: run it with `pathpacer plan job.yaml` (docs/job-file.md)\n" + \
        yaml.safe_dump(data, sort_keys=False, default_flow_style=None)
