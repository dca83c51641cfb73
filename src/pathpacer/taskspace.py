"""Tool-centre-point (TCP) paths: straight lines and turns, parameterised by the tool's arc length.

A turn (an arc, or the blend of a corner between two lines) lets its curvature rise from zero to
1/radius over a *ramp*, stay there, and fall back to zero over a second ramp; the ramps follow the
quintic smoothstep S(u) = 10u³ − 15u⁴ + 6u⁵, whose first two derivatives vanish at both ends. So
the curvature and its first two arc-length derivatives are continuous everywhere and zero at every
junction: the position is C⁴ in arc length (circular fillets are only C¹: their curvature jumps,
which makes q'' jump and forces the path speed to zero at every junction). The parameter is exact
arc length, not an approximation: a turn's position is the integral of its unit tangent, computed by
Gauss–Legendre quadrature to rounding error.

Key: ℓ arc length [m] along the path, L total length [m], s = ℓ / L ∈ [0, 1] the path parameter,
' = d/ds. Along a turn, θ(ℓ) is the angle turned so far, κ(ℓ) = θ'(ℓ) the curvature [1/m].

The tool orientation is constant, or turns about one fixed world axis at a rate proportional to the
arc length (``ToolOrientation``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidInput

_JOIN_TOLERANCE_M = 1e-9          # segments must meet to this distance (and tangent to this angle)
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(12)
_TABLE_STEPS_PER_TURN = 64        # quadrature sub-intervals of the cumulative position table of one turn


# --------------------------------------------------------------------------------------- samples

@dataclass(frozen=True, eq=False)
class ToolSamples:
    """A TCP path at ``s`` (M,): ``position_m`` (M, 3) [m] and its s-derivatives ``dp``, ``ddp``, ``dddp``
    (M, 3) [m per unit s, …]; ``rotation`` (M, 3, 3) the tool's orientation in the world; ``omega`` (M, 3)
    its angular rate [rad per unit s] in world axes, with s-derivatives ``domega`` and ``ddomega``."""

    s: np.ndarray
    position_m: np.ndarray
    dp: np.ndarray
    ddp: np.ndarray
    dddp: np.ndarray
    rotation: np.ndarray
    omega: np.ndarray
    domega: np.ndarray
    ddomega: np.ndarray


# ------------------------------------------------------------------------------------- orientation

@dataclass(frozen=True, eq=False)
class ToolOrientation:
    """The tool's orientation along the path: ``start`` (3, 3) rotation matrix (tool axes in world
    coordinates, columns), turned about the fixed world ``axis`` by ``angle_rad`` × s (s = ℓ / L).

    ``angle_rad = 0`` (the default) keeps the orientation constant.
    """

    start: np.ndarray = field(default_factory=lambda: np.eye(3))
    axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    angle_rad: float = 0.0

    def __post_init__(self):
        start = np.asarray(self.start, dtype=float)
        if start.shape != (3, 3) or not np.all(np.isfinite(start)):
            raise InvalidInput(f"ToolOrientation: start must be a finite 3×3 rotation matrix, got shape "
                               f"{start.shape}.")
        if np.abs(start.T @ start - np.eye(3)).max() > 1e-9 or np.linalg.det(start) < 0:
            raise InvalidInput("ToolOrientation: start is not a rotation matrix (orthonormal, det +1) to 1e-9.")
        axis = _unit(self.axis, "ToolOrientation: axis")
        if not np.isfinite(self.angle_rad):
            raise InvalidInput(f"ToolOrientation: angle_rad must be finite, got {self.angle_rad!r}.")
        start = start.copy()
        start.setflags(write=False)
        _freeze(self, start=start, axis=axis, angle_rad=float(self.angle_rad))

    def evaluate(self, s: np.ndarray):
        """Rotations (M, 3, 3) and the angular rate [rad per unit s] (M, 3) and its two s-derivatives."""
        s = np.asarray(s, dtype=float)
        turned = _axis_rotation(self.axis, self.angle_rad * s)           # (M, 3, 3)
        rotation = turned @ self.start
        omega = np.broadcast_to(self.angle_rad * self.axis, (s.size, 3)).copy()
        return rotation, omega, np.zeros_like(omega), np.zeros_like(omega)


# ---------------------------------------------------------------------------------------- segments

@dataclass(frozen=True, eq=False)
class Line:
    """A straight line from ``start_m`` (3,) [m] along the unit ``direction`` (3,) for ``length_m`` [m]."""

    start_m: np.ndarray
    direction: np.ndarray
    length_m: float

    def __post_init__(self):
        _freeze(self, start_m=_point(self.start_m, "Line: start_m"), direction=_unit(self.direction, "Line: direction"),
                length_m=_positive(self.length_m, "Line: length_m"))

    @property
    def end_m(self) -> np.ndarray:
        return self.start_m + self.length_m * self.direction

    @property
    def end_direction(self) -> np.ndarray:
        return self.direction

    def local(self, ell: np.ndarray):
        """Position and its first three arc-length derivatives at local arc lengths ``ell`` (M,) [m], each (M, 3)."""
        p = self.start_m + ell[:, None] * self.direction
        d1 = np.broadcast_to(self.direction, p.shape).copy()
        return p, d1, np.zeros_like(p), np.zeros_like(p)


@dataclass(frozen=True, eq=False)
class Turn:
    """A planar turn: from ``start_m`` (3,) [m] with unit tangent ``direction``, bending toward ``normal``
    (⟂ ``direction``) by ``angle_rad`` (0 < angle < 2π).

    The curvature rises from 0 to 1/``radius_m`` over ``ramp_m`` [m] of arc length (quintic smoothstep),
    stays at 1/radius along a circular arc, and falls back to 0 over another ``ramp_m``. The arc's length
    is angle·radius − ramp, so angle·radius ≥ ramp; with equality there is no arc left (a pure corner blend).
    Total length: angle·radius + ramp.
    """

    start_m: np.ndarray
    direction: np.ndarray
    normal: np.ndarray
    angle_rad: float
    radius_m: float
    ramp_m: float
    _table: tuple = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self):
        direction = _unit(self.direction, "Turn: direction")
        normal = np.asarray(self.normal, dtype=float)
        normal = _unit(normal - np.dot(normal, direction) * direction,
                       "Turn: normal (it must not be parallel to the direction)")
        angle = float(self.angle_rad)
        if not (np.isfinite(angle) and 0 < angle < 2 * np.pi):
            raise InvalidInput(f"Turn: angle_rad must be in (0, 2π), got {self.angle_rad!r}.")
        radius = _positive(self.radius_m, "Turn: radius_m")
        ramp = _positive(self.ramp_m, "Turn: ramp_m (a turn without curvature ramps is a circular fillet, only C¹)")
        if angle * radius < ramp * (1 - 1e-12):
            raise InvalidInput(f"Turn: the ramps ({ramp:g} m each) are longer than the turn allows: angle × radius "
                               f"= {angle * radius:g} m must be ≥ ramp_m; use a larger radius or shorter ramps.")
        _freeze(self, start_m=_point(self.start_m, "Turn: start_m"), direction=direction, normal=normal,
                angle_rad=angle, radius_m=radius, ramp_m=ramp)
        # cumulative ∫cos θ, ∫sin θ at break points, for the quadrature of the position
        breaks = np.unique(np.concatenate([np.linspace(0.0, self.length_m, _TABLE_STEPS_PER_TURN + 1),
                                           [self.ramp_m, self.length_m - self.ramp_m]]))
        pieces = _integrate_tangent(self, breaks[:-1], breaks[1:])
        cumulative = np.vstack([[0.0, 0.0], np.cumsum(pieces, axis=0)])
        object.__setattr__(self, "_table", (breaks, cumulative))

    @property
    def arc_length_m(self) -> float:
        """Length of the constant-curvature part [m]."""
        return max(self.angle_rad * self.radius_m - self.ramp_m, 0.0)

    @property
    def length_m(self) -> float:
        return self.angle_rad * self.radius_m + self.ramp_m

    @property
    def end_m(self) -> np.ndarray:
        return self.local(np.array([self.length_m]))[0][0]

    @property
    def end_direction(self) -> np.ndarray:
        return np.cos(self.angle_rad) * self.direction + np.sin(self.angle_rad) * self.normal

    def curvature(self, ell: np.ndarray):
        """θ [rad], κ [1/m] and dκ/dℓ [1/m²] at local arc lengths ``ell`` (M,) [m]."""
        ell = np.clip(np.asarray(ell, dtype=float), 0.0, self.length_m)
        k0, r, arc = 1.0 / self.radius_m, self.ramp_m, self.arc_length_m
        u = np.clip(ell / r, 0.0, 1.0)
        v = np.clip((ell - r - arc) / r, 0.0, 1.0)
        rising, falling = ell < r, ell > r + arc
        theta = np.where(rising, k0 * r * _smoothstep_integral(u),
                         np.where(falling, k0 * (0.5 * r + arc + r * (v - _smoothstep_integral(v))),
                                  k0 * (0.5 * r + (ell - r))))
        kappa = np.where(rising, k0 * _smoothstep(u), np.where(falling, k0 * _smoothstep(1 - v), k0))
        dkappa = np.where(rising, k0 * _smoothstep_slope(u) / r,
                          np.where(falling, -k0 * _smoothstep_slope(v) / r, 0.0))
        return theta, kappa, dkappa

    def local(self, ell: np.ndarray):
        """Position and its first three arc-length derivatives at local arc lengths ``ell`` (M,) [m], each (M, 3)."""
        ell = np.clip(np.asarray(ell, dtype=float), 0.0, self.length_m)
        breaks, cumulative = self._table
        k = np.clip(np.searchsorted(breaks, ell, side="right") - 1, 0, breaks.size - 2)
        planar = cumulative[k] + _integrate_tangent(self, breaks[k], ell)       # (M, 2): along direction, normal
        p = self.start_m + planar[:, :1] * self.direction + planar[:, 1:] * self.normal
        theta, kappa, dkappa = self.curvature(ell)
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        tangent = c * self.direction + s * self.normal
        inward = -s * self.direction + c * self.normal
        return p, tangent, kappa[:, None] * inward, dkappa[:, None] * inward - (kappa**2)[:, None] * tangent


def corner_turn(corner_m, incoming, outgoing, blend_m: float) -> Turn:
    """The turn that blends the corner ``corner_m`` between two lines: it leaves the incoming line
    ``blend_m`` [m] before the corner and joins the outgoing one ``blend_m`` after it (no arc in between)."""
    a = _unit(incoming, "corner_turn: incoming")
    b = _unit(outgoing, "corner_turn: outgoing")
    angle = float(np.arccos(np.clip(np.dot(a, b), -1.0, 1.0)))
    if angle > np.pi - 1e-6:
        raise InvalidInput(f"corner_turn: the path reverses at {np.round(corner_m, 6).tolist()} (turn of "
                           f"{np.degrees(angle):.3f}°); a corner blend cannot turn back on itself.")
    blend = _positive(blend_m, "corner_turn: blend_m")
    ramp = blend / _blend_distance_per_ramp(angle)
    return Turn(np.asarray(corner_m, dtype=float) - blend * a, a, b - np.dot(a, b) * a, angle, ramp / angle, ramp)


# ------------------------------------------------------------------------------------------ the path

@dataclass(frozen=True, eq=False)
class ToolPath:
    """A chain of ``segments`` (Line, Turn) that meet in position and tangent, traversed at s = ℓ / L.

    Every junction has zero curvature on both sides (turns end on their ramps), so the TCP position is
    C⁴ in s throughout. ``orientation``: constant tool orientation, or a turn about a fixed axis.
    """

    segments: tuple
    orientation: ToolOrientation = field(default_factory=ToolOrientation)
    _offsets_m: np.ndarray = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self):
        segments = tuple(self.segments)
        if not segments:
            raise InvalidInput("ToolPath: give at least one segment (Line or Turn).")
        for i, seg in enumerate(segments):
            if not isinstance(seg, (Line, Turn)):
                raise InvalidInput(f"ToolPath: segment {i + 1} is a {type(seg).__name__}; use Line or Turn.")
            if i:
                prev = segments[i - 1]
                gap = np.linalg.norm(seg.start_m - prev.end_m)
                kink = np.linalg.norm(seg.direction - prev.end_direction)
                if gap > _JOIN_TOLERANCE_M or kink > _JOIN_TOLERANCE_M:
                    raise InvalidInput(f"ToolPath: segment {i + 1} does not continue segment {i} (gap {gap:.3g} m, "
                                       f"tangent change {kink:.3g}); each segment must start where and in the "
                                       f"direction the previous one ends.")
        if not isinstance(self.orientation, ToolOrientation):
            raise InvalidInput(f"ToolPath: orientation must be a ToolOrientation, got "
                               f"{type(self.orientation).__name__}.")
        offsets = np.concatenate([[0.0], np.cumsum([seg.length_m for seg in segments])])
        offsets.setflags(write=False)
        _freeze(self, segments=segments, _offsets_m=offsets)

    # ---------------------------------------------------------------------- constructors

    @classmethod
    def polyline(cls, points_m, blend_m, orientation: ToolOrientation | None = None) -> "ToolPath":
        """Straight lines through ``points_m`` (m, 3) [m], each interior corner blended by a turn that leaves
        the line ``blend_m`` [m] before the corner and rejoins ``blend_m`` after it (a number, or one per
        interior point). Two blends may meet but not overlap; collinear points need no blend."""
        points = np.asarray(points_m, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3 or points.shape[0] < 2 or not np.all(np.isfinite(points)):
            raise InvalidInput(f"ToolPath.polyline: points_m must be a finite (m, 3) array with m ≥ 2, got shape "
                               f"{points.shape}.")
        edges = np.diff(points, axis=0)
        lengths = np.linalg.norm(edges, axis=1)
        if np.any(lengths <= _JOIN_TOLERANCE_M):
            i = int(np.flatnonzero(lengths <= _JOIN_TOLERANCE_M)[0])
            raise InvalidInput(f"ToolPath.polyline: points {i + 1} and {i + 2} coincide; remove the repeated point.")
        directions = edges / lengths[:, None]
        n_corners = points.shape[0] - 2
        blends = np.broadcast_to(np.asarray(blend_m, dtype=float), (n_corners,)).copy() \
            if np.ndim(blend_m) == 0 else np.asarray(blend_m, dtype=float)
        if blends.shape != (n_corners,):
            raise InvalidInput(f"ToolPath.polyline: blend_m has {blends.size} values for {n_corners} interior points.")
        straight = np.einsum("ij,ij->i", directions[:-1], directions[1:]) > 1 - 1e-14
        blends = np.where(straight, 0.0, blends)
        for i, b in enumerate(blends):
            if not straight[i] and not (np.isfinite(b) and b > 0):
                raise InvalidInput(f"ToolPath.polyline: blend_m at point {i + 2} must be > 0 m, got {b!r}.")
        taken_start = np.concatenate([[0.0], blends])       # distance cut from each edge's start
        taken_end = np.concatenate([blends, [0.0]])         # … and from its end
        segments = []
        for i in range(edges.shape[0]):
            straight_m = lengths[i] - taken_start[i] - taken_end[i]
            if straight_m < -1e-12:
                raise InvalidInput(f"ToolPath.polyline: the blends at the ends of edge {i + 1} (points {i + 1}–"
                                   f"{i + 2}, {lengths[i]:.6g} m) need {taken_start[i] + taken_end[i]:.6g} m; make "
                                   f"blend_m smaller or the edge longer.")
            if straight_m > 1e-12:
                segments.append(Line(points[i] + taken_start[i] * directions[i], directions[i], straight_m))
            if i < n_corners and not straight[i]:
                turn = corner_turn(points[i + 1], directions[i], directions[i + 1], blends[i])
                segments.append(_snapped(turn, segments))
        return cls(tuple(segments), orientation or ToolOrientation())

    # ---------------------------------------------------------------------- evaluation

    @property
    def length_m(self) -> float:
        return float(self._offsets_m[-1])

    @property
    def junctions_s(self) -> np.ndarray:
        """s at every junction between segments (interior only)."""
        return self._offsets_m[1:-1] / self.length_m

    def evaluate(self, s) -> ToolSamples:
        """Position, orientation and their s-derivatives (up to the third) at ``s`` (M,) ∈ [0, 1], vectorised."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        if not np.all(np.isfinite(s)) or s.min(initial=0.0) < -1e-12 or s.max(initial=0.0) > 1 + 1e-12:
            raise InvalidInput("ToolPath.evaluate: s must be finite and in [0, 1].")
        length = self.length_m
        ell = np.clip(s, 0.0, 1.0) * length
        index = np.clip(np.searchsorted(self._offsets_m, ell, side="right") - 1, 0, len(self.segments) - 1)
        out = [np.empty((s.size, 3)) for _ in range(4)]
        for i in np.unique(index):
            mask = index == i
            for target, value in zip(out, self.segments[i].local(ell[mask] - self._offsets_m[i])):
                target[mask] = value
        p, d1, d2, d3 = out
        rotation, omega, domega, ddomega = self.orientation.evaluate(s)
        return ToolSamples(s, p, d1 * length, d2 * length**2, d3 * length**3, rotation, omega, domega, ddomega)

    def __call__(self, s) -> np.ndarray:
        """TCP positions (M, 3) [m] at ``s``."""
        return self.evaluate(s).position_m


class PathBuilder:
    """Builds a ToolPath step by step, each step starting where the previous one ends:

        path = (PathBuilder(start_m=[0.4, 0, 0.3], direction=[0, 1, 0])
                .line(0.1).arc(radius_m=0.05, angle_rad=np.pi / 2, toward=[1, 0, 0], ramp_m=0.02)
                .line(0.1).build())
    """

    def __init__(self, start_m, direction):
        self._segments: list = []
        self._point = _point(start_m, "PathBuilder: start_m")
        self._direction = _unit(direction, "PathBuilder: direction")

    def line(self, length_m: float) -> "PathBuilder":
        """Straight on for ``length_m`` [m]."""
        return self._add(Line(self._point, self._direction, length_m))

    def arc(self, radius_m: float, angle_rad: float, toward, ramp_m: float) -> "PathBuilder":
        """Turn by ``angle_rad`` toward the world vector ``toward`` (its part ⟂ to the current direction gives
        the plane of the turn), along an arc of ``radius_m`` [m] entered and left on curvature ramps of
        ``ramp_m`` [m]."""
        return self._add(Turn(self._point, self._direction, toward, angle_rad, radius_m, ramp_m))

    def build(self, orientation: ToolOrientation | None = None) -> ToolPath:
        return ToolPath(tuple(self._segments), orientation or ToolOrientation())

    def _add(self, segment) -> "PathBuilder":
        self._segments.append(segment)
        self._point, self._direction = segment.end_m, segment.end_direction
        return self


# ------------------------------------------------------------------------------------------ helpers

def _smoothstep(u):
    return u**3 * (10 - 15 * u + 6 * u**2)


def _smoothstep_slope(u):
    return 30 * u**2 * (1 - u) ** 2


def _smoothstep_integral(u):
    return u**4 * (2.5 - 3 * u + u**2)


def _integrate_tangent(turn: Turn, lower, upper) -> np.ndarray:
    """∫ (cos θ, sin θ) dℓ from ``lower`` to ``upper`` (M,) along ``turn`` (12-point Gauss–Legendre), (M, 2)."""
    lower, upper = np.atleast_1d(lower), np.atleast_1d(upper)
    half = 0.5 * (upper - lower)
    nodes = (0.5 * (upper + lower))[:, None] + half[:, None] * _GAUSS_X
    theta = turn.curvature(nodes.ravel())[0].reshape(nodes.shape)
    return np.stack([np.cos(theta) @ _GAUSS_W, np.sin(theta) @ _GAUSS_W], axis=1) * half[:, None]


def _blend_distance_per_ramp(angle: float) -> float:
    """Distance from the corner to where a pure corner blend (two ramps, no arc) of ``angle`` leaves each
    line, per metre of ramp length; blends are similar figures, so this scales linearly."""
    probe = Turn(np.zeros(3), [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], angle, 1.0 / angle, 1.0)
    along = probe.end_m[0]   # the end lies at d(1 + cos φ) along the incoming line, by symmetry
    return float(along / (1.0 + np.cos(angle)))


def _snapped(turn: Turn, previous: list) -> Turn:
    """The turn started exactly at the end of the previous segment (removes rounding from the corner maths)."""
    if not previous:
        return turn
    return Turn(previous[-1].end_m, previous[-1].end_direction, turn.normal, turn.angle_rad, turn.radius_m, turn.ramp_m)


def _axis_rotation(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rotation matrices (M, 3, 3) about the unit ``axis`` by ``angles`` (M,) [rad] (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    a = np.asarray(angles, dtype=float)[:, None, None]
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * (k @ k)


def _point(value, what: str) -> np.ndarray:
    p = np.asarray(value, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise InvalidInput(f"{what} must be 3 finite coordinates [m], got {value!r}.")
    p.setflags(write=False)
    return p


def _unit(value, what: str) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    norm = np.linalg.norm(v) if v.shape == (3,) else 0.0
    if v.shape != (3,) or not np.isfinite(norm) or norm < 1e-12:
        raise InvalidInput(f"{what} must be a finite non-zero 3-vector, got {value!r}.")
    v = v / norm
    v.setflags(write=False)
    return v


def _positive(value, what: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError) as err:
        raise InvalidInput(f"{what} must be a number, got {value!r}.") from err
    if not (np.isfinite(x) and x > 0):
        raise InvalidInput(f"{what} must be > 0 and finite, got {value!r}.")
    return x


def _freeze(instance, **values) -> None:
    for name, value in values.items():
        object.__setattr__(instance, name, value)
