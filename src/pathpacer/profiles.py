"""Speed-profile families z(s) = ṡ² and their exact time laws."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.interpolate import BSpline


@dataclass(frozen=True)
class DensePoints:
    """A profile evaluated at points: arrays (N, P) for P points in each of N intervals, or flat (M,).

    ``s`` path parameter, ``z`` squared path speed [1/s²], ``dz`` = z', ``d2z`` = z'' (one-sided at the ends,
    the interval's own), ``t`` time [s] at each point (None where not asked for).
    """

    s: np.ndarray
    z: np.ndarray
    dz: np.ndarray
    d2z: np.ndarray
    t: np.ndarray | None


def regular_points(profile, points_per_interval: int) -> DensePoints:
    n = profile.grid.size - 1
    u = np.linspace(0.0, 1.0, points_per_interval + 2)
    k = np.repeat(np.arange(n), u.size)
    flat = profile.at_points(k, np.tile(u, n))
    return DensePoints(*(x.reshape(n, u.size) for x in (flat.s, flat.z, flat.dz, flat.d2z, flat.t)))


class PiecewiseLinearProfile:
    """z linear on each interval of ``grid``: s̈ = z'/2 is constant there, so s(t) is an exact quadratic.

    ``grid`` (N+1,) path parameter, ``z`` (N+1,) squared path speed at the nodes [1/s²], z ≥ 0.
    """

    kind = "linear"

    def __init__(self, grid: np.ndarray, z: np.ndarray):
        self.grid = np.asarray(grid, dtype=float)
        # the solver returns z within its feasibility tolerance; a −1e-12 is zero speed, not an error
        self.z = np.maximum(np.asarray(z, dtype=float), 0.0)
        self.delta = np.diff(self.grid)
        self.speed = np.sqrt(self.z)                               # ṡ at the nodes [1/s]
        self.path_acceleration = np.diff(self.z) / (2 * self.delta)  # s̈ per interval [1/s²]
        with np.errstate(divide="ignore"):
            self.interval_durations = 2 * self.delta / (self.speed[:-1] + self.speed[1:])
        self.node_times = np.concatenate([[0.0], np.cumsum(self.interval_durations)])

    @property
    def duration_s(self) -> float:
        return float(self.node_times[-1])

    @property
    def stalled_intervals(self) -> np.ndarray:
        """Intervals where z is zero at both ends: the motion would never get across them."""
        return np.flatnonzero(~np.isfinite(self.interval_durations))

    @property
    def stalled_grid_intervals(self) -> np.ndarray:
        """The grid intervals the motion never gets across."""
        return self.stalled_intervals

    def stalled_position(self) -> float:
        return float(self.grid[self.stalled_intervals[0]])

    def dense(self, points_per_interval: int) -> DensePoints:
        """Both ends of every interval plus ``points_per_interval`` evenly spaced inside it: arrays (N, P)."""
        return regular_points(self, points_per_interval)

    def at_points(self, k: np.ndarray, theta: np.ndarray, with_time: bool = True) -> DensePoints:
        """The profile at θ ∈ [0, 1] of intervals k (z' and z'' those of interval k): flat arrays (``t`` None
        unless ``with_time``)."""
        k, theta = np.asarray(k), np.asarray(theta, dtype=float)
        s = self.grid[k] + self.delta[k] * theta
        z = self.z[k] + (self.z[k + 1] - self.z[k]) * theta
        dz = (self.z[k + 1] - self.z[k]) / self.delta[k]
        t = None
        if with_time:
            with np.errstate(invalid="ignore", divide="ignore"):  # 0/0 at a start from rest: t = t_k there
                t = self.node_times[k] + 2 * (s - self.grid[k]) / (self.speed[k] + np.sqrt(z))
            t = np.where(theta == 0, self.node_times[k], t)
        return DensePoints(s, z, dz, np.zeros_like(s), t)

    def at_time(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """s, ṡ [1/s], s̈ [1/s²], s⃛ [1/s³] at times ``t`` [s] (clipped to [0, duration])."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        k = np.clip(np.searchsorted(self.node_times, t, side="right") - 1, 0, self.delta.size - 1)
        u = t - self.node_times[k]
        acc = self.path_acceleration[k]
        speed = self.speed[k] + acc * u
        s = np.minimum(self.grid[k] + self.speed[k] * u + 0.5 * acc * u**2, self.grid[k + 1])
        return s, np.maximum(speed, 0.0), acc, np.zeros_like(t)


def linear_point_maps(grid: np.ndarray, k: np.ndarray, theta: np.ndarray):
    """PointMaps of a piecewise-linear z at points θ ∈ [0, 1] of intervals k: nodes k and k + 1, z'' = 0."""
    from .formulations.rows import PointMaps
    k, theta = np.asarray(k), np.asarray(theta, dtype=float)
    width = np.diff(grid)[k]
    values = np.stack([np.stack([1.0 - theta, theta], axis=1),
                       np.stack([-1.0 / width, 1.0 / width], axis=1),
                       np.zeros((k.size, 2))])
    return PointMaps.from_bands(np.stack([k, k + 1], axis=1), values, grid.size)


class BSplineBasis:
    """Clamped B-spline basis of ``degree`` with ``n_control`` control points on [s_start, s_end].

    z(s) = Σ p_i B_i(s); p_i ≥ 0 keeps z ≥ 0 everywhere; z(s_start) = p_0 and z(s_end) = p_last.
    ``breaks``: the distinct knots from s_start to s_end (n_control − degree + 1 of them); uniform by default.
    """

    def __init__(self, s_start: float, s_end: float, n_control: int, degree: int = 3, breaks=None):
        if degree < 1 or n_control < degree + 1:
            raise ValueError(f"a degree-{degree} B-spline needs at least {degree + 1} control points")
        interior = np.linspace(s_start, s_end, n_control - degree + 1) if breaks is None else np.asarray(breaks, float)
        if interior.size != n_control - degree + 1 or np.any(np.diff(interior) <= 0):
            raise ValueError("breaks must be n_control − degree + 1 increasing values")
        self.knots = np.concatenate([np.full(degree, s_start), interior, np.full(degree, s_end)])
        self.degree = degree
        self.n_control = n_control
        self._differences: dict[int, np.ndarray] = {}
        self._last_quadrature = None

    def integrals(self) -> np.ndarray:
        """∫ B_i ds = (t_{i+d+1} − t_i) / (d + 1), so that ∫ z ds = integrals · p."""
        t, d = self.knots, self.degree
        return (t[d + 1:] - t[:-d - 1]) / (d + 1)

    def greville(self) -> np.ndarray:
        """The Greville abscissae (mean of each basis function's d inner knots): where control point i acts most,
        and z ≈ p_i for a slowly varying z."""
        t, d = self.knots, self.degree
        inner_sums = np.convolve(t[1:-1], np.ones(d), mode="valid")  # Σ t_{i+1} … t_{i+d}
        return inner_sums / d

    def point_maps(self, s: np.ndarray):
        """PointMaps at ``s``: the basis and its first two derivatives, each point's d + 1 columns as a band."""
        from .formulations.rows import PointMaps
        s = np.asarray(s, dtype=float)
        starts, bands = zip(*(self._derivative_band(s, order) for order in range(3)))
        # every order's band starts at the same column (span − d) on clamped knots; merged generally all the same
        first = np.minimum.reduce(starts)
        width = int(max((start - first).max(initial=0) for start in starts)) + self.degree + 1
        values = np.zeros((3, s.size, width))
        rows = np.arange(s.size)[:, None]
        for order, (start, band) in enumerate(zip(starts, bands)):
            values[order, rows, (start - first)[:, None] + np.arange(band.shape[1])] = band
        columns = np.minimum(first[:, None] + np.arange(width), self.n_control - 1)
        real = first[:, None] + np.arange(width) < self.n_control
        values[:, ~real] = 0.0
        return PointMaps.from_bands(columns, values, self.n_control, real)

    def _difference(self, order) -> np.ndarray:
        """D with Σ p_i B_i^{(order)} = Σ (D p)_i B_i^{d-order} on the inner knots; it depends on the knots only.

        D is banded: row i touches p_i … p_{i+order}; returned as its band (rows, order + 1)."""
        if order not in self._differences:
            t, d, n = self.knots, self.degree, self.n_control
            band = np.ones((n, 1))
            for m in range(order):
                k = d - m
                tt = t[m:t.size - m]
                span = tt[k + 1:-1] - tt[1:-k - 1]
                with np.errstate(divide="ignore", invalid="ignore"):
                    factor = np.where(span > 0, k / span, 0.0)
                # (D p)_i = factor_i ((D_prev p)_{i+1} − (D_prev p)_i): the next band, one wider
                wider = np.zeros((band.shape[0] - 1, band.shape[1] + 1))
                wider[:, 1:] += band[1:]
                wider[:, :-1] -= band[:-1]
                band = factor[:, None] * wider
            self._differences[order] = band
        return self._differences[order]

    def _derivative_band(self, s, order) -> tuple[np.ndarray, np.ndarray]:
        """The ``order``-th derivative of the basis at ``s`` (M,) as (first column (M,), values (M, d + 1)).

        The derivative of Σ p_i B_i^d is Σ (D p)_i B_i^{d-order} on the inner knots: the lower-degree design
        (k + 1 columns from c) times D's band (row i touches i … i + order) touches columns c … c + d."""
        t, d = self.knots, self.degree
        k = d - order
        tt = t[order:t.size - order]
        if k == 0:
            start, design = _degree0_span(s, tt), np.ones((s.size, 1))
        else:
            matrix = BSpline.design_matrix(np.clip(s, tt[k], tt[-k - 1]), tt, k)  # k + 1 entries per row
            start, design = matrix.indices[::k + 1], matrix.data.reshape(s.size, k + 1)
        band = self._difference(order)
        values = np.zeros((s.size, d + 1))
        for a in range(k + 1):
            values[:, a:a + order + 1] += design[:, a:a + 1] * band[start + a]
        return start, values

    def quadrature(self, grid: np.ndarray, spans_per_interval: int):
        """The time law's quadrature on ``grid``: span breaks (S+1,), Gauss points s (S, 12) and their weights,
        kept for the last grid asked for: every profile of a plan uses them."""
        key = (grid.tobytes(), spans_per_interval)
        if self._last_quadrature is None or self._last_quadrature[0] != key:
            fine = np.linspace(0.0, 1.0, spans_per_interval + 1)[:-1]
            breaks = np.concatenate([(grid[:-1, None] + np.diff(grid)[:, None] * fine).ravel(), grid[-1:]])
            self._last_quadrature = (key, (breaks, *_gauss_nodes(breaks[:-1], breaks[1:])))
        return self._last_quadrature[1]

    def spline(self, p: np.ndarray) -> BSpline:
        return BSpline(self.knots, np.asarray(p, dtype=float), self.degree)


_GAUSS = np.polynomial.legendre.leggauss(12)
# a span whose smaller end z is below this fraction of its largest z is integrated on pieces halving towards
# that end: 12 Gauss points integrate 1/√z to rounding error where z changes by less than a factor 2 on a
# piece, but to only 1e-6…1e-4 where z ≈ ε + c·s falls to 1e-1…1e-3 of its largest (issue 9, class 1: at a
# near-rest end the time of a part span then jumped by 3.5e-5 s where the partial span stopped being graded)
GRADED_BELOW = 0.5
GRADE_LEVELS = 52       # at most this many halvings
INNERMOST_ULPS = 2.0**20  # the shortest piece, in float spacings of s there: Gauss points on it stay distinct
STALL_SLOPE = 1e-12     # z = 0 at a span end with a slope into the span below this (relative to the span's
# largest z, per span width): z ≈ c s² there, and the time to cross is infinite


def _gauss_nodes(a, b):
    """Gauss–Legendre points s and weights on spans [a, b]: arrays (..., 12)."""
    nodes, weights = _GAUSS
    a, b = np.asarray(a, dtype=float)[..., None], np.asarray(b, dtype=float)[..., None]
    return a + (b - a) * 0.5 * (nodes + 1.0), 0.5 * weights * (b - a)


def _near_end_time(z0, slope, curvature, h):
    """∫₀ʰ dx/√(z₀ + z₀′x + c x²) (arrays): the time across the innermost piece at a span end where z (nearly)
    vanishes, z₀′ the slope into the span, c = z″/2 (the linear law where c ≤ 0), written so that nothing
    cancels when c·h ≪ z₀′ (log1p of the difference of the two ends)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        root0, root_h = np.sqrt(z0), np.sqrt(np.maximum(z0 + slope * h + curvature * h * h, 0.0))
        linear = 2.0 * h / (root_h + root0)
        c = np.maximum(curvature, 0.0)
        rc = np.sqrt(c)
        rise = 2.0 * rc * (slope * h + c * h * h) / (root_h + root0) + 2.0 * c * h
        quadratic = np.log1p(rise / (2.0 * rc * root0 + slope)) / rc
    return np.where(curvature > 0.0, quadratic, linear)


def _integrate(weights, z):
    """Σ weights / √z over the last axis; a span of zero length (zero weights) takes no time."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sum(np.where(weights > 0, weights / np.sqrt(z), 0.0), axis=-1)


def _degree0_span(s, t):
    """The piecewise-constant basis function that is 1 at each of ``s`` (B_i = 1 on [t_i, t_{i+1}), the last
    span closed)."""
    n = t.size - 1
    idx = np.clip(np.searchsorted(t, s, side="right") - 1, 0, n - 1)
    while np.any((t[idx + 1] - t[idx]) == 0):  # skip empty spans
        empty = (t[idx + 1] - t[idx]) == 0
        idx = np.where(empty, idx - 1, idx)
    return idx


class BSplineProfile:
    """z(s) a B-spline: z, z', z'' continuous for degree ≥ 3, so q⃛ is continuous on a C³ path.

    The time law t(s) = ∫ ds/√z is integrated with 12-point Gauss–Legendre on each of ``spans_per_interval``
    spans of a grid interval (how 1, 2, 4 and 8 spans compare: docs/methods.md). Where z at one end of a span
    (or of the part of a span up to s) is below half its largest there, the span is integrated on pieces
    halving towards that end, as many as make z change by less than a factor 1.25 on the innermost one, so
    that t(s) is exact to rounding wherever z is positive, however small (a span where z dips below half of
    both ends is split at its lowest point first). Where z vanishes at that end, the
    innermost piece takes the exact time of z's degree-2 Taylor polynomial there: finite where z ≈ c·s (the
    motion starts or stops), infinite where z and z' both vanish (z ≈ c s²): the motion never gets across
    (``stalled_intervals``), instead of a finite number that a quadrature would make of it.
    """

    kind = "bspline"

    def __init__(self, basis: BSplineBasis, p: np.ndarray, grid: np.ndarray, spans_per_interval: int = 2,
                 stretch=None):
        self.basis = basis
        #: the parameter the profile is along: None for the user's path parameter s, or the stretched σ of a plan
        #: that comes to rest (a ``pathpacer.rest_points.Reparametrisation``, s = φ(σ)); ``grid`` and every
        #: position the profile takes or gives are then σ
        self.stretch = stretch
        self.p = np.maximum(np.asarray(p, dtype=float), 0.0)  # solver tolerance: −1e-12 is zero
        self.grid = np.asarray(grid, dtype=float)
        self._z = basis.spline(self.p)
        self._derivatives: dict[int, BSpline] = {}  # made when first asked for: an SCP iterate needs none
        self._breaks, s, weights = basis.quadrature(self.grid, spans_per_interval)
        self._span_times = self._span_time(self._breaks[:-1], self._breaks[1:], (s, weights))
        self._break_times = np.concatenate([[0.0], np.cumsum(self._span_times)])

    @cached_property
    def z(self) -> np.ndarray:
        """z at the grid points [1/s²]."""
        return self.z_at(self.grid)

    @cached_property
    def speed(self) -> np.ndarray:
        """ṡ at the grid points [1/s]."""
        return np.sqrt(self.z)

    def z_at(self, s):
        return np.maximum(self._z(s), 0.0)

    def dz_at(self, s):
        return self._derivative(1)(s)

    def d2z_at(self, s):
        return self._derivative(2)(s) if self.basis.degree >= 2 else np.zeros_like(np.asarray(s, dtype=float))

    def _derivative(self, order: int) -> BSpline:
        if order not in self._derivatives:
            self._derivatives[order] = self._z.derivative(order)
        return self._derivatives[order]

    @property
    def duration_s(self) -> float:
        return float(self._break_times[-1])

    @property
    def stalled_intervals(self) -> np.ndarray:
        """Spans of the time law (``spans_per_interval`` per grid interval) the motion never gets across."""
        return np.flatnonzero(~np.isfinite(self._span_times))

    @property
    def stalled_grid_intervals(self) -> np.ndarray:
        """The grid intervals that hold a stalled span."""
        k = np.searchsorted(self.grid, self._breaks[self.stalled_intervals], side="right") - 1
        return np.unique(np.clip(k, 0, self.grid.size - 2))

    def stalled_position(self) -> float:
        return float(self._breaks[self.stalled_intervals[0]])

    @property
    def path_acceleration(self) -> np.ndarray:
        """s̈ = z'/2 at the grid points [1/s²]."""
        return 0.5 * self.dz_at(self.grid)

    def _span_time(self, a, b, nodes=None) -> np.ndarray:
        """∫ ds/√z over spans [a, b] (a ≤ b, any shape; ``nodes``: their Gauss points and weights if known)."""
        a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
        s, weights = _gauss_nodes(a, b) if nodes is None else nodes
        z = self.z_at(s)
        za, zb = self.z_at(a), self.z_at(b)
        large = np.maximum(np.maximum(za, zb), z.max(axis=-1))
        # z dipping inside a span well below both ends: split at its lowest point, each part graded towards it
        dip = (z.min(axis=-1) < GRADED_BELOW * np.minimum(za, zb)) & (b > a)
        graded = (np.minimum(za, zb) < GRADED_BELOW * large) & (b > a) & ~dip
        time = np.array(_integrate(weights, z), dtype=float)
        if graded.any():
            time[graded] = self._graded_time(a[graded], b[graded], large[graded])
        if dip.any():
            low = self._lowest(a[dip], b[dip], np.take_along_axis(s[dip], z[dip].argmin(axis=-1)[:, None], -1)[:, 0])
            time[dip] = self._span_time(a[dip], low) + self._span_time(low, b[dip])
        return time

    def _lowest(self, a, b, s):
        """The lowest point of z in each span [a, b] from a point ``s`` near it (Newton steps on z′ = 0, kept in
        the span and only where they lower z)."""
        for _ in range(8):
            with np.errstate(divide="ignore", invalid="ignore"):
                step = np.clip(s - self.dz_at(s) / self.d2z_at(s), a, b)
            s = np.where(np.isfinite(step) & (self.z_at(step) <= self.z_at(s)), step, s)
        return s

    def _graded_time(self, a, b, large) -> np.ndarray:
        """∫ ds/√z over spans [a, b] (M,) whose largest z is ``large``, on pieces halving towards the end with
        the smaller z, enough that z rises by less than a quarter of its value there on the innermost piece;
        where z vanishes there, or would need pieces too short for the s they sit at (INNERMOST_ULPS), the
        innermost piece takes the time of z's Taylor polynomial of degree 2 there (``_near_end_time``), finite
        where z ≈ c·x; infinite where z and its slope into the span both vanish at that end."""
        toward_b = self.z_at(b) < self.z_at(a)
        near, far = np.where(toward_b, b, a), np.where(toward_b, a, b)
        small, width = self.z_at(near), np.abs(far - near)
        into = np.maximum(self.dz_at(near) * np.sign(far - near), 0.0)  # z′ into the span, per unit of s
        rise = np.maximum(large - small, into * width)  # z − small ≲ rise · x/width near that end, x from there
        shortest = INNERMOST_ULPS * np.spacing(np.abs(near))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            most = np.clip(np.floor(np.log2(width / shortest)), 1, GRADE_LEVELS)
            needed = np.where(small > 0.0, np.ceil(np.log2(rise / small)) + 2.0, np.inf)
        levels = np.clip(np.nan_to_num(needed, nan=np.inf, posinf=np.inf), 1, most).astype(int)
        linear = needed > most  # the innermost piece too short for Gauss points: z ≈ small + into · x there
        # piece k of a span covers x/width in [2^-(k+1), 2^-k] for k < L, the innermost [0, 2^-L]
        counts = levels + 1
        span = np.repeat(np.arange(a.size), counts)
        k = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        innermost = k == levels[span]
        outer, inner = 0.5 ** k, np.where(innermost, 0.0, 0.5 ** (k + 1))
        x0, x1 = near[span] + (far - near)[span] * inner, near[span] + (far - near)[span] * outer
        s, weights = _gauss_nodes(np.minimum(x0, x1), np.maximum(x0, x1))
        pieces = _integrate(weights, self.z_at(s))
        closed = innermost & linear[span]
        if closed.any():
            m = span[closed]
            pieces[closed] = _near_end_time(small[m], into[m], 0.5 * self.d2z_at(near[m]), width[m] * 0.5 ** k[closed])
        time = np.bincount(span, weights=pieces, minlength=a.size)
        stalled = (small <= 0.0) & (into * width <= STALL_SLOPE * large)
        return np.where(stalled, np.inf, time)

    def time_at(self, s) -> np.ndarray:
        """t(s) [s] for path parameters ``s``."""
        s = np.clip(np.asarray(s, dtype=float), self._breaks[0], self._breaks[-1])
        j = np.clip(np.searchsorted(self._breaks, s, side="right") - 1, 0, self._breaks.size - 2)
        a, b = self._breaks[j], self._breaks[j + 1]
        # integrate from the span end with the smaller z: the part from there to s is graded towards it as the
        # whole span is, so that t(s) is continuous at the span's other end
        from_end = self.z_at(b) < self.z_at(a)
        part = self._span_time(np.where(from_end, s, a), np.where(from_end, b, s))
        return np.where(from_end, self._break_times[j + 1] - part, self._break_times[j] + part)

    def dense(self, points_per_interval: int) -> DensePoints:
        """Both ends of every interval plus ``points_per_interval`` evenly spaced inside it: arrays (N, P)."""
        return regular_points(self, points_per_interval)

    def at_points(self, k: np.ndarray, theta: np.ndarray, with_time: bool = True) -> DensePoints:
        """The profile at θ ∈ [0, 1] of grid intervals k: flat arrays (``t`` None unless ``with_time``)."""
        s = self.grid[np.asarray(k)] + np.diff(self.grid)[np.asarray(k)] * np.asarray(theta, dtype=float)
        return DensePoints(s, self.z_at(s), self.dz_at(s), self.d2z_at(s), self.time_at(s) if with_time else None)

    def at_time(self, t):
        """s, ṡ, s̈, s⃛ at times ``t`` [s]: s(t) by safeguarded Newton steps on t(s) within its span."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        j = np.clip(np.searchsorted(self._break_times, t, side="right") - 1, 0, self._breaks.size - 2)
        low, high = self._breaks[j].copy(), self._breaks[j + 1].copy()
        s = 0.5 * (low + high)
        last_step, step_before = high - low, high - low
        active = np.arange(t.size)  # the times still being solved for: each converges on its own
        for _ in range(200):
            x, lo, hi = s[active], low[active], high[active]
            error = self.time_at(x) - t[active]
            lo, hi = np.where(error < 0, x, lo), np.where(error >= 0, x, hi)
            newton = x - error * np.sqrt(self.z_at(x))
            # Newton where it stays in the bracket and converges fast; near z = 0 it crawls: bisect there
            # (as rtsafe: against the step before the last, or one bisection would make every later step bisect)
            fast = (newton >= lo) & (newton <= hi) & (np.abs(newton - x) < 0.5 * step_before[active])
            x_new = np.where(error == 0, x, np.where(fast, newton, 0.5 * (lo + hi)))  # a root found stays
            step_before[active], last_step[active] = last_step[active], np.abs(x_new - x)
            s[active], low[active], high[active] = x_new, lo, hi
            scale = 4e-16 * (1.0 + np.abs(x_new))
            active = active[(last_step[active] > scale) & (hi - lo > scale)]
            if not active.size:
                break
        s = np.where(t >= self.duration_s, self._breaks[-1], np.where(t <= 0.0, self._breaks[0], s))  # the ends exactly
        z = self.z_at(s)
        root = np.sqrt(z)
        return s, root, 0.5 * self.dz_at(s), 0.5 * self.d2z_at(s) * root
