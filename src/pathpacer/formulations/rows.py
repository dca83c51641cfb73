"""Constraint rows, linear in a profile's variables x (node values z_k, or B-spline control points p_i).

Every limit at a point s is a function of z, z', z'' there (and √z for velocity, jerk and viscous
friction). A profile family supplies ``PointMaps``: sparse maps from x to z, z', z'' at M points, so one
builder serves every family. Key: q', q'', q''' are the path's s-derivatives at the points; a, b, c, d
the projected dynamics τ = a z' + b z + c + d √z.

- velocity   (q' √z)² ≤ v²            → q'² z ≤ v² (on the side of q')
- acceleration  q'' z + ½ q' z'        within [lower, upper]
- torque        a z' + b z + c (+ d √z) within [lower, upper]
- jerk          |L| √z ≤ J, L = q''' z + 3/2 q'' z' + ½ q' z''  →  ±L ≤ J/√z, with J/√z replaced by its
  tangent at the reference z̄ (convex, so the tangent lies below: conservative)

√z in viscous friction is concave: its tangent at z̄ lies above it, the chord from 0 to the velocity cap
below it; each side of the torque limit takes the bound that is conservative for it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..limits import JointBounds
from ..path import PathSamples
from ..robot import ProjectedDynamics

VELOCITY, ACCELERATION, TORQUE, JERK = 0, 1, 2, 3
QUANTITY_NAMES = ("velocity", "acceleration", "torque", "jerk")


@dataclass(frozen=True, eq=False)
class PointMaps:
    """Sparse (M, n_var) maps from the variables to z, z', z'' at M points."""

    value: sp.csr_matrix
    slope: sp.csr_matrix
    curvature: sp.csr_matrix
    _banded: tuple | None = field(default=None, repr=False)

    @property
    def n_var(self) -> int:
        return self.value.shape[1]

    def banded(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each point's few columns: ``columns`` (M, w), the three maps' values there, (3, M, w), and which of
        the w slots are real (M, w) (the slots a point with fewer columns does not use hold no weight).

        A row of a profile touches only a few variables (2 for piecewise-linear z, d + 1 for a B-spline), so
        every row can be assembled at once from these padded arrays instead of one sparse product per joint.
        """
        if self._banded is not None:
            return self._banded
        maps = [_canonical(m) for m in (self.value, self.slope, self.curvature)]
        M = maps[0].shape[0]
        first = np.full(M, np.iinfo(np.int64).max)
        last = np.full(M, -1)
        for m in maps:  # sorted, each column once: a row's first and last entries bound its band
            filled = np.diff(m.indptr) > 0
            first[filled] = np.minimum(first[filled], m.indices[m.indptr[:-1][filled]])
            last[filled] = np.maximum(last[filled], m.indices[m.indptr[1:][filled] - 1])
        empty = last < 0
        first[empty], last[empty] = 0, 0
        width = max(int((last - first).max(initial=0)) + 1, 1)
        values = np.zeros((3, M, width))
        real = np.zeros((M, width), dtype=bool)
        for c, m in enumerate(maps):
            r = np.repeat(np.arange(M), np.diff(m.indptr))
            slot = m.indices - first[r]
            values[c, r, slot] = m.data
            real[r, slot] = True
        columns = np.minimum(first[:, None] + np.arange(width)[None, :], maps[0].shape[1] - 1)
        values[:, ~real] = 0.0
        object.__setattr__(self, "_banded", (columns, values, real))  # the maps never change: compute this once
        return self._banded

    @classmethod
    def from_bands(cls, columns: np.ndarray, values: np.ndarray, n_var: int, real: np.ndarray | None = None):
        """The maps of ``banded`` given as bands: ``columns`` (M, w), increasing along each row, ``values``
        (3, M, w) of z, z', z'' (``real``: the slots in use, default all), for ``n_var`` variables."""
        M, w = columns.shape
        real = np.ones((M, w), dtype=bool) if real is None else real
        starts = np.zeros(M + 1, dtype=np.int64)
        np.cumsum(real.sum(axis=1), out=starts[1:])
        value, slope, curvature = (sp.csr_matrix((v[real], columns[real], starts), shape=(M, n_var)) for v in values)
        return cls(value, slope, curvature, (columns, values, real))

    @classmethod
    def joined(cls, maps: list["PointMaps"]) -> "PointMaps":
        """The maps of several sets of points, one set after the other."""
        if len(maps) == 1:
            return maps[0]
        columns, values, real = zip(*(m.banded() for m in maps))
        if len({c.shape[1] for c in columns}) == 1:  # one band width (one family): join the bands
            return cls.from_bands(np.concatenate(columns), np.concatenate(values, axis=1), maps[0].n_var,
                                  np.concatenate(real))
        return cls(*(sp.vstack([getattr(m, f) for m in maps], format="csr") for f in ("value", "slope", "curvature")))

    def profile_at(self, x: np.ndarray, points: np.ndarray | None = None) -> np.ndarray:
        """z, z', z'' (3, M) at the points (or at ``points`` of them) for the variables x: three sparse products,
        done on the bands."""
        columns, values, _ = self.banded()
        if points is not None:
            columns, values = columns[points], values[:, points]
        return np.einsum("cmw,mw->cm", values, x[columns])


def _canonical(m) -> sp.csr_matrix:
    """``m`` as CSR with sorted column indices, each at most once per row (copied only if it is not so)."""
    m = sp.csr_matrix(m)
    if not m.has_canonical_format:
        m = m.copy()
        m.sum_duplicates()
    return m


@dataclass(frozen=True)
class LinearRows:
    """Rows lower ≤ A x ≤ upper with A (R, n_var) sparse, and what each row stands for.

    ``quantity`` (R,) one of VELOCITY … JERK, ``joint`` (R,) 0-based, ``point`` (R,) the index of the point,
    ``scale`` (R,) the row's own unit (the limit's magnitude, in the row's units): every row is divided by it, so
    a row's slack is in units of its limit.
    """

    A: sp.csr_matrix
    lower: np.ndarray
    upper: np.ndarray
    quantity: np.ndarray
    joint: np.ndarray
    point: np.ndarray
    scale: np.ndarray

    @property
    def count(self) -> int:
        return self.A.shape[0]


@dataclass
class RowBlock:
    """Rows coef_z z + coef_dz z' + coef_d2z z'' + constant within [lower, upper]: arrays (M', n), one per point and joint."""

    quantity: int
    coef_z: np.ndarray
    coef_dz: np.ndarray
    coef_d2z: np.ndarray
    constant: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    scale: np.ndarray
    points: np.ndarray   # (M',) which points the rows belong to
    keep: np.ndarray | None = None   # (M', n) rows to build; all when None


def stacked(parts: list[LinearRows], point_offsets) -> LinearRows:
    """Rows of several point batches, one after the other; each batch's ``point`` shifted by its offset."""
    return LinearRows(sp.vstack([p.A for p in parts], format="csr"),
                      *(np.concatenate([getattr(p, f) for p in parts]) for f in ("lower", "upper", "quantity", "joint")),
                      np.concatenate([p.point + offset for p, offset in zip(parts, point_offsets)]),
                      np.concatenate([p.scale for p in parts]))


def joint_velocity_caps(dq: np.ndarray, velocity: JointBounds) -> np.ndarray:
    """Largest z (M, n) that keeps each joint's q' √z within its velocity limit (on the side of q'); inf where q' = 0."""
    limit = np.where(dq >= 0, velocity.upper, -velocity.lower)
    with np.errstate(divide="ignore"):
        return (limit / np.abs(dq)) ** 2


def velocity_caps(dq: np.ndarray, velocity: JointBounds | None) -> np.ndarray:
    """Largest z (M,) that keeps every joint's q' √z within its velocity limit, at M points with q' (M, n)."""
    if velocity is None:
        return np.full(dq.shape[0], np.inf)
    return joint_velocity_caps(dq, velocity).min(axis=1)


def reference_free(bounds: dict[str, JointBounds], dynamics: ProjectedDynamics | None) -> set[str]:
    """The quantities whose rows do not depend on the reference profile (all but jerk and viscous torque)."""
    viscous = dynamics is not None and bool(np.any(dynamics.d))
    return {"velocity", "acceleration"} | (set() if viscous else {"torque"})


def build_rows(maps: PointMaps, samples: PathSamples, bounds: dict[str, JointBounds],
               dynamics: ProjectedDynamics | None = None, *, velocity_rows: np.ndarray | None = None,
               z_reference: np.ndarray | None = None, z_caps: np.ndarray | None = None,
               quantities: set[str] | None = None) -> LinearRows:
    """All rows at the M points of ``maps`` (``samples``, ``dynamics`` evaluated there); see ``row_blocks``."""
    return assemble(maps, row_blocks(samples, bounds, dynamics, velocity_rows=velocity_rows,
                                     z_reference=z_reference, z_caps=z_caps, quantities=quantities))


def row_blocks(samples: PathSamples, bounds: dict[str, JointBounds], dynamics: ProjectedDynamics | None = None, *,
               velocity_rows: np.ndarray | None = None, z_reference: np.ndarray | None = None,
               z_caps: np.ndarray | None = None, quantities: set[str] | None = None) -> list[RowBlock]:
    """The rows at M points as blocks of (M', n) coefficients, in a fixed order for given bounds and quantities.

    quantities: only the rows of these limits (default: every limit in ``bounds``).
    velocity_rows (M,) bool: where velocity gets a row (where it is not already a column bound).
    z_reference (M,): the previous iterate's z at the points, for the jerk and viscous linearisations;
    without it the jerk rows are free (unbounded) and the viscous term is dropped: a first, non-conservative
    step whose rows have the same shape as the later ones, so that a solver can warm-start from it.
    z_caps (M,): velocity caps at the points (the chord of √z for viscous friction).
    """
    M = samples.dq.shape[0]
    zeros = np.zeros_like(samples.dq)
    all_points = np.arange(M)
    parts: list[RowBlock] = []
    if quantities is not None:
        bounds = {name: limit for name, limit in bounds.items() if name in quantities}
    if "velocity" in bounds and velocity_rows is not None and velocity_rows.any():
        parts.append(_velocity_part(samples.dq, bounds["velocity"], np.flatnonzero(velocity_rows)))
    if "acceleration" in bounds:
        parts.append(_part(ACCELERATION, samples.ddq, 0.5 * samples.dq, zeros, 0.0, bounds["acceleration"],
                           all_points))
    if "torque" in bounds and dynamics is not None:
        parts.extend(_torque_parts(dynamics, bounds["torque"], z_reference, z_caps, all_points))
    if "jerk" in bounds:
        parts.extend(_jerk_parts(samples, bounds["jerk"], z_reference, all_points))
    return [p for p in parts if p is not None]


def _part(quantity, coef_z, coef_dz, coef_d2z, constant, limit: JointBounds, points, lower=None, upper=None, scale=None):
    """A block of rows divided by ``scale`` (default: the limit's magnitude), so that every row reads in units of
    its own limit: bounds of order one whatever the limit's size, for the solvers' absolute tolerances."""
    n = coef_z.shape[1]
    if not n:
        return None
    shape = coef_z.shape
    unset = limit.unset
    if unset.size == n:
        return None
    scale = np.broadcast_to(np.maximum(limit.upper, -limit.lower) if scale is None else scale, shape)
    if unset.size:  # a joint whose limit is unset gets no rows (and unit scale, so that its slots stay finite)
        scale = np.where(np.isinf(scale), 1.0, scale)
    block = RowBlock(quantity, coef_z / scale, coef_dz / scale, coef_d2z / scale,
                     np.broadcast_to(constant, shape) / scale,
                     np.broadcast_to(limit.lower if lower is None else lower, shape) / scale,
                     np.broadcast_to(limit.upper if upper is None else upper, shape) / scale, scale, points)
    if unset.size:
        keep = np.ones(shape, dtype=bool)
        keep[:, unset] = False
        block.keep = keep
    return block


def _velocity_part(dq, limit: JointBounds, chosen):
    """At each point every joint's row reads z ≤ (v_j / q'_j)²: only the joint with the smallest cap binds."""
    dq = dq[chosen]
    side = np.where(dq >= 0, limit.upper, -limit.lower)
    caps = joint_velocity_caps(dq, limit)
    j = np.argmin(caps, axis=1)
    keep = np.isfinite(caps[np.arange(chosen.size), j])
    chosen, j, dq, side = chosen[keep], j[keep], dq[keep], side[keep]
    mask = np.zeros_like(dq, dtype=bool)
    mask[np.arange(chosen.size), j] = True
    coef_z = np.where(mask, dq**2, 0.0)   # rows of the other joints stay empty: they are dropped below
    zero = np.zeros_like(dq)
    part = _part(VELOCITY, coef_z, zero, zero, 0.0, limit, chosen, lower=-np.inf, upper=np.where(mask, side**2, np.inf),
                 scale=np.maximum(limit.upper, -limit.lower) ** 2)
    part.keep = mask if part.keep is None else part.keep & mask
    return part


def _torque_parts(dyn: ProjectedDynamics, torque: JointBounds, z_reference, z_caps, points):
    zero = np.zeros_like(dyn.a)
    if not np.any(dyn.d):
        return [_part(TORQUE, dyn.b, dyn.a, zero, dyn.c, torque, points)]
    if z_reference is None:
        over_slope = under_slope = over_offset = under_offset = zero
    else:
        # any tangent of √z lies above it; flooring the touch point keeps the slope moderate near z = 0
        root = np.sqrt(np.maximum(z_reference, _floor(z_reference)))[:, None]
        chord = np.where(np.isfinite(z_caps), 1.0 / np.sqrt(np.maximum(z_caps, 1e-300)), 0.0)[:, None]
        d = dyn.d
        tangent_slope, tangent_offset = d / (2.0 * root), d * root / 2.0
        over_slope = np.where(d >= 0, tangent_slope, d * chord)
        over_offset = np.where(d >= 0, tangent_offset, 0.0)
        under_slope = np.where(d >= 0, d * chord, tangent_slope)
        under_offset = np.where(d >= 0, 0.0, tangent_offset)
    return [_part(TORQUE, dyn.b + over_slope, dyn.a, zero, dyn.c + over_offset, torque, points, lower=-np.inf),
            _part(TORQUE, dyn.b + under_slope, dyn.a, zero, dyn.c + under_offset, torque, points, upper=np.inf)]


def _jerk_parts(samples: PathSamples, jerk: JointBounds, z_reference, points):
    """±L ≤ tangent of J/√z at z̄, each row scaled by z̄^{3/2}/J: ±(z̄^{3/2}/J) L + ½ z ≤ 3/2 z̄.

    Without a reference the rows are there but free (no bound), so that every step has rows of one shape."""
    free = z_reference is None
    z_bar = np.ones((samples.dq.shape[0], 1)) if free else np.maximum(z_reference, _floor(z_reference))[:, None]
    weight = z_bar**1.5
    coef_z, coef_dz, coef_d2z = samples.dddq, 1.5 * samples.ddq, 0.5 * samples.dq
    rows = []
    for sign, limit in ((1.0, jerk.upper), (-1.0, -jerk.lower)):
        w = sign * weight / limit
        rows.append(_part(JERK, w * coef_z + 0.5, w * coef_dz, w * coef_d2z, 0.0, jerk, points, lower=-np.inf,
                          upper=np.inf if free else 1.5 * z_bar, scale=z_bar))
    return rows


def _floor(z_reference):
    return 1e-4 * max(float(np.max(z_reference, initial=0.0)), 1e-6)


def assemble(maps: PointMaps, parts: list[RowBlock]) -> LinearRows:
    """The sparse rows of ``parts``, part by part, each part's rows joint by joint and point by point."""
    n_var = maps.n_var
    entries = []  # (part, row, joint) of every row to build, joint-major
    for p in parts:
        if p.keep is None:
            n, m = p.coef_z.shape[1], p.coef_z.shape[0]
            entries.append((p, np.tile(np.arange(m), n), np.repeat(np.arange(n), m)))
        else:
            joint, row = np.nonzero(p.keep.T)
            entries.append((p, row, joint))
    if not entries:
        empty_i = np.empty(0, dtype=int)
        return LinearRows(sp.csr_matrix((0, n_var)), np.empty(0), np.empty(0), empty_i, empty_i, empty_i,
                          np.empty(0))

    def gather(name):
        return np.concatenate([getattr(p, name)[row, joint] for p, row, joint in entries])

    coef_z, coef_dz, coef_d2z, constant = (gather(f) for f in ("coef_z", "coef_dz", "coef_d2z", "constant"))
    lower, upper, scale = gather("lower") - constant, gather("upper") - constant, gather("scale")
    quantity = np.concatenate([np.full(row.size, p.quantity) for p, row, _ in entries])
    joint = np.concatenate([joint for _, _, joint in entries])
    point = np.concatenate([p.points[row] for p, row, _ in entries])
    return LinearRows(sparse_rows(maps, point, coef_z, coef_dz, coef_d2z), lower, upper, quantity, joint, point,
                      scale)


def sparse_rows(maps: PointMaps, point: np.ndarray, coef_z, coef_dz, coef_d2z) -> sp.csr_matrix:
    """One row coef_z z + coef_dz z' + coef_d2z z'' per entry, at the entry's ``point`` of ``maps``."""
    return as_csr(row_entries(maps, point, coef_z, coef_dz, coef_d2z), maps.n_var)


def as_csr(entries, n_var: int) -> sp.csr_matrix:
    """Rows in the compressed form of ``row_entries`` as a sparse matrix with ``n_var`` columns."""
    starts, indices, values = entries
    return sp.csr_matrix((values, indices, starts), shape=(starts.size - 1, n_var))


def row_entries(maps: PointMaps, point: np.ndarray, coef_z, coef_dz, coef_d2z):
    """The rows of ``sparse_rows`` in compressed form: (row starts (R+1,), column indices, values)."""
    columns, values, real = maps.banded()
    data = (coef_z[:, None] * values[0, point] + coef_dz[:, None] * values[1, point]
            + coef_d2z[:, None] * values[2, point])
    keep = real[point]
    starts = np.zeros(point.size + 1, dtype=np.int64)
    np.cumsum(keep.sum(axis=1), out=starts[1:])
    return starts, columns[point][keep], data[keep]
