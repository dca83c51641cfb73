"""Find the largest cube in the Racer3's workspace for a tool pointing down (the cube of paths B–D).

ISO 9283 places its test paths in "the largest cube in the workspace". Here a cube counts as inside
the workspace when the flange (``ee_link``) reaches every point of a grid on its surface (``--per-edge``
points along each edge) with the tool pointing straight down, on one branch (elbow up, wrist bent:
solved from the solution at the cube's centre), with

- the 6×6 frame Jacobian's smallest singular value ≥ ``--min-singular-value`` (away from singularities),
- joints 1–5 at least ``--joint-margin`` rad inside their ranges (joint 6 has ±47 rad),
- |q4| ≤ 1 rad (no wrist flip).

Cubes are axis-aligned and centred in the x–z plane (y = 0), where the arm is symmetric. Edges are
tried from ``--max-edge`` down in steps of ``--edge-step``; for each, centres on a grid of
``--centre-step``; the first edge with a feasible centre wins.

    .venv/bin/python benchmarks/workspace_cube.py      # about a minute
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time

import numpy as np

import pathpacer
from pathpacer import paths
from pathpacer.ik import IKOptions, _Kinematics

OPTIONS = IKOptions(tolerance=1e-9)


def surface(centre, edge, per_edge):
    g = np.linspace(-edge / 2, edge / 2, per_edge)
    return np.array([centre + [x, y, z] for x, y, z in itertools.product(g, g, g)
                     if max(abs(x), abs(y), abs(z)) >= edge / 2 - 1e-12])


def pose_ok(kin, robot, point, seed, args):
    """(q, smallest singular value) if ``point`` passes every test, else None."""
    q, residual, _ = kin.solve_pose(point, paths.TOOL_DOWN, seed, OPTIONS, 300)
    if residual > OPTIONS.tolerance:
        return None
    sigma = np.linalg.svd(kin.jacobian(q), compute_uv=False)[-1]
    margin = np.minimum(q - robot.position_lower, robot.position_upper - q)[:5].min()
    if sigma < args.min_singular_value or margin < args.joint_margin or abs(q[3]) > 1.0:
        return None
    return q, sigma


def cube_ok(kin, robot, centre, edge, per_edge, args):
    """The smallest singular value over the cube's surface grid, or None if a point fails."""
    middle = pose_ok(kin, robot, centre, paths.SEED_Q, args)
    if middle is None:
        return None
    worst = np.inf
    for point in surface(centre, edge, per_edge):
        found = pose_ok(kin, robot, point, middle[0], args)
        if found is None:
            return None
        worst = min(worst, found[1])
    return worst


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-edge", type=float, default=0.36)
    parser.add_argument("--edge-step", type=float, default=0.01)
    parser.add_argument("--centre-step", type=float, default=0.01)
    parser.add_argument("--per-edge", type=int, default=7)
    parser.add_argument("--min-singular-value", type=float, default=0.05)
    parser.add_argument("--joint-margin", type=float, default=0.1)
    args = parser.parse_args(argv)
    robot = pathpacer.robots.racer3(friction=False)
    kin = _Kinematics(robot, "ee_link")
    started = time.perf_counter()
    xs = np.arange(0.25, 0.60 + 1e-9, args.centre_step)
    zs = np.arange(0.10, 0.60 + 1e-9, args.centre_step)
    for edge in np.arange(args.max_edge, 0.1, -args.edge_step):
        found = []
        for x, z in itertools.product(xs, zs):
            centre = np.array([x, 0.0, z])
            # a quick screen on the corners and edge midpoints, then the full grid
            if cube_ok(kin, robot, centre, edge, 3, args) is None:
                continue
            worst = cube_ok(kin, robot, centre, edge, args.per_edge, args)
            if worst is not None:
                found.append((worst, centre))
        print(f"edge {edge:.3f} m: {len(found)} feasible centre(s)", file=sys.stderr, flush=True)
        if found:
            worst, centre = max(found, key=lambda item: item[0])
            print(f"largest cube: edge {edge:.3f} m, centre ({centre[0]:.3f}, {centre[1]:.3f}, {centre[2]:.3f}) m; "
                  f"smallest singular value on its surface {worst:.4f}; {len(found)} feasible centre(s): "
                  + ", ".join(f"({c[0]:.2f}, {c[2]:.2f})" for _, c in found)
                  + f"; {time.perf_counter() - started:.0f} s")
            return 0
    print("no cube found", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
