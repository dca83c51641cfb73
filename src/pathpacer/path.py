"""Geometric joint paths q(s) and their derivatives q', q'', q''' at many s at once."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy.interpolate import PPoly, make_interp_spline

from . import _core
from .errors import InvalidInput

# a spline segment (or a waypoint chord) shorter than this fraction of the path is refused: the interpolating
# spline through two waypoints 1e-9 of the path apart overshoots them by 1e3 times the path's size (1e7 at
# 1e-11; measured on random 6-joint waypoints), and no grid or check resolves such a segment
MIN_SEGMENT = 1e-6


WAYPOINT_SHAPES = ("quintic", "monotone")


def take_rows(instance, index):
    """The same dataclass of arrays with every field indexed by ``index`` (rows picked, reordered or repeated)."""
    return type(instance)(*(getattr(instance, f.name)[index] for f in fields(instance)))


@dataclass(frozen=True)
class PathSamples:
    """A path evaluated at ``s`` (M,): ``q`` [rad] and its s-derivatives ``dq``, ``ddq``, ``dddq``, each (M, n_joints)."""

    s: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    dddq: np.ndarray


class JointPath:
    """A joint path q(s), s ∈ [0, 1], given by any scipy spline that has ``.derivative()`` (CubicSpline,
    BSpline, PPoly).

    A spline on [a, b] is followed with s = (x − a)/(b − a), its derivatives scaled to match, so that every
    path reaches the planner with the same well-scaled parameter (a spline on [0, 1000] would otherwise give
    squared speeds of 1e-6 and an ill-conditioned problem). Jerk needs q''' bounded, so give a spline of
    degree ≥ 3 (≥ 4 for a continuous jerk).
    """

    s_start = 0.0
    s_end = 1.0

    def __init__(self, spline, joint_names: list[str] | None = None):
        if not hasattr(spline, "derivative"):
            raise InvalidInput(f"JointPath: expected a scipy spline with .derivative() (CubicSpline, BSpline, "
                               f"PPoly), got {type(spline).__name__}; for an array of waypoints use "
                               f"JointPath.from_waypoints(Q).")
        degree = _degree(spline)
        if degree is not None and degree < 3:
            raise InvalidInput(f"JointPath: the spline has degree {degree}; a path needs degree ≥ 3 (q' continuous "
                               f"and q'' bounded, or every knot is a stop), e.g. make_interp_spline(s, Q, k=5) or "
                               f"JointPath.from_waypoints(Q).")
        self._derivatives = [spline]
        for order in (1, 2, 3):
            try:
                self._derivatives.append(self._derivatives[-1].derivative())
            except ValueError:  # degree below the order: the derivative is zero
                self._derivatives.append(None)
        self._x_start, x_end = _domain(spline)
        self._x_length = x_end - self._x_start
        if not (np.isfinite(self._x_length) and self._x_length > 0):
            raise InvalidInput(f"JointPath: the spline's parameter domain [{self._x_start:g}, {x_end:g}] is empty.")
        probe = np.atleast_1d(np.asarray(spline(self._x_start)))
        self.n_joints = int(probe.shape[-1]) if probe.ndim else 1
        if joint_names is not None and len(joint_names) != self.n_joints:
            raise InvalidInput(f"JointPath: {len(joint_names)} joint names for a path of {self.n_joints} joints.")
        self.joint_names = list(joint_names) if joint_names is not None else None
        self.spline = spline
        self._direction_changes = None
        self.waypoint_s = None  # from_waypoints: the s of each waypoint (to stop at some: plan(stops=...))
        self._pieces = None
        self._corners = None
        knots = _interior_knots(spline)
        self._knots_s = (knots - self._x_start) / self._x_length
        segments = np.diff(np.concatenate([[0.0], self._knots_s, [1.0]]))
        if segments.size and segments.min() < MIN_SEGMENT:
            k = int(np.argmin(segments))
            edges = np.concatenate([[self._x_start], knots, [x_end]])
            raise InvalidInput(f"JointPath: the spline's segment {k + 1}, from x = {edges[k]:.10g} to {edges[k + 1]:.10g}, "
                               f"is {segments[k]:.3g} of its domain long, shorter than {MIN_SEGMENT:g}: such a segment "
                               f"comes from (nearly) repeated waypoints and makes the spline overshoot; remove or merge "
                               f"the waypoints there and build the spline again.")

    @classmethod
    def from_waypoints(cls, waypoints, s=None, joint_names: list[str] | None = None,
                       shape: str = "quintic") -> "JointPath":
        """An interpolating spline through ``waypoints`` (m, n_joints) [rad, or m for prismatic joints].

        shape: "quintic" (C⁴, second and third derivatives zero at both ends; it may overshoot between
        waypoints, like any smooth interpolant) or "monotone" (C³, degree 7, shape-preserving: between two
        waypoints each joint moves only from the one value to the other, so no joint passes beyond its
        waypoints; pathpacer.interpolants). ``s`` (m,) gives the waypoints' parameters; by default the
        cumulative joint-space chord length, scaled to [0, 1]. The path's ``waypoint_s`` holds each waypoint's s
        (``plan(..., stops=path.waypoint_s[[2]])`` comes to rest at the third waypoint).
        """
        if shape not in WAYPOINT_SHAPES:
            raise InvalidInput(f"JointPath.from_waypoints: shape must be one of {', '.join(map(repr, WAYPOINT_SHAPES))}, "
                               f"got {shape!r}.")
        Q = np.asarray(waypoints, dtype=float) if not isinstance(waypoints, str) else np.empty(0)
        if Q.ndim == 1:
            raise InvalidInput(f"JointPath.from_waypoints: waypoints must be a 2-D array, one row per waypoint and one "
                               f"column per joint, got a 1-D array of {Q.size} values; for one joint pass "
                               f"Q[:, None], for several give the rows (m, n_joints).")
        if Q.ndim != 2 or Q.shape[0] < 2:
            raise InvalidInput(f"JointPath.from_waypoints: waypoints must be an (m, n_joints) array with m ≥ 2 rows, "
                               f"got shape {np.shape(waypoints)}.")
        bad = np.argwhere(~np.isfinite(Q))
        if bad.size:
            row, col = bad[0]
            raise InvalidInput(f"JointPath.from_waypoints: waypoint {row + 1}, joint {col + 1} is {Q[row, col]}; "
                               f"all waypoints must be finite numbers [rad].")
        if s is None:
            chord = np.linalg.norm(np.diff(Q, axis=0), axis=1)
            repeated = np.flatnonzero(chord == 0)
            if repeated.size:
                k = repeated[0]
                raise InvalidInput(f"JointPath.from_waypoints: waypoints {k + 1} and {k + 2} are identical; "
                                   f"remove the repeated row (a path cannot pass one point twice in a row).")
            near = np.flatnonzero(chord < MIN_SEGMENT * chord.sum())
            if near.size:
                k = near[0]
                raise InvalidInput(f"JointPath.from_waypoints: waypoints {k + 1} and {k + 2} are only "
                                   f"{chord[k]:.3g} rad apart, {chord[k] / chord.sum():.3g} of the path's length "
                                   f"(less than {MIN_SEGMENT:g}): the spline through them would overshoot them "
                                   f"by far; remove one of the two rows or merge them into one.")
            s = np.concatenate([[0.0], np.cumsum(chord)]) / chord.sum()
        else:
            s = np.asarray(s, dtype=float)
            if s.shape != (Q.shape[0],) or not np.all(np.isfinite(s)) or np.any(np.diff(s) <= 0):
                raise InvalidInput(f"JointPath.from_waypoints: s must be {Q.shape[0]} strictly increasing finite "
                                   f"values, one per waypoint.")
        if shape == "monotone":
            from .interpolants import monotone_c3
            return cls._with_waypoints(monotone_c3(s, Q), s, joint_names)
        natural = [(2, np.zeros(Q.shape[1])), (3, np.zeros(Q.shape[1]))]
        spline = make_interp_spline(s, Q, k=5, bc_type=(natural, natural))
        return cls._with_waypoints(spline, s, joint_names)

    @classmethod
    def _with_waypoints(cls, spline, s, joint_names) -> "JointPath":
        path = cls(spline, joint_names=joint_names)
        path.waypoint_s = (s - s[0]) / (s[-1] - s[0])  # in the path's own s ∈ [0, 1]
        return path

    @property
    def length(self) -> float:
        return self.s_end - self.s_start

    def evaluate(self, s) -> PathSamples:
        """q, q', q'', q''' at every ``s`` (M,) in [0, 1]: from the spline's pieces as polynomials, converted once
        (compiled, rust/src/path.rs), or for a spline of another kind by one vectorised call per derivative."""
        s = np.ascontiguousarray(s, dtype=float).reshape(-1)
        pieces = self._polynomial_pieces()
        if pieces is not None:
            return PathSamples(s, *_core.evaluate_path(*pieces, s, self._x_start, self._x_length))
        x = self._x_start + self._x_length * s
        values = []
        for order, spline in enumerate(self._derivatives):
            if spline is None:
                values.append(np.zeros((s.size, self.n_joints)))
            else:
                values.append(self._x_length**order * np.asarray(spline(x), dtype=float).reshape(s.size, self.n_joints))
        return PathSamples(s, *values)

    def _polynomial_pieces(self):
        """(breaks (P + 1,), coefficients (k + 1, P, n)) of the spline in scipy's PPoly layout (powers of x − break,
        highest first), made once; None for a spline that is neither a BSpline nor a PPoly."""
        if self._pieces is None:
            self._pieces = _polynomial_pieces(self.spline, self._derivatives, self._x_start,
                                              self._x_start + self._x_length, self.n_joints) or ()
        return self._pieces or None

    def corners(self) -> np.ndarray:
        """Parameters s (sorted) inside the path where q‴ may jump (the knots of a cubic spline, any PPoly's
        breakpoints): there acceleration, jerk and torque have corners, which rows and the check must sit on."""
        if self._corners is None:  # the spline never changes: once per path
            self._corners = self._find_corners()
            self._corners.setflags(write=False)
        return self._corners

    def _find_corners(self) -> np.ndarray:
        spline = self.spline
        if hasattr(spline, "t") and hasattr(spline, "k"):  # BSpline: continuity C^(k - multiplicity)
            values, counts = np.unique(spline.t[spline.k + 1:-spline.k - 1], return_counts=True)
            smooth = spline.k - counts >= 3
            return ((values[~smooth] - self._x_start) / self._x_length).astype(float)
        return self._knots_s.copy()

    def direction_changes(self, joint: int, samples: int = 4096) -> np.ndarray:
        """Parameters s (sorted) inside the path where joint ``joint`` (0-based) reverses: q'_j changes sign.

        There Coulomb friction flips, and the joint torque jumps by twice its coefficient. Found from sign
        changes of q' on ``samples`` points, refined by bisection to 1e-13 of the path length.
        """
        if self._direction_changes is None:
            self._direction_changes = self._find_direction_changes(samples)
        return self._direction_changes[joint]

    def _find_direction_changes(self, samples):
        s = np.linspace(self.s_start, self.s_end, samples)
        dq = self.evaluate(s).dq
        found = []
        for j in range(self.n_joints):
            i = np.flatnonzero(np.sign(dq[:-1, j]) * np.sign(dq[1:, j]) < 0)
            low, high = s[i], s[i + 1]
            sign_low = np.sign(dq[i, j])
            for _ in range(60):
                if low.size == 0 or np.all(high - low <= 1e-13 * self.length):
                    break
                middle = 0.5 * (low + high)
                same = np.sign(self.evaluate(middle).dq[:, j]) == sign_low
                low, high = np.where(same, middle, low), np.where(same, high, middle)
            found.append(0.5 * (low + high))
        return found

    def __call__(self, s) -> np.ndarray:
        return self.evaluate(np.atleast_1d(s)).q


def _polynomial_pieces(spline, derivatives, x_start, x_end, n_joints):
    """The pieces of ``JointPath._polynomial_pieces``, or None if the spline is of another kind."""
    if isinstance(spline, PPoly):
        c = np.asarray(spline.c, dtype=float)
        return np.ascontiguousarray(spline.x, dtype=float), np.ascontiguousarray(c.reshape(*c.shape[:2], n_joints))
    if not (hasattr(spline, "t") and hasattr(spline, "k")):
        return None
    k = int(spline.k)
    breaks = np.unique(np.concatenate([[x_start], _interior_knots(spline), [x_end]]))
    # the Taylor coefficients at each piece's start, q^(d)(x_i) / d!, right-sided (a BSpline is evaluated on
    # [t_i, t_i+1)): a degree-k spline is a degree-k polynomial on each piece, so they are exact
    at, coef = breaks[:-1], np.empty((k + 1, breaks.size - 1, n_joints))
    for d in range(k + 1):
        derivative = derivatives[d] if d < len(derivatives) and derivatives[d] is not None else spline.derivative(d)
        coef[k - d] = np.asarray(derivative(at), dtype=float).reshape(at.size, n_joints) / math.factorial(d)
    return breaks, coef


def _degree(spline) -> int | None:
    """The polynomial degree of a scipy spline (BSpline: k; PPoly, BPoly, CubicSpline: from c), or None."""
    if hasattr(spline, "k") and hasattr(spline, "t"):
        return int(spline.k)
    c = getattr(spline, "c", None)
    return int(np.shape(c)[0]) - 1 if c is not None and np.ndim(c) >= 2 else None


def _interior_knots(spline) -> np.ndarray:
    """The distinct breakpoints strictly inside the spline's domain, in its own parameter."""
    if hasattr(spline, "t") and hasattr(spline, "k"):
        inner = spline.t[spline.k + 1:-spline.k - 1]
    else:
        inner = np.asarray(getattr(spline, "x", np.empty(0)), dtype=float)[1:-1]
    return np.unique(np.asarray(inner, dtype=float))


def _domain(spline) -> tuple[float, float]:
    if hasattr(spline, "t") and hasattr(spline, "k"):  # BSpline
        return float(spline.t[spline.k]), float(spline.t[-spline.k - 1])
    if hasattr(spline, "x"):  # PPoly, CubicSpline
        return float(spline.x[0]), float(spline.x[-1])
    raise InvalidInput(f"JointPath: cannot read the parameter domain of {type(spline).__name__}; "
                       f"use a scipy BSpline, PPoly or CubicSpline.")
