"""Profile families: how a method's variables map to z(s), which problem it builds, which backend solves it.

- ``linear``: piecewise-linear z on the grid, the max-speed LP (reachability by default, or HiGHS); velocity as
  column bounds.
- ``socp``: the same z, the min-time SOCP baseline (Clarabel).
- ``bspline``: z a clamped B-spline of the given degree and number of control points, the max-speed LP
  (HiGHS); velocity rows at the constraint points, since control points are not values of z.
"""

from __future__ import annotations

import numpy as np

from .formulations.max_speed_lp import build_max_speed_lp, trapezoid_weights
from .formulations.min_time_socp import build_min_time_socp
from .formulations.points import EvaluationPoints
from .formulations.rows import velocity_caps
from .errors import Infeasible
from .profiles import BSplineBasis, BSplineProfile, PiecewiseLinearProfile, linear_point_maps
from .rest_points import EndCondition
from .solvers import Backend

AT_REST = (EndCondition(0.0), EndCondition(0.0))


class PiecewiseLinearFamily:
    coarse_start = False  # its rows sit at the nodes already

    def __init__(self, grid: np.ndarray, method: str, backend: Backend, ends=AT_REST, stop_nodes=()):
        self.grid = grid
        self.method = method
        self.backend = backend  # reachability (default), or HiGHS row generation, or Clarabel for the SOCP
        self.ends = ends  # (start, end) EndCondition: the squared boundary speeds
        self.stop_nodes = np.asarray(stop_nodes, dtype=int)  # z = 0 there: the motion stops
        self.n_var = grid.size
        # a conic method takes the limits that have an exact cone (a frame point's acceleration norm) as cones
        self.conic = method == "socp"

    def initial_points(self, row_rule: str) -> EvaluationPoints:
        points = EvaluationPoints.for_rule(self.grid.size - 1, row_rule)
        if row_rule != "safe":
            return points
        # where the velocity rides its cap, z interpolated between the nodes' caps passes the cap curve
        # (v/q')² in between (up to 0.47 % at N = 100 on random Racer3 paths: 21 repair rounds in 20 plans,
        # 5 at N = 200; benchmarks/between_points.py): rows inside the intervals too, held only where they bind
        return points.joined(inner_points(self.grid, LINEAR_ROW_SPACING))

    def rows_label(self, row_rule: str) -> str:
        """Where the rows sit, for reports."""
        return row_rule

    def point_maps(self, points: EvaluationPoints):
        return linear_point_maps(self.grid, points.k, points.theta)

    def column_caps(self, node_caps):
        caps = node_caps.copy()
        caps[self.stop_nodes] = 0.0
        return caps

    def end_values(self):
        """z_start, z_end [1/s²] for node_bounds: the squared boundary speeds."""
        return self.ends[0].value, self.ends[1].value

    def caps_at_points(self, maps, node_caps, at, bounds):
        # z at a point is the interpolation of node values, each below its cap
        finite = np.where(np.isfinite(node_caps), node_caps, 0.0)
        caps = maps.value @ finite
        unbounded = (maps.value @ (~np.isfinite(node_caps)).astype(float)) > 0
        return np.where(unbounded, np.inf, caps)

    def objective_weights(self) -> np.ndarray:
        """w with ∫ z ds = w · z at the nodes."""
        return trapezoid_weights(self.grid)

    def problem(self, rows, col_caps, z_start, z_end, cones=None):
        if self.method == "socp":
            return build_min_time_socp(self.grid, rows, col_caps, z_start, z_end, cones)
        return build_max_speed_lp(trapezoid_weights(self.grid), rows, col_caps, z_start, z_end)

    def profile(self, x):
        return PiecewiseLinearProfile(self.grid, x)


class BSplineFamily:
    method = "bspline"
    conic = False
    coarse_start = True    # the sequential scheme's start may leave out the rows between the nodes

    def __init__(self, grid: np.ndarray, n_control: int, degree: int, backend: Backend, ends=AT_REST,
                 stretch=None):
        self.grid = grid
        self.stretch = stretch  # the Reparametrisation the grid is along (None: the path's own s), for its profiles
        self.backend = backend  # HiGHS row generation: 61 variables meet thousands of rows (row_generation.py)
        self.ends = ends  # (start, end) EndCondition: what the end control points are held to
        # knots on grid nodes: z'' has corners at knots, and so has the jerk; rows and the dense check sit at
        # the nodes, so they see every corner exactly instead of sampling around it
        spans = n_control - degree
        nodes = np.round(np.linspace(0, grid.size - 1, spans + 1)).astype(int)
        self.basis = BSplineBasis(grid[0], grid[-1], n_control, degree, breaks=grid[nodes])
        self.n_var = n_control

    def rows_label(self, row_rule: str) -> str:
        """Where the rows sit, for reports (whatever row_rule)."""
        return "nodes and points inside the intervals"

    def initial_points(self, row_rule: str) -> EvaluationPoints:
        # a B-spline z bends between its rows: with rows at the nodes and quarter points at N = 100, its
        # acceleration (mostly next to the path ends, where z rises from rest) and jerk passed their limits
        # between them in 10 of 20 random Racer3 plans (a repair round each); at fifths and tenths in the
        # two intervals at either end, in 1 (benchmarks/between_points.py). Row generation holds only the
        # rows that bind.
        n = self.grid.size - 1
        nodes = EvaluationPoints.for_rule(n, "nodes", velocity=True)
        ends = np.unique(np.clip([0, 1, n - 2, n - 1], 0, n - 1))
        finer = np.array([0.1, 0.3, 0.5, 0.7, 0.9])
        near_ends = EvaluationPoints(np.repeat(ends, finer.size), np.tile(finer, ends.size),
                                     np.ones(ends.size * finer.size, dtype=bool))
        return nodes.joined(inner_points(self.grid, BSPLINE_ROW_SPACING, at_least=3)).joined(near_ends)

    def point_maps(self, points: EvaluationPoints):
        return self.basis.point_maps(points.positions(self.grid))

    def column_caps(self, node_caps):
        return np.full(self.n_var, np.inf)

    def end_values(self):
        """z_start, z_end [1/s²] for node_bounds: p_0 (and p_1 with a given slope) at the start, p_last (and the
        one before) at the end; None where the end is free. z'(start) = d (p_1 − p_0) / (t_{d+1} − t_1) on clamped
        knots, and likewise at the end."""
        t, d = self.basis.knots, self.basis.degree
        out = []
        for condition, span, sign in ((self.ends[0], t[d + 1] - t[1], 1.0), (self.ends[1], t[-2] - t[-d - 2], -1.0)):
            if condition.value is None or condition.slope is None:
                out.append(condition.value)
                continue
            inner = condition.value + sign * condition.slope * span / d
            if inner < 0:
                raise Infeasible(f"the path acceleration asked at a moving end slows the motion so fast that the "
                                 f"B-spline z would turn negative within its first knot span (control point "
                                 f"{inner:.4g} 1/s²); ask a smaller deceleration there, or a finer grid.")
            out.append((condition.value, inner))
        return tuple(out)

    def caps_at_points(self, maps, node_caps, at, bounds):
        # every B-spline point has its speed rows, so its own caps bound z there
        return velocity_caps(at, bounds)

    def objective_weights(self) -> np.ndarray:
        """w with ∫ z ds = w · p."""
        return self.basis.integrals()

    def anchors(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each inner control point's nearest point among ``s`` (M,) to its Greville abscissa, each point used
        once: (columns, point indices), for a start basis that makes a row at that point active."""
        order = np.argsort(s)
        greville = self.basis.greville()[1:-1]
        nearest = order[np.clip(np.searchsorted(s[order], greville), 0, s.size - 1)]
        before = order[np.clip(np.searchsorted(s[order], greville) - 1, 0, s.size - 1)]
        nearest = np.where(np.abs(s[before] - greville) < np.abs(s[nearest] - greville), before, nearest)
        points, first = np.unique(nearest, return_index=True)
        return 1 + first, points

    def guess(self, s: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Control points whose z roughly follows z (M,) at ``s``: p_i = z at the Greville abscissa."""
        order = np.argsort(s)
        return np.interp(self.basis.greville(), s[order], z[order])

    def problem(self, rows, col_caps, z_start, z_end):
        return build_max_speed_lp(self.objective_weights(), rows, col_caps, z_start, z_end)

    def profile(self, x):
        return BSplineProfile(self.basis, x, self.grid, stretch=self.stretch)


# rows inside the grid intervals at most this fraction of the path apart: the excess between rows falls with
# the square of their spacing, and at N = 100 on random Racer3 paths these left no repair round in 20 plans
# (linear) and 1 in 20 (bspline); finer grids need fewer inner rows (none for linear from N = 300 on)
LINEAR_ROW_SPACING = 1 / 300
BSPLINE_ROW_SPACING = 1 / 500


def inner_points(grid: np.ndarray, spacing: float, at_least: int = 0) -> EvaluationPoints:
    """Evenly spaced points inside every interval of ``grid``, at most ``spacing`` of the path apart (and at
    least ``at_least`` per interval), each with its velocity row."""
    widths = np.diff(grid) / (grid[-1] - grid[0])
    count = np.maximum(np.ceil(widths / spacing - 1e-9).astype(int) - 1, at_least)
    k = np.repeat(np.arange(widths.size), count)
    rank = np.arange(k.size) - np.repeat(np.cumsum(count) - count, count)  # 0, 1, … within each interval
    return EvaluationPoints(k, (rank + 1) / (count[k] + 1), np.ones(k.size, dtype=bool))


def default_control_points(n_intervals: int, degree: int) -> int:
    """The paper's ratio: 61 control points for N = 100 grid intervals."""
    return max(degree + 1, int(round(0.6 * n_intervals)) + 1)
