"""Two routes to a jerk-limited start and stop with zero acceleration, measured side by side (docs/methods.md,
"Starting and stopping").

- route 1 (what pathpacer does): the path reparametrised around its rest ends, s = φ(σ) with φ'(0) = φ''(0) = 0,
  and the standard B-spline profile w(σ) = σ̇², free at the rest ends.
- route 2 (a prototype kept here only for this comparison): z(s) a B-spline in s whose first two and last two
  control points are zero, plus one end basis function of the right power at each end,
  g(s) = s^{4/3} (1 − s/ℓ)³ on [0, ℓ] (ℓ two knot spans), mirrored at the other end.

Both on the same seeded random Racer3 paths and the paper's path A, jerk limit at half the Racer3's default,
N = 50, 100, 200; the reference is the profile with free end accelerations (a step at rest). With --widths, the
half-width δ of route 1's stretch instead: zero-end durations for each δ against free ends, with the jerk limit
at 50 % and at 20× the default (where the jerk phase is ~0.6 ms and zero end accelerations cost nearly nothing).
Run: .venv/bin/python benchmarks/rest_routes.py --seeds 4 --grids 50 100 200
     .venv/bin/python benchmarks/rest_routes.py --seeds 4 --grids 50 100 200 --widths 0.02 0.05 0.1 0.2 0.35
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.sparse as sp

import pathpacer as pp
import pathpacer.kinds.joint_jerk as joint_jerk
import pathpacer.planner as planner
from pathpacer.families import BSplineFamily
from pathpacer.formulations.rows import PointMaps
from pathpacer.profiles import BSplineProfile, DensePoints, regular_points
from pathpacer.rest_points import EndCondition, RestPlan

EPS = 1e-12


class EndPowers:
    """g(s) = x^{4/3} (1 − x/ℓ)³, x the distance from the end, on [0, ℓ]: value and two derivatives in s."""

    def __init__(self, width):
        self.width = width

    def at(self, s, end: bool):
        x = np.clip(1.0 - s if end else s, EPS, None)
        u = np.clip(1.0 - x / self.width, 0.0, None)
        sign = -1.0 if end else 1.0
        g = x ** (4 / 3) * u**3
        dg = (4 / 3) * x ** (1 / 3) * u**3 - 3 * x ** (4 / 3) * u**2 / self.width
        d2g = ((4 / 9) * x ** (-2 / 3) * u**3 - 8 * x ** (1 / 3) * u**2 / self.width
               + 6 * x ** (4 / 3) * u / self.width**2)
        return g, sign * dg, d2g

    def integral(self):
        x = np.linspace(0, self.width, 200001)
        g, _, _ = self.at(x, False)
        return float(np.trapezoid(g, x))


class PowerProfile(BSplineProfile):
    def __init__(self, basis, x, grid, powers):
        self.powers = powers
        self.c_start, self.c_end = max(float(x[0]), 0.0), max(float(x[-1]), 0.0)
        super().__init__(basis, x[1:-1], grid)
        # the time law: graded spans towards both ends, where z ∝ x^{4/3}
        self._duration = self._time(0.0, 1.0)

    def _extra(self, s, order):
        s = np.asarray(s, dtype=float)
        a, b = self.powers.at(s, False), self.powers.at(s, True)
        return self.c_start * a[order] + self.c_end * b[order]

    def z_at(self, s):
        return np.maximum(self._z(s) + self._extra(s, 0), 0.0)

    def dz_at(self, s):
        return self._derivative(1)(s) + self._extra(s, 1)

    def d2z_at(self, s):
        return self._derivative(2)(s) + self._extra(s, 2)

    def _time(self, a, b):
        nodes, weights = np.polynomial.legendre.leggauss(24)
        levels = 0.5 ** np.arange(60)
        pieces = np.concatenate([[0.0], 0.5 * levels[::-1], 1.0 - 0.5 * levels, [1.0]])
        pieces = a + (b - a) * np.unique(np.concatenate([pieces, np.linspace(0, 1, 401)]))
        lo, hi = pieces[:-1, None], pieces[1:, None]
        s = 0.5 * (lo + hi) + 0.5 * (hi - lo) * nodes
        return float(np.sum(0.5 * (hi - lo) * weights / np.sqrt(np.maximum(self.z_at(s), 1e-300))))

    @property
    def duration_s(self):
        return self._duration

    @property
    def stalled_intervals(self):
        return np.empty(0, dtype=int)

    def time_at(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return np.array([self._time(0.0, x) if x > 0 else 0.0 for x in s])

    def dense(self, points_per_interval):
        return regular_points(self, points_per_interval)

    def at_points(self, k, theta, with_time=True):
        s = self.grid[np.asarray(k)] + np.diff(self.grid)[np.asarray(k)] * np.asarray(theta, dtype=float)
        return DensePoints(s, self.z_at(s), self.dz_at(s), self.d2z_at(s), self.time_at(s) if with_time else None)


class PowerFamily(BSplineFamily):
    """Variables [C_start, p_0 … p_{n−1}, C_end]; p_0 = p_1 = p_{n−2} = p_{n−1} = 0."""

    def __init__(self, grid, n_control, degree, backend):
        super().__init__(grid, n_control, degree, backend, (EndCondition(None), EndCondition(None)))
        spans = np.unique(self.basis.knots)
        self.powers = EndPowers(2 * (spans[1] - spans[0]))
        self.n_var = n_control + 2

    def point_maps(self, points):
        inner = super().point_maps(points)
        s = points.positions(self.grid)
        a, b = self.powers.at(s, False), self.powers.at(s, True)
        maps = [sp.hstack([sp.csr_matrix(a[o][:, None]), m, sp.csr_matrix(b[o][:, None])], format="csr")
                for o, m in enumerate((inner.value, inner.slope, inner.curvature))]
        return PointMaps(*maps)

    def column_caps(self, node_caps):
        caps = np.full(self.n_var, np.inf)
        caps[[1, 2, -3, -2]] = 0.0
        return caps

    def objective_weights(self):
        g = self.powers.integral()
        return np.concatenate([[g], self.basis.integrals(), [g]])

    def anchors(self, s):
        columns, points = super().anchors(s)
        return columns + 1, points

    def guess(self, s, z):
        return np.concatenate([[0.0], super().guess(s, z), [0.0]])

    def profile(self, x):
        return PowerProfile(self.basis, x, self.grid, self.powers)


FLOOR = 1e-14


def route2(path, limits, robot, grid):
    """A plan with route 2's family on the user's own parameter, both end coefficients free. Its jerk rows are
    linearised with the floor of z̄ at FLOOR of the largest (default 1e-14, pathpacer's 1e-4): z ∝ s^{4/3} is far
    below the usual floor next to the ends, where the floored tangent holds the end coefficient near zero
    (docs/methods.md gives the durations with --floor 1e-4)."""
    family, resolve, floor = planner._family, planner.resolve, joint_jerk.floor

    def power_family(method, grid_s, control_points, degree, backend, rest):
        return PowerFamily(grid_s, planner.default_control_points(grid_s.size - 1, degree), degree, backend)

    def plain(path, grid_s, *args):
        empty = np.empty(0)
        return RestPlan(path, grid_s, EndCondition(None), EndCondition(None), empty.astype(int), empty, empty, {})

    planner._family, planner.resolve = power_family, plain
    joint_jerk.floor = lambda z: FLOOR * max(float(np.max(z, initial=0.0)), 1e-6)
    try:
        return planner.plan(path, limits, robot=robot, method="bspline", grid=grid)
    finally:
        planner._family, planner.resolve, joint_jerk.floor = family, resolve, floor


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--grids", type=int, nargs="+", default=[50, 100, 200])
    parser.add_argument("--widths", type=float, nargs="+", help="compare these half-widths δ of route 1 instead")
    parser.add_argument("--floor", type=float, default=1e-14,
                        help="route 2's floor of z̄ in its jerk tangents, a fraction of the largest (pathpacer's: 1e-4)")
    args = parser.parse_args()
    global FLOOR
    FLOOR = args.floor
    if args.widths:
        return widths(args)
    robot = pp.robots.racer3(friction=False)
    limits = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)
    paths = [("A", pp.paths.paper("A"))] + [(f"random {seed}", pp.paths.random_joint_path(robot, seed, 5))
                                            for seed in range(args.seeds)]
    print("| path | N | free [s] | route 1 [s] (vs free) | route 2 [s] (vs free) | q̈(0) route 1, 2 [rad/s²] |")
    print("|---|---|---|---|---|---|")
    for name, path in paths:
        for n in args.grids:
            free = pp.plan(path, limits, robot=robot, method="bspline", grid=n, start_acceleration="free",
                           end_acceleration="free")

            one = pp.plan(path, limits, robot=robot, method="bspline", grid=n)
            try:
                two = route2(path, limits, robot, n)
                two_s = f"{two.duration_s:.4f} ({100 * (two.duration_s / free.duration_s - 1):+.2f} %)"
                a2 = np.abs(two.trajectory.at_time(0.0).qdd).max()  # its time law is slow (a loop): no sampling
            except pp.PathpacerError as err:
                two_s, a2 = type(err).__name__, np.nan
            a1 = np.abs(one.sample(1e-3).qdd[0]).max()
            print(f"| {name} | {n} | {free.duration_s:.4f} | {one.duration_s:.4f} "
                  f"({100 * (one.duration_s / free.duration_s - 1):+.2f} %) | {two_s} | {a1:.1e}, {a2:.1e} |",
                  flush=True)


def widths(args):
    import pathpacer.rest_points as rest_points
    robot = pp.robots.racer3(friction=False)
    paths = [(f"random {seed}", pp.paths.random_joint_path(robot, seed, 5)) for seed in range(args.seeds)]
    print("| jerk limit | N | " + " | ".join(f"δ = {w:g}" for w in args.widths) + " |")
    print("|---|---|" + "---|" * len(args.widths))
    default = rest_points.REST_WIDTH
    for share in (0.5, 20.0):
        limits = pp.Limits(jerk=share * pp.robots.RACER3_JERK_LIMIT)
        for n in args.grids:
            free = [pp.plan(path, limits, robot=robot, method="bspline", grid=n, start_acceleration="free",
                            end_acceleration="free").duration_s for _, path in paths]
            cells = []
            for width in args.widths:
                rest_points.REST_WIDTH = width
                try:
                    zero = [pp.plan(path, limits, robot=robot, method="bspline", grid=n).duration_s
                            for _, path in paths]
                finally:
                    rest_points.REST_WIDTH = default
                costs = [100 * (z / f - 1) for z, f in zip(zero, free)]
                cells.append(f"{np.median(costs):+.2f} % ({min(costs):+.2f} … {max(costs):+.2f})")
            print(f"| {100 * share:g} % | {n} | " + " | ".join(cells) + " |", flush=True)
    print("(each cell: median cost of zero end accelerations against free ones over the paths, and its range)")


if __name__ == "__main__":
    main()
