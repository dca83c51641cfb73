"""The arms of example-robot-data as a user plans them on the command line: for each arm of tests/arms.py FAST,
`pathpacer plan --robot example-robot-data:... --joints ... --joint-limits FILE` on waypoints drawn uniformly in
the middle half of every range (seeds 0, 1, 2), then `pathpacer check` of the written CSV against the unmodified
URDF. Prints one line per arm and method: the exit codes (0 planned and checked, 3 infeasible with the diagnosis,
4 samples refused or solver failure) and, for any other outcome, the error. Appends nothing to docs; the figures
in docs/real-robots.md ("On the command line") come from it.

    .venv/bin/python benchmarks/real_robots_cli.py [--method bspline] [--shape monotone] [--seeds 3]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

import pathpacer as pp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from arms import FAST  # noqa: E402
from test_real_robots import write_joint_limits  # noqa: E402

PATHPACER = str(Path(sys.executable).with_name("pathpacer"))


def run(arguments: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run([PATHPACER, *arguments], capture_output=True, text=True)


def one_arm(case, relative, joints, folder: Path, method: str, shape: str, seeds: int) -> str:
    model = "example-robot-data:" + relative
    plain = pp.Robot.from_urdf(pp.robots.example_robot_data(relative), joints=joints)
    limits = folder / f"{case}_joint_limits.yaml"
    write_joint_limits(limits, plain, plain.velocity_limit)
    lower = np.where(np.isfinite(plain.position_lower), plain.position_lower, -np.pi)
    upper = np.where(np.isfinite(plain.position_upper), plain.position_upper, np.pi)
    line = f"{case:22s}"
    for seed in range(seeds):
        waypoints = lower + (upper - lower) * np.random.default_rng(seed).uniform(0.25, 0.75, (4, len(joints)))
        file = folder / f"{case}_{seed}.csv"
        file.write_text(",".join(joints) + "\n" + "\n".join(",".join(f"{v:.6f}" for v in row) for row in waypoints))
        out = folder / f"{case}_{seed}_trajectory.csv"
        planned = run(["plan", "--robot", model, "--joints", ",".join(joints), "--joint-limits", str(limits),
                       "--waypoints", str(file), "--method", method, "--shape", shape, "--out", str(out)])
        if planned.returncode == 0:
            checked = run(["check", str(out), "--robot", model, "--joint-limits", str(limits)])
            line += f"  {seed}: planned, check {checked.returncode}"
            if checked.returncode:
                line += "\n    " + checked.stdout[-600:]
            continue
        line += f"  {seed}: exit {planned.returncode}"
        explained = planned.returncode == 3 and "must rise by" in planned.stderr
        if not explained:
            line += "\n    " + planned.stderr.strip().splitlines()[0][:300]
    return line


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--method", default="linear")
    parser.add_argument("--shape", default="quintic")
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        for case, relative, joints in FAST:
            print(one_arm(case, relative, joints, Path(folder), args.method, args.shape, args.seeds), flush=True)


if __name__ == "__main__":
    main()
