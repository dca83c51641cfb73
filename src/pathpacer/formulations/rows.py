"""Constraint rows, linear in a profile's variables x (node values z_k, or B-spline control points p_i).

Every limit at a point s is a function of z, z', z'' there (and √z for velocity, jerk and viscous
friction). A profile family supplies ``PointMaps``: sparse maps from x to z, z', z'' at M points, so one
builder serves every family; each limit kind (``pathpacer.kinds``, one module each) gives its rows at the
points as ``RowBlock``s of coefficients of z, z', z'' per point and component (key: q', q'', q''' the path's
s-derivatives, a, b, c, d the projected dynamics τ = a z' + b z + c + d √z, p', p'' a frame point's):

- velocity      (q' √z)² ≤ v²            → q'² z ≤ v² (on the side of q'); a frame point's speed ‖p'‖² z ≤ V²
- acceleration  q'' z + ½ q' z'           within [lower, upper]; a frame point's p'' z + ½ p' z' alike
- torque        a z' + b z + c (+ d √z)   within [lower, upper]
- jerk          |L| √z ≤ J, L = q''' z + 3/2 q'' z' + ½ q' z''  →  ±L ≤ J/√z, with J/√z replaced by its
  tangent at the reference z̄ (convex, so the tangent lies below: conservative)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp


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

    ``quantity`` (R,) its limit's place among the plan's limits, ``joint`` (R,) its component there (joint,
    axis, polygon side), 0-based, ``point`` (R,) the index of the point, ``scale`` (R,) the row's own unit (the
    limit's magnitude, in the row's units): every row is divided by it, so a row's slack is in units of its limit.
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

    def select(self, mask: np.ndarray) -> "LinearRows":
        """The rows where ``mask`` (R,) holds."""
        return LinearRows(self.A[mask], self.lower[mask], self.upper[mask], self.quantity[mask], self.joint[mask],
                          self.point[mask], self.scale[mask])


@dataclass(frozen=True)
class ConeRows:
    """Second-order cones ‖B_i x‖ ≤ radius_i, one per point: ``B`` (2K, n_var) sparse, rows 2i and 2i + 1 the
    i-th cone's, ``radius`` (K,)."""

    B: sp.csr_matrix
    radius: np.ndarray

    @classmethod
    def at_points(cls, maps: "PointMaps", coef_z: np.ndarray, coef_dz: np.ndarray, radius: np.ndarray) -> "ConeRows":
        """Cones ‖coef_z z + coef_dz z'‖ ≤ radius at the M points of ``maps``: coefficients (M, 2), radius (M,)."""
        M = radius.size
        point = np.repeat(np.arange(M), 2)
        zero = np.zeros(2 * M)
        return cls(sparse_rows(maps, point, coef_z.ravel(), coef_dz.ravel(), zero), np.asarray(radius, dtype=float))

    @classmethod
    def joined(cls, cones: list["ConeRows"], n_var: int) -> "ConeRows":
        if not cones:
            return cls(sp.csr_matrix((0, n_var)), np.empty(0))
        return cls(sp.vstack([c.B for c in cones], format="csr"), np.concatenate([c.radius for c in cones]))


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

    def in_units_of_its_limit(self) -> "RowBlock":
        """The rows divided by ``scale``, so that every row reads in units of its own limit: bounds of order one
        whatever the limit's size, for the solvers' absolute tolerances."""
        scale = np.broadcast_to(self.scale, self.coef_z.shape)
        scale = np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)
        return RowBlock(self.quantity, self.coef_z / scale, self.coef_dz / scale, self.coef_d2z / scale,
                        self.constant / scale, self.lower / scale, self.upper / scale, scale, self.points, self.keep)


def stacked(parts: list[LinearRows], point_offsets) -> LinearRows:
    """Rows of several point batches, one after the other; each batch's ``point`` shifted by its offset."""
    return LinearRows(sp.vstack([p.A for p in parts], format="csr"),
                      *(np.concatenate([getattr(p, f) for p in parts]) for f in ("lower", "upper", "quantity", "joint")),
                      np.concatenate([p.point + offset for p, offset in zip(parts, point_offsets)]),
                      np.concatenate([p.scale for p in parts]))


def velocity_caps(at, bounds: dict) -> np.ndarray:
    """Largest z (M,) that every speed-like limit in ``bounds`` (joint velocity, frame speeds: the kinds with
    ``caps_z``) allows at the points of ``at`` (kinds.AtPoints); inf where none bounds it."""
    from ..kinds import combined_caps
    return combined_caps(bounds, at)


def reference_free(bounds: dict, at) -> set[str]:
    """The limits whose rows do not depend on the reference profile (all but jerk and viscous torque)."""
    return {name for name, limit in bounds.items() if not limit.moves(at)}


def build_rows(maps: PointMaps, at, bounds: dict, *, velocity_rows: np.ndarray | None = None,
               z_reference: np.ndarray | None = None, z_caps: np.ndarray | None = None,
               quantities: set[str] | None = None) -> LinearRows:
    """All rows at the M points of ``maps`` (``at``, a kinds.AtPoints, holds the path there); see ``row_blocks``."""
    return assemble(maps, row_blocks(at, bounds, velocity_rows=velocity_rows, z_reference=z_reference,
                                     z_caps=z_caps, quantities=quantities))


def row_blocks(at, bounds: dict, *, velocity_rows: np.ndarray | None = None, z_reference: np.ndarray | None = None,
               z_caps: np.ndarray | None = None, quantities: set[str] | None = None) -> list[RowBlock]:
    """The rows at M points as blocks of (M', c) coefficients, limit by limit in the order of ``bounds`` (each
    block's ``quantity`` is its limit's place there), so in a fixed order for given bounds and quantities.

    bounds: the imposed limits by name (limit kinds, ``pathpacer.kinds``); quantities: only the rows of these
    (default: all). velocity_rows (M,) bool: where the speed-like limits get rows (where z is not a variable
    already bounded by their caps). z_reference (M,): the previous iterate's z at the points, for the jerk and
    viscous linearisations; without it the jerk rows are free (unbounded) and the viscous term is dropped: a
    first, non-conservative step whose rows have the same shape as the later ones, so that a solver can
    warm-start from it. z_caps (M,): the speed caps at the points (the chord of √z for viscous friction).
    Every row comes divided by its ``scale`` (``RowBlock.in_units_of_its_limit``).
    """
    parts: list[RowBlock] = []
    for code, (name, limit) in enumerate(bounds.items()):
        if quantities is None or name in quantities:
            parts.extend(limit.blocks(at, code, cap_rows=velocity_rows, z_reference=z_reference, z_caps=z_caps))
    return [p.in_units_of_its_limit() for p in parts if p is not None]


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
