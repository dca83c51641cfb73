"""Row generation for LPs whose few variables meet thousands of rows (B-spline z: 61 control points against
about 10 000 rows at N = 100).

HiGHS's cost per simplex iteration grows with the rows its model holds (what holding every row costs against
generating them: docs/benchmarks.md, from benchmarks/row_generation_ablation.py), so the model holds only rows
that some solution broke. It starts from the velocity
rows, which bound z everywhere; after each solve it takes, at every point, the one row broken most there (the
others at that point are mostly redundant), and solves again, until no row is broken. An optimum over a
subset of the rows that keeps all of them is the optimum of the whole LP.

One HiGHS model (``LiveLp``) serves the whole plan: a step of the sequential scheme swaps the held tangent
rows for those at the new reference, keeping their basis status, and a repair round adds its points' rows.
Every solve starts from the last basis, so a step whose active rows barely moved takes few iterations. The
first solve starts from a guessed basis (the rows the velocity-cap profile breaks), and when few rows break,
the rows just ahead of them come in too (a binding stretch's front moves a few points per round). For few
rows per variable (piecewise-linear z, about 25) it pays too: the front rule keeps its rounds few.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .formulations.max_speed_lp import node_bounds
from .formulations.rows import LinearRows, PointMaps, RowBlock, as_csr, reference_free, row_blocks, row_entries
from .solvers.highs import LiveLp
from .solvers.status import SolverOutcome, Status

MAX_ROUNDS = 200
# rounds of one solve after which every remaining row is held: rows can form a chain, each broken only once
# its neighbour holds (a bang-bang profile: one node per round); held from the start instead, they cost
# 2–4× the time on 6-DOF paths (benchmarks/row_generation_ablation.py, "all rows held")
ESCALATE_AFTER = 50
FRONT_BELOW = 0.2     # fewer broken rows than this fraction of the points: hold the rows ahead of them too
FRONT_SPAN = 0.02     # … at the points within this fraction of the path on either side
ROW_TOLERANCE = 1e-7  # a held-out row counts as broken beyond this fraction of its bound (at least 1e-7): below
# HiGHS's own primal feasibility tolerance (1e-7) a broken row would cost a solve that changes nothing


@dataclass
class _Stack:
    """Row blocks at M points stacked point by point, (M, B, n): block b's row for point i and component j
    (joint, axis …; n the widest block's) reads coef[0] z + coef[1] z' + coef[2] z'' + coef[3] within
    [lower, upper] (free where the block has no row)."""

    quantity: np.ndarray   # (B,)
    coef: np.ndarray       # (4, M, B, n)
    lower: np.ndarray
    upper: np.ndarray
    scale: np.ndarray

    @classmethod
    def of(cls, blocks: list[RowBlock], M: int, n: int, layout: list[tuple[int, int]]) -> "_Stack":
        """``blocks`` in the slots of ``layout`` (one (quantity, k) per slot: the k-th block of that quantity);
        a slot no block fills holds free rows."""
        B = len(layout)
        stack = cls(np.array([quantity for quantity, _ in layout], dtype=int), np.zeros((4, M, B, n)),
                    np.full((M, B, n), -np.inf), np.full((M, B, n), np.inf), np.ones((M, B, n)))
        stack.fill(blocks, layout)
        return stack

    def fill(self, blocks: list[RowBlock], layout: list[tuple[int, int]], first_slot: int = 0,
             first_point: int = 0) -> None:
        """Write ``blocks`` over the rows they stand for: slot ``first_slot`` + its place in ``layout``, points
        ``first_point`` + its points."""
        for block, key in zip(blocks, _keys(blocks)):
            b, i = first_slot + layout.index(key), first_point + block.points
            c = slice(0, block.coef_z.shape[1])
            self.coef[0, i, b, c], self.coef[1, i, b, c] = block.coef_z, block.coef_dz
            self.coef[2, i, b, c], self.coef[3, i, b, c] = block.coef_d2z, block.constant
            if block.keep is None:
                self.lower[i, b, c], self.upper[i, b, c] = block.lower, block.upper
            else:
                self.lower[i, b, c] = np.where(block.keep, block.lower, -np.inf)
                self.upper[i, b, c] = np.where(block.keep, block.upper, np.inf)
            self.scale[i, b, c] = block.scale

    @classmethod
    def joined(cls, stacks: list["_Stack"]) -> "_Stack":
        """Stacks of consecutive batches as one, point after point."""
        if len(stacks) == 1:
            return stacks[0]
        return cls(stacks[0].quantity, np.concatenate([s.coef for s in stacks], axis=1),
                   *(np.concatenate([getattr(s, f) for s in stacks]) for f in ("lower", "upper", "scale")))

    def tolerance(self, slots=slice(None)) -> np.ndarray:
        """How far each row (of ``slots``) may be broken before it counts: ROW_TOLERANCE of its bound, at least
        ROW_TOLERANCE."""
        constant = self.coef[3][:, slots]
        with np.errstate(invalid="ignore"):
            nearest = np.fmin(np.abs(self.lower[:, slots] - constant), np.abs(self.upper[:, slots] - constant))
        return ROW_TOLERANCE * np.maximum(1.0, np.where(np.isfinite(nearest), nearest, 0.0))


class RowGeneration:
    """The max-speed LP of ``family`` (needs ``objective_weights()``) over the rows at all batches of points,
    solved by row generation in one live HiGHS model.

    All points so far form one pool: their rows stacked (M, B, n), reference-free blocks first, with each
    row's tolerance and the model row that holds it (-1: not held)."""

    def __init__(self, family, bounds, col_caps, z_start: float, z_end: float):
        self.family = family
        col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
        self.lp = LiveLp(family.objective_weights(), col_lower, col_upper)
        self.bounds = bounds
        self.batches: list = []
        self.maps = None
        self.coarse = self.positions = None        # (M,) per point: a grid node?, its s
        self.order_all = self.order_coarse = None  # the points, and the coarse ones, in order of s
        self.stack = self.tolerance = self.held = None
        self.fixed, self.moving, self.layout, self.n_fixed = set(), set(), [], 0
        # the speed-like limits (joint velocity, frame speeds): their rows bound z at every point
        self.cap_codes = [code for code, limit in enumerate(bounds.values()) if limit.caps_z]
        self.width = 0
        self.x_reference = None
        self.last = None
        self.guessed = False  # the model starts from a guessed basis, not yet solved from

    def solve(self, batches, x_reference=None, coarse: bool = False) -> SolverOutcome:
        """Optimum over the rows of ``batches`` (all so far: the new ones are added), jerk and viscous rows
        linearised at ``x_reference`` (None: left free, resp. dropped).

        coarse: only the rows at the batches' ``coarse`` points (the grid nodes) count: a start whose only use
        is to give the sequential scheme its first linearisation point needs no more (fewer simplex iterations
        per plan: docs/benchmarks.md), and the rows it leaves out come in at the next step. (Stopping its rounds
        early, before the optimum, costs more at the next step than the rounds it saves.)"""
        if x_reference is not self.x_reference:
            self.x_reference = x_reference
            self._relinearise()
        if len(batches) > len(self.batches):
            self._add_batches(batches[len(self.batches):])
        iterations, solve_s = 0, 0.0
        # when HiGHS ends without an answer ("Unknown", "Not Set"): from the slack basis, then by primal simplex
        fallbacks = ["slack", "primal"]
        primal = False
        for rounds in range(MAX_ROUNDS):
            if rounds == ESCALATE_AFTER:
                self._hold_everything(coarse)
            # a model nothing was added to or swapped in since its last solve has that solve's optimum
            if self.lp.changed or self.last is None:
                self.last = outcome = self.lp.solve(primal=True) if primal else self.lp.solve()
                iterations += outcome.iterations
                solve_s += outcome.solve_time_s
                if outcome.status == Status.SOLVER_ERROR and fallbacks:
                    # a guessed start basis can be nearly singular (measured: 81 control points on 100
                    # intervals): the slack basis works; the dual simplex can end in "Unknown" on an
                    # infeasible LP from any basis (measured: a torque limit below gravity, B-spline z on a
                    # stretched path parameter, N = 200), where the primal simplex finds it infeasible
                    primal = fallbacks.pop(0) == "primal" or primal
                    if self.guessed:
                        fallbacks.insert(0, "slack")  # a failed guess does not use up the fallbacks
                    self.guessed = False
                    self.lp.forget_start()
                    continue
            else:
                outcome = self.last
            self.guessed = self.guessed and not outcome.status.usable
            if self.lp.unbounded and self._hold_everything():
                continue  # the rows held so far did not bound the objective
            if not outcome.status.usable or not self._hold_broken_rows(outcome.x, coarse):
                return SolverOutcome(outcome.status, outcome.x, outcome.objective, solve_s, outcome.backend,
                                     outcome.message, iterations)
        return SolverOutcome(Status.LIMIT_REACHED, None, np.nan, solve_s, "HiGHS",
                             f"row generation did not settle in {MAX_ROUNDS} rounds", iterations)

    def rows(self, batches, x_reference=None) -> LinearRows:
        """Every row of ``batches`` at ``x_reference``, held or not (for a diagnosis)."""
        stack = self._stack(batches, x_reference=x_reference)
        i, b, j = np.nonzero(np.isfinite(stack.lower) | np.isfinite(stack.upper))
        maps = PointMaps.joined([batch.maps for batch in batches])
        entries, lower, upper = self._rows(maps, stack, i, b, j)
        return LinearRows(as_csr(entries, maps.n_var), lower, upper, stack.quantity[b], j, i, stack.scale[i, b, j])

    def _fixed_blocks(self, batch) -> list[RowBlock]:
        return row_blocks(batch.at, self.bounds, velocity_rows=batch.velocity, quantities=self.fixed)

    def _moving_blocks(self, batch, x_reference) -> list[RowBlock]:
        if not self.moving:
            return []
        z_reference = None if x_reference is None else batch.maps.value @ x_reference
        return row_blocks(batch.at, self.bounds, velocity_rows=batch.velocity, z_reference=z_reference,
                          z_caps=batch.caps, quantities=self.moving)

    def _stack(self, batches, x_reference=None, first_blocks=None) -> _Stack:
        """The stacked rows over ``batches``, batch after batch, in the plan's layout of blocks;
        ``first_blocks``: the first batch's blocks, already made."""
        stacks = []
        for index, batch in enumerate(batches):
            blocks = first_blocks if index == 0 and first_blocks is not None else \
                self._fixed_blocks(batch) + self._moving_blocks(batch, x_reference)
            stacks.append(_Stack.of(blocks, batch.index.size, self.width, self.layout))
        return _Stack.joined(stacks)

    def _plan_layout(self, batch):
        """Which quantities move with the reference, and one slot per block: the first batch (the whole path)
        decides, so that every batch's rows stack alike. A batch without speed rows (piecewise-linear z has the
        speed caps as column bounds) still leaves their slots to the later ones (a repair's points have them)."""
        self.fixed = reference_free(self.bounds, batch.at)
        self.moving = set(self.bounds) - self.fixed
        fixed, moving = self._fixed_blocks(batch), self._moving_blocks(batch, self.x_reference)
        keys = _keys(fixed)
        keys = [(code, 0) for code in self.cap_codes if (code, 0) not in keys] + keys
        self.layout, self.n_fixed = keys + _keys(moving), len(keys)
        self.width = max([b.coef_z.shape[1] for b in fixed + moving] + [batch.at.samples.dq.shape[1]])
        return fixed + moving

    @staticmethod
    def _rows(maps, stack: _Stack, i, b, j):
        """The rows (point i, block b, joint j) of a stack: (compressed entries, lower, upper)."""
        coef = stack.coef[:, i, b, j]
        return (row_entries(maps, i, coef[0], coef[1], coef[2]), stack.lower[i, b, j] - coef[3],
                stack.upper[i, b, j] - coef[3])

    def _add_batches(self, new):
        seed = not self.batches
        self.batches = self.batches + list(new)
        self.maps = PointMaps.joined([batch.maps for batch in self.batches])
        self.coarse = np.concatenate([b.coarse for b in self.batches])
        self.positions = np.concatenate([b.positions for b in self.batches])
        self.order_all = np.argsort(self.positions, kind="stable")
        self.order_coarse = self.order_all[self.coarse[self.order_all]]
        first_blocks = self._plan_layout(new[0]) if seed else None
        stack = self._stack(new, x_reference=self.x_reference, first_blocks=first_blocks)
        held = np.full(stack.lower.shape, -1)
        if self.stack is None:
            self.stack, self.tolerance, self.held = stack, stack.tolerance(), held
        else:
            self.stack = _Stack.joined([self.stack, stack])
            self.tolerance = np.concatenate([self.tolerance, stack.tolerance()])
            self.held = np.concatenate([self.held, held])
        if seed:  # the speed rows bound z at every point, and so the objective (or the column caps do)
            caps = np.isfinite(self.stack.upper) & np.isin(self.stack.quantity, self.cap_codes)[None, :, None]
            self._hold(caps & self.coarse[:, None, None])
            if hasattr(self.family, "guess") and self.cap_codes:
                self._start_from_the_velocity_caps(new[0])

    def _start_from_the_velocity_caps(self, batch):
        """Guess the optimum's active rows from the profile that rides the velocity caps: at each node, the row
        that profile breaks most, or its velocity row if it breaks none; hold those rows and start HiGHS from
        the basis in which each control point is paired with the guessed row at its nearest node. Measured on
        50 plans (10 random Racer3 paths, 21 to 101 control points, N = 100): 43 % fewer simplex iterations."""
        nodes = np.flatnonzero(self.coarse[:batch.index.size] & np.isfinite(batch.caps))
        if nodes.size < 2:
            return
        s = batch.positions
        x = self.family.guess(s[nodes], batch.caps[nodes])
        nodes_value, excess = self._excess(x, nodes)
        caps = np.flatnonzero(np.isin(self.stack.quantity, self.cap_codes))
        excess[:, caps, :] = -np.inf  # rides the caps: its speed rows hold
        M, B, n = self.stack.lower.shape
        flat = excess.reshape(nodes.size, B * n)
        worst, broken = np.zeros(M, dtype=int), np.zeros(M, dtype=bool)
        value = np.zeros((M, B, n))
        worst[nodes] = np.argmax(flat, axis=1)
        broken[nodes] = flat[np.arange(nodes.size), worst[nodes]] > 1.0
        value[nodes] = nodes_value
        i = np.flatnonzero(broken)
        self._hold_at(i, worst[i] // n, worst[i] % n)
        # the end nodes carry only the fixed end control points: no basic column can pair with their rows
        inner = nodes[(s[nodes] > s[nodes].min()) & (s[nodes] < s[nodes].max())]
        columns, points = self.family.anchors(s[inner])
        points = inner[points]
        cap_b, cap_j = self._tightest_speed_row(points, caps)
        b = np.where(broken[points], worst[points] // n, cap_b)
        j = np.where(broken[points], worst[points] % n, cap_j)
        row = self.held[points, b, j]
        usable = row >= 0
        upper = value[points, b, j] >= self.stack.upper[points, b, j]
        upper |= ~broken[points]  # a speed row is active at its upper bound
        self.lp.start_from(columns[usable], row[usable], upper[usable])
        self.guessed = True

    def _tightest_speed_row(self, points, slots):
        """(block, component) of the held speed row with the smallest cap at each of ``points``, among the
        blocks ``slots`` (any held row where none is)."""
        stack = self.stack
        with np.errstate(divide="ignore", invalid="ignore"):
            cap = stack.upper[points][:, slots] / stack.coef[0][points][:, slots]
        cap = np.where((self.held[points][:, slots] >= 0) & (cap > 0), cap, np.inf)
        flat = np.argmin(cap.reshape(points.size, -1), axis=1)
        n = cap.shape[2]
        return slots[flat // n], flat % n

    def _relinearise(self):
        """Swap every held jerk/viscous row for its tangent at the new reference, in one model change."""
        k = self.n_fixed
        if self.stack is None or len(self.layout) == k:
            return
        first = 0
        for batch in self.batches:
            self.stack.fill(self._moving_blocks(batch, self.x_reference), self.layout[k:], k, first)
            first += batch.index.size
        self.tolerance[:, k:] = self.stack.tolerance(slice(k, None))
        i, b, j = np.nonzero(self.held[:, k:] >= 0)
        if i.size:
            b = b + k
            new, renumber = self.lp.replace_rows(self.held[i, b, j], *self._rows(self.maps, self.stack, i, b, j))
            self.held = np.where(self.held >= 0, renumber[np.maximum(self.held, 0)], -1)
            self.held[i, b, j] = new

    def _hold(self, mask: np.ndarray):
        self._hold_at(*np.nonzero(mask & (self.held < 0)))

    def _hold_at(self, i, b, j):
        """Add the rows (point i, block b, joint j), none of them held yet, to the model."""
        self.held[i, b, j] = self.lp.add_rows(*self._rows(self.maps, self.stack, i, b, j))

    def _hold_everything(self, coarse: bool = False) -> bool:
        free = (np.isfinite(self.stack.lower) | np.isfinite(self.stack.upper)) & (self.held < 0)
        if coarse:
            free &= self.coarse[:, None, None]
        if free.any():
            self._hold(free)
        return bool(free.any())

    def _excess(self, x, points: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The activity at x of every row at ``points`` (M',; default all), and by how much it is broken in
        units of its tolerance: (M', B, n) each."""
        stack, tolerance = self.stack, self.tolerance
        coef, lower, upper = stack.coef, stack.lower, stack.upper
        if points is not None:
            coef, lower, upper, tolerance = coef[:, points], lower[points], upper[points], tolerance[points]
        profile = np.ones((4, lower.shape[0]))
        profile[:3] = self.maps.profile_at(x, points)
        value = np.einsum("cibj,ci->ibj", coef, profile)
        with np.errstate(invalid="ignore"):  # inf − inf on a free side: not broken
            return value, np.fmax(value - upper, lower - value) / tolerance

    def _with_the_front(self, i, b, j, coarse: bool):
        """The rows (point i, block b, joint j) and the same limit's rows at the points within FRONT_SPAN of
        the path on either side of each (among the coarse points if ``coarse``), not yet held.

        Few broken rows are mostly the front of a stretch where one limit binds, and it moves a few points per
        round (seen at N = 1000: a torque-limited start advancing one node per round); holding the rows ahead
        of it cut the HiGHS solves from 41 to 11 (at N = 100: from 10 to 7)."""
        order = self.order_coarse if coarse else self.order_all
        rank = np.full(self.positions.size, -1)
        rank[order] = np.arange(order.size)
        k = int(np.ceil(FRONT_SPAN * order.size))
        steps = np.concatenate([np.arange(-k, 0), np.arange(1, k + 1)])
        near = rank[i][:, None] + steps[None, :]
        inside = (near >= 0) & (near < order.size) & (rank[i] >= 0)[:, None]
        points = np.concatenate([i, order[near[inside]]])
        blocks = np.concatenate([b, np.broadcast_to(b[:, None], near.shape)[inside]])
        joints = np.concatenate([j, np.broadcast_to(j[:, None], near.shape)[inside]])
        stack = self.stack
        keep = (self.held[points, blocks, joints] < 0) & (np.isfinite(stack.lower[points, blocks, joints])
                                                         | np.isfinite(stack.upper[points, blocks, joints]))
        points, blocks, joints = points[keep], blocks[keep], joints[keep]
        _, first = np.unique((points * stack.lower.shape[1] + blocks) * stack.lower.shape[2] + joints,
                             return_index=True)
        return points[first], blocks[first], joints[first]

    def _hold_broken_rows(self, x, coarse: bool = False) -> bool:
        """Hold, at every point where a row is broken, the one broken most (only at the coarse points if
        ``coarse``); False if none is."""
        points = self.order_coarse if coarse else None
        _, excess = self._excess(x, points)
        M, B, n = excess.shape
        excess = excess.reshape(M, B * n)
        held = self.held if points is None else self.held[points]
        excess[held.reshape(M, B * n) >= 0] = -np.inf
        worst = np.argmax(excess, axis=1)
        local = np.flatnonzero(excess[np.arange(M), worst] > 1.0)
        broken = local if points is None else points[local]
        if broken.size:
            i, b, j = broken, worst[local] // n, worst[local] % n
            if broken.size < FRONT_BELOW * M:
                i, b, j = self._with_the_front(i, b, j, coarse)
            self._hold_at(i, b, j)
        return bool(broken.size)


def _keys(blocks: list[RowBlock]) -> list[tuple[int, int]]:
    """(quantity, k) of each block: the k-th block of its quantity (torque with viscous friction and jerk
    come in two, one per side)."""
    seen: dict[int, int] = {}
    keys = []
    for block in blocks:
        keys.append((block.quantity, seen.get(block.quantity, 0)))
        seen[block.quantity] = keys[-1][1] + 1
    return keys

