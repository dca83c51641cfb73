"""Where the motion is at rest (a path end, a stop along the path), and how a smooth profile gets there.

From rest with zero acceleration and bounded jerk, s ∝ t³ and z = ṡ² ∝ s^{4/3}, which no spline in s can
represent; a B-spline z with z = z' = 0 at a rest end behaves like c·s² instead, and the motion never leaves
(the time ∫ ds/√z diverges). So the B-spline method plans along a stretched parameter σ, s = φ(σ):

- ``ZERO`` rest point σ_r: φ'(σ_r) = φ''(σ_r) = 0, so the path q(φ(σ)) has zero first and second derivatives
  there and q̇ = q̈ = 0 whatever the squared σ-speed w = σ̇² (the jerk there is q' φ''' w^{3/2});
- ``FREE`` rest point: φ'(σ_r) = 0 only, so q̈ = q' φ'' w there: a step of acceleration from rest, as a
  profile z with z(0) = 0, z'(0) > 0 gives (the behaviour of ``end_acceleration="free"``).

Either way w stays positive at the rest point, so the time law ∫ dσ/√w has no singularity there, and a stop
along the path is passed in one profile, its dwell added to the samples. φ' = c ν around each rest point,
ν(x) = 1 − (1 − (x/δ)²)^4 (ZERO) or 1 − (1 − |x|/δ)^4 (FREE) for |x| < δ, φ' = c elsewhere: ν joins 1 with
three continuous derivatives, so φ is C⁴ and q(φ(σ)) keeps the path's continuity up to q'''. The
piecewise-linear methods need none of this: their z is linear from rest (z(0) = 0, z' > 0), and a stop is a
grid node where z = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial

from .errors import InvalidInput
from .path import JointPath, PathSamples

ZERO, FREE = "zero", "free"
#: half-width δ of the stretch around each rest point, in σ (a fraction of the path): narrower ones fall into
#: a knot span or two of the profile, and cost duration (docs/methods.md, "Starting and stopping")
REST_WIDTH = 0.2
#: a stop closer than this to a grid node moves that node onto it (as a fraction of the node's interval)
SNAP_FRACTION = 0.25

# 1 − ν as a polynomial in u = |x|/δ ∈ [0, 1]; per kind the coefficients (lowest first, padded to one length)
# of its integral from 0, itself and its first two derivatives
_DEFICIT = {ZERO: Polynomial([1, 0, -1]) ** 4, FREE: Polynomial([1, -1]) ** 4}
_DEFICIT_INTEGRAL = {kind: p.integ() for kind, p in _DEFICIT.items()}
_COEFFICIENTS = {kind: np.array([np.pad(q.coef, (0, 10 - q.coef.size))
                                 for q in (_DEFICIT_INTEGRAL[kind], p, p.deriv(1), p.deriv(2))])
                 for kind, p in _DEFICIT.items()}
# dν/du at u = 0 of a FREE notch: s̈ at the rest point is ±c (4/δ) w there
_FREE_SLOPE = 4.0


def _horner(coefficients, u):
    """The polynomials with ``coefficients`` (M, K, D) (lowest first) at u (M,): (K, M)."""
    value = np.zeros(coefficients.shape[:2])
    for d in range(coefficients.shape[2] - 1, -1, -1):
        value = value * u[:, None] + coefficients[:, :, d]
    return value.T


@dataclass(frozen=True)
class RestPoint:
    """A point of the path where the motion is at rest: ``s`` the path parameter, ``kind`` ZERO or FREE, and
    on which sides of it the motion lies (``before``, ``after``)."""

    s: float
    kind: str
    before: bool
    after: bool


class Reparametrisation:
    """s = φ(σ), σ ∈ [0, 1] onto s ∈ [0, 1], stretched around ``rest_points`` (RestPoint each), with half-width
    ``width`` (δ, narrower where rest points are closer than their half-widths allow).

    ``sigma`` (R,) the rest points' σ, ``scale`` c = φ' away from them, ``delta`` δ."""

    def __init__(self, rest_points: list[RestPoint], width: float = REST_WIDTH):
        self.rest_points = sorted(rest_points, key=lambda r: r.s)
        s = np.array([r.s for r in self.rest_points])
        self._unit = np.array([float(_DEFICIT_INTEGRAL[r.kind](1.0)) for r in self.rest_points])
        before = np.array([float(r.before) for r in self.rest_points])
        after = np.array([float(r.after) for r in self.rest_points])
        # each σ-gap between neighbours (and to the ends) must hold the half-widths that reach into it
        needed = np.concatenate([before[:1], after[:-1] + before[1:], after[-1:]])
        delta = float(width)
        for _ in range(200):
            total = float(np.sum(self._unit * (before + after))) * delta
            scale = 1.0 / (1.0 - total)
            # φ(σ_r) = c (σ_r − deficit left of σ_r) = s_r
            left = np.concatenate([[0.0], np.cumsum(self._unit * (before + after))])[:-1] + self._unit * before
            sigma = s / scale + left * delta
            gaps = np.diff(np.concatenate([[0.0], sigma, [1.0]]))
            if total < 0.5 and np.all(gaps >= needed * delta * (1 + 1e-9)):
                break
            delta *= 0.8
        sigma = np.where(s <= 0.0, 0.0, np.where(s >= 1.0, 1.0, sigma))  # the ends exactly (1/c + … rounds)
        self.delta, self.scale, self.sigma, self._s = delta, scale, sigma, s
        self._left_of = np.concatenate([[0.0], np.cumsum(self._unit * (before + after))]) * delta
        self._before, self._after = before.astype(bool), after.astype(bool)
        self._coefficients = np.array([_COEFFICIENTS[r.kind] for r in self.rest_points]).reshape(-1, 4, 10)

    def same_as(self, other) -> bool:
        """Whether ``other`` is the same φ (the same rest points and half-width)."""
        return other is self or (isinstance(other, Reparametrisation) and other.rest_points == self.rest_points
                                 and other.delta == self.delta)

    def evaluate(self, sigma) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """φ, φ′, φ″, φ‴ at ``sigma`` (M,)."""
        sigma = np.asarray(sigma, dtype=float)
        c, delta = self.scale, self.delta
        if not self.rest_points:
            return sigma.copy(), np.full(sigma.shape, c), np.zeros(sigma.shape), np.zeros(sigma.shape)
        flat = sigma.ravel()
        i = np.searchsorted(0.5 * (self.sigma[1:] + self.sigma[:-1]), flat)  # the nearest rest point
        x = flat - self.sigma[i]
        before, after, unit = self._before[i], self._after[i], self._unit[i]
        # the side of the rest point σ is on: at an end of the path the one side there is (a σ rounded past an
        # end rest point must not read the notch mirrored: φ″ of a free end flipped its sign at σ = 1)
        side = np.where(before & after, np.where(x < 0, -1.0, 1.0), np.where(after, 1.0, -1.0))
        u = np.minimum(np.abs(x) / delta, 1.0)
        integral, g, dg, d2g = _horner(self._coefficients[i], u)
        # the deficit up to σ: the notches wholly to the left, then this one's from its left end
        own = np.where(side < 0, np.where(before, unit - integral, 0.0),
                       np.where(before, unit, 0.0) + np.where(after, integral, 0.0))
        phi = np.clip(c * (flat - self._left_of[i] - delta * own), 0.0, 1.0)
        phi = np.where(x == 0, self._s[i], phi)  # the rest points themselves exactly
        return tuple(v.reshape(sigma.shape) for v in (phi, c * (1.0 - g), -c * side * dg / delta, -c * d2g / delta**2))

    def parameter(self, s) -> np.ndarray:
        """σ with φ(σ) = s, for ``s`` (M,) in [0, 1]: Newton steps kept inside a bisection bracket."""
        s = np.asarray(s, dtype=float)
        low, high = np.zeros_like(s), np.ones_like(s)
        sigma = np.clip(s, 0.0, 1.0)
        for _ in range(100):
            phi, d1, _, _ = self.evaluate(sigma)
            error = phi - s
            low, high = np.where(error < 0, sigma, low), np.where(error >= 0, sigma, high)
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = sigma - error / d1
            inside = np.isfinite(newton) & (newton >= low) & (newton <= high)
            step = np.where(error == 0, sigma, np.where(inside, newton, 0.5 * (low + high)))
            done = (np.abs(step - sigma) <= 1e-15) | (high - low <= 1e-15)
            sigma = step
            if np.all(done):
                break
        return sigma


class ReparametrisedPath(JointPath):
    """The joint path q(φ(σ)) as a path in σ, its derivatives by the chain rule. ``base`` the path in s,
    ``stretch`` the Reparametrisation φ."""

    def __init__(self, path: JointPath, stretch: Reparametrisation):
        self.base, self.stretch = path, stretch
        self.n_joints, self.joint_names, self.spline = path.n_joints, path.joint_names, path.spline
        self._direction_changes = None

    def evaluate(self, sigma) -> PathSamples:
        sigma = np.asarray(sigma, dtype=float)
        phi, d1, d2, d3 = self.stretch.evaluate(sigma)
        p = self.base.evaluate(phi)
        a, b, c = d1[:, None], d2[:, None], d3[:, None]
        return PathSamples(sigma, p.q, p.dq * a, p.ddq * a**2 + p.dq * b, p.dddq * a**3 + 3 * p.ddq * a * b + p.dq * c)

    def corners(self) -> np.ndarray:
        """The base path's corners in σ, and the stops with a "free" notch: φ″ jumps there (the step of q̈ a
        free rest allows), and so do q̈ and q⃛ of a motion through it, whose limits from before the stop a
        check from after it would not see (a sweep case: jerk at 104.5 % just before a free stop, the plan's check passed)."""
        free = np.array([r.kind == FREE and r.before and r.after for r in self.stretch.rest_points], dtype=bool)
        return np.union1d(self.stretch.parameter(self.base.corners()), self.stretch.sigma[free] if free.size else [])

    def _polynomial_pieces(self):
        return None  # q(φ(σ)) is no polynomial in σ: evaluate() composes the base path's

    def _find_direction_changes(self, samples):
        found = [self.base.direction_changes(j) for j in range(self.n_joints)]
        sigma = self.stretch.parameter(np.concatenate(found))  # φ is increasing: a reversal in s is one in σ
        return np.split(sigma, np.cumsum([f.size for f in found])[:-1])

    def path_parameter(self, sigma) -> np.ndarray:
        """s = φ(σ)."""
        return self.stretch.evaluate(sigma)[0]

    def path_motion(self, sigma, speed, acceleration, jerk):
        """s, ṡ [1/s], s̈ [1/s²], s⃛ [1/s³] from σ and its time derivatives, all (M,)."""
        phi, d1, d2, d3 = self.stretch.evaluate(sigma)
        return (phi, d1 * speed, d2 * speed**2 + d1 * acceleration,
                d3 * speed**3 + 3 * d2 * speed * acceleration + d1 * jerk)


def along_profile(path: JointPath, profile, steps: dict | None = None):
    """``path`` on the parameter ``profile`` is along, for checking the one with the other: (path, steps, to_s).

    A B-spline profile planned to rest is along a stretched σ (``profile.stretch``): the user's path in s is
    then checked as q(φ(σ)), and ``steps`` ({parameter: q̈ asked}) are keyed in the parameter of the ``path``
    given (s of the user's path, σ of ``PlanResult.path``). ``to_s`` maps the check's positions back to the
    user's s (None where the profile is along s itself). A path stretched otherwise than the profile (another
    plan's ``PlanResult.path``), or a stretched path with a profile along s, is refused: either would check the
    motion along another path."""
    stretch, own = getattr(profile, "stretch", None), getattr(path, "stretch", None)
    if stretch is None:
        if own is not None:
            raise InvalidInput("verify: the path is a B-spline plan's stretched path (PlanResult.path) but the "
                               "profile is along the path's own parameter s; pass the path in s (path.base), or "
                               "check a plan with result.verify().")
        return path, steps, None
    if own is None:
        path = ReparametrisedPath(path, stretch)
        if steps:
            sigma = stretch.parameter(np.array(list(steps), dtype=float))
            steps = dict(zip(sigma.tolist(), steps.values()))
    elif not own.same_as(stretch):
        raise InvalidInput("verify: the path is stretched around other rest points than the profile (the "
                           "PlanResult.path of another plan); pass the path you planned (in s) with this plan's "
                           "profile, or check a plan with result.verify().")
    return path, steps, path.path_parameter


@dataclass(frozen=True)
class EndCondition:
    """What the LP fixes at one end of the planned parameter: ``value`` the squared speed there (z, or w = σ̇²
    on a stretched path; None: free), ``slope`` its derivative d/dσ there (None: free)."""

    value: float | None
    slope: float | None = None


@dataclass(frozen=True)
class RestPlan:
    """The planning problem's parameter, grid and end conditions for the rest points a plan asked for.

    ``path`` the path as planned (a ReparametrisedPath when rest points are stretched), ``grid`` the
    planning grid in its parameter, ``stop_nodes`` the grid nodes where the motion stops (a piecewise-linear
    z is zero there), ``stops_s`` their path parameters and ``dwell_s`` their dwell times [s], ``asked`` the
    joint acceleration q̈ (n,) [rad/s²] asked for where it is given, {planned parameter: q̈}: at the rest
    points with zero or a given acceleration and at a moving end with a given one (the dense check's steps)."""

    path: JointPath
    grid: np.ndarray
    start: EndCondition
    end: EndCondition
    stop_nodes: np.ndarray
    stops_s: np.ndarray
    dwell_s: np.ndarray
    asked: dict

    @property
    def stretch(self) -> Reparametrisation | None:
        return getattr(self.path, "stretch", None)

    @property
    def speed_scale(self) -> float:
        """ṡ / σ̇ at a moving end (c; 1 on the user's own parameter)."""
        return self.stretch.scale if self.stretch is not None else 1.0

    def path_parameter(self, x) -> np.ndarray:
        """The user's path parameter s of planned parameters ``x``."""
        return self.path.path_parameter(x) if self.stretch is not None else np.asarray(x, dtype=float)


def _acceleration(name, value, speed, at_start: bool, smooth: bool):
    """The asked path acceleration: None (free) or a number [1/s²], validated."""
    if value is None or value == "free":
        return None
    if isinstance(value, str) or not isinstance(value, (int, float, np.integer, np.floating)) or isinstance(value, bool) \
            or not np.isfinite(value):
        raise InvalidInput(f"plan: {name} is the path acceleration s̈ [1/s²] at that end, 'free', or None "
                           f"(zero at rest under a jerk limit, otherwise free); got {value!r}.")
    if not smooth:
        raise InvalidInput(f"plan: {name} = {value!r} needs method 'bspline': a piecewise-linear z has a step "
                           f"of acceleration at every grid node, so an acceleration at the ends cannot be kept; "
                           f"leave {name} unset (or 'free').")
    value = float(value)
    if speed == 0 and (value < 0 if at_start else value > 0):
        direction = "≥ 0 (a motion from rest can only speed up)" if at_start else "≤ 0 (a motion to rest slows down)"
        raise InvalidInput(f"plan: {name} = {value:g} 1/s² at a rest end must be {direction}.")
    return value


def _stops(stops, dwell_s, path: JointPath):
    """Stops (K,) sorted and their dwell times (K,) [s], validated."""
    if isinstance(stops, (tuple, list)) and not stops and isinstance(dwell_s, (int, float, np.floating)):
        return np.empty(0), np.empty(0)  # no stop (the default), one dwell for all: what the checks below give
    try:
        s = np.atleast_1d(np.asarray(stops if stops is not None else [], dtype=float)).ravel()
    except (TypeError, ValueError) as err:
        raise InvalidInput(f"plan: stops must be path parameters s in (0, 1), got {stops!r}.") from err
    if not np.all(np.isfinite(s)) or np.any((s <= path.s_start) | (s >= path.s_end)):
        bad = s[~np.isfinite(s) | (s <= path.s_start) | (s >= path.s_end)][0]
        raise InvalidInput(f"plan: a stop at s = {bad:g} is not inside the path: stops are path parameters "
                           f"strictly between {path.s_start:g} and {path.s_end:g} (rest at the ends is "
                           f"start_speed = 0 and end_speed = 0).")
    order = np.argsort(s, kind="stable")
    s = s[order]
    if np.any(np.diff(s) < 1e-6 * path.length):
        k = int(np.flatnonzero(np.diff(s) < 1e-6 * path.length)[0])
        raise InvalidInput(f"plan: stops at s = {s[k]:.9g} and s = {s[k + 1]:.9g} are the same stop; give each once.")
    try:
        dwell = np.broadcast_to(np.asarray(dwell_s, dtype=float), s.shape) if np.ndim(dwell_s) == 0 \
            else np.asarray(dwell_s, dtype=float)[order]
    except (TypeError, ValueError, IndexError) as err:
        raise InvalidInput(f"plan: dwell_s must be a time [s] ≥ 0, or one per stop, got {dwell_s!r}.") from err
    if dwell.shape != s.shape or not np.all(np.isfinite(dwell)) or np.any(dwell < 0):
        raise InvalidInput(f"plan: dwell_s must be a time [s] ≥ 0, or one per stop ({s.size}), got {dwell_s!r}.")
    return s, np.array(dwell, dtype=float)


def _with_nodes(grid: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``grid`` with ``points`` among its nodes: a node closer than SNAP_FRACTION of its interval moves onto the
    point, otherwise the point is inserted. Returns the grid and the points' node indices."""
    grid = grid.copy()
    for x in points:
        k = int(np.argmin(np.abs(grid - x)))
        width = min(grid[min(k + 1, grid.size - 1)] - grid[k] if k < grid.size - 1 else np.inf,
                    grid[k] - grid[k - 1] if k > 0 else np.inf)
        if 0 < k < grid.size - 1 and abs(grid[k] - x) < SNAP_FRACTION * width:
            grid[k] = x
        else:
            grid = np.sort(np.append(grid, x))
    return grid, np.searchsorted(grid, points)


def resolve(path: JointPath, grid_s: np.ndarray, uniform: bool, smooth: bool, jerk_limited: bool,
            start_speed: float, end_speed: float, start_acceleration, end_acceleration, stops, dwell_s) -> RestPlan:
    """The RestPlan of a plan: ``grid_s`` its grid in s (``uniform`` if given as a number of intervals),
    ``smooth`` for the B-spline method; the other arguments as ``plan`` takes them."""
    start_a = _acceleration("start_acceleration", start_acceleration, start_speed, True, smooth)
    end_a = _acceleration("end_acceleration", end_acceleration, end_speed, False, smooth)
    stops_s, dwell = _stops(stops, dwell_s, path)
    if not smooth:
        grid, nodes = _with_nodes(grid_s, stops_s)
        return RestPlan(path, grid, EndCondition(start_speed**2), EndCondition(end_speed**2), nodes, stops_s,
                        dwell, {})

    def kind(asked, explicit):
        # under a jerk limit a rest end has zero acceleration unless asked otherwise
        if explicit == "free" or (explicit is None and not jerk_limited):
            return FREE
        return ZERO if asked in (None, 0.0) else FREE

    start_kind, end_kind = kind(start_a, start_acceleration), kind(end_a, end_acceleration)
    free_stops = not jerk_limited or "free" in (start_acceleration, end_acceleration)
    rests = [RestPoint(float(x), FREE if free_stops else ZERO, True, True) for x in stops_s]
    if start_speed == 0:
        rests.insert(0, RestPoint(path.s_start, start_kind, False, True))
    if end_speed == 0:
        rests.append(RestPoint(path.s_end, end_kind, True, False))
    stretch = Reparametrisation(rests, REST_WIDTH)
    planned = ReparametrisedPath(path, stretch)
    c, delta = stretch.scale, stretch.delta
    grid = np.linspace(0.0, 1.0, grid_s.size) if uniform else stretch.parameter(grid_s)
    grid[0], grid[-1] = 0.0, 1.0
    stop_sigma = stretch.sigma[[i for i, r in enumerate(stretch.rest_points) if r.before and r.after]]
    grid, nodes = _with_nodes(grid, stop_sigma)

    def condition(speed, asked):
        if speed > 0:  # no stretch here: s = c σ + const, so w = ṡ²/c² and s̈ = c w'/2
            return EndCondition(speed**2 / c**2, None if asked is None else 2.0 * asked / c)
        if asked is None or asked == 0.0:
            return EndCondition(None)  # a ZERO or FREE rest point: w free there
        return EndCondition(abs(asked) * delta / (_FREE_SLOPE * c))  # s̈ = ±c (4/δ) w at a FREE rest point

    asked = {}
    for x, speed, value, kind_ in ((0.0, start_speed, start_a, start_kind), (1.0, end_speed, end_a, end_kind)):
        if (speed == 0 and kind_ == ZERO) or value is not None:
            asked[x] = (float(speed), 0.0 if value is None else value)
    if not free_stops:
        asked.update({float(x): (0.0, 0.0) for x in grid[nodes]})
    where = np.array(sorted(asked))
    if where.size:
        p = path.evaluate(stretch.evaluate(where)[0])
        speed, acceleration = (np.array([asked[x][i] for x in where])[:, None] for i in (0, 1))
        asked = dict(zip(where.tolist(), p.ddq * speed**2 + p.dq * acceleration))
    return RestPlan(planned, grid, condition(start_speed, start_a), condition(end_speed, end_a), nodes, stops_s,
                    dwell, asked)
