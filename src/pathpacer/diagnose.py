"""Why a plan is infeasible: which limit, which joint (or frame), where along the path, by how much.

1. An elastic copy of the LP lets the rows of every limit and joint stretch by a slack σ ≥ 0 (in units of that
   limit) and minimises Σ σ: the limit and joint that need the largest stretch are the culprit.
2. A second LP relaxes only the culprit's rows, all by one σ, and minimises it: σ · limit is the smallest
   raise of that joint's limit with which the job plans, and its tight rows are the worst place.
3. With a moving boundary, a third LP finds the largest boundary speed the limits allow.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from .errors import Infeasible, PathpacerError, SolverFailed
from .formulations.max_speed_lp import LinearProgram, node_bounds
from .formulations.rows import LinearRows
from .kinds import Motion
from .limits import units
from .path import JointPath
from .scaling import TimeUnit
from .solvers.highs import solve_lp


def check_boundary_speeds(path: JointPath, bounds: dict, start_speed: float, end_speed: float, robot=None):
    """Raise Infeasible if a boundary path speed alone drives a joint (or a frame point) over a speed limit, or,
    for a joint that rests at that end of the path (q' = 0: a clamped spline), over its acceleration limit
    (q̈ = q'' ṡ² there, whatever s̈). The error names the worst excess and, for each end that is too fast, the
    largest speed those limits allow at that end (rounded down), so that both ends are told at once."""
    if start_speed == 0 and end_speed == 0:
        return  # at rest no speed limit is met and a resting joint does not accelerate (q̈ = q'' · 0)
    ends = path.evaluate(np.array([path.s_start, path.s_end]))
    scale = float(np.abs(path.evaluate(np.linspace(path.s_start, path.s_end, 17)).dq).max())
    speeds = (start_speed, end_speed)
    # per end: (the speed over the allowed one, the Infeasible's text and fields) of its worst excess
    worst: list[tuple[float, str, dict] | None] = [None, None]
    for index, excess in _resting_excesses(ends, bounds.get("acceleration"), speeds, scale):
        if worst[index] is None or excess[0] > worst[index][0]:
            worst[index] = excess
    caps = [limit for limit in bounds.values() if limit.caps_z]
    if caps:
        z = np.array(speeds, dtype=float) ** 2
        motion = Motion.along(ends, z, np.zeros(2), np.zeros(2), robot)
        for limit in caps:
            values = limit.values(motion)
            ratio = limit.ratio(values, ends.s)
            for label, index, speed in (("start_speed", 0, start_speed), ("end_speed", 1, end_speed)):
                j = int(np.argmax(ratio[index]))
                if ratio[index, j] <= 1.0 or (worst[index] is not None and ratio[index, j] <= worst[index][0]):
                    continue
                value = values[index, j]
                lower, upper = limit.bounds_at(ends.s[index:index + 1])
                bound = float(upper[0, j] if value >= 0 else lower[0, j])
                unit = limit.unit_of(j)
                worst[index] = (float(ratio[index, j]),
                                f"{label} = {speed:g} 1/s makes {limit.label(j) or 'the path'} move at {value:.4g} "
                                f"{unit} at s = {ends.s[index]:g}, beyond its {limit.quantity} limit {bound:g} {unit}",
                                dict(limit=limit.quantity, **_whose(limit, j), s_interval=(float(ends.s[index]),) * 2,
                                     s_worst=float(ends.s[index]), pose=ends.q[index].copy(),
                                     excess=float(abs(value) - abs(bound))))
    over = [index for index in (0, 1) if worst[index] is not None]
    if not over:
        return
    first = max(over, key=lambda index: worst[index][0])
    # only what these limits allow at that end: the job may still be infeasible elsewhere, for other reasons
    largest = " and ".join(f"{('start_speed', 'end_speed')[index]} up to "
                           f"{_rounded_down(speeds[index] / worst[index][0], 6)} 1/s" for index in over)
    largest = f"these limits allow {largest} at {'those ends' if len(over) == 2 else 'that end'}"
    also = "" if len(over) == 1 else f"; {worst[1 - first][1]}, too"
    raise Infeasible(f"{worst[first][1]}{also}; {largest}.", **worst[first][2])


def _whose(limit, j: int) -> dict:
    """The Infeasible fields naming what is limited: the joint (1-based), or the frame."""
    frame = getattr(limit, "frame", None)
    return {"frame": frame} if frame is not None else {"joint": j + 1}


def _resting_excesses(ends, acceleration, speeds, scale: float):
    """(end index, (speed over the allowed one, text, Infeasible fields)) for each end where a joint that rests
    there (q' = 0) would accelerate beyond its limit: q̈ = q'' ṡ², so the allowed speed is ṡ / √ratio."""
    if acceleration is None:
        return
    for label, index, speed in (("start_speed", 0, speeds[0]), ("end_speed", 1, speeds[1])):
        dq, ddq = ends.dq[index], ends.ddq[index]
        resting = np.abs(dq) <= 1e-12 * scale  # against the path's largest q' [rad]
        qdd = ddq * speed**2
        ratio = np.where(resting, acceleration.ratio(qdd), 0.0)
        j = int(np.argmax(ratio))
        if ratio[j] > 1.0:
            bound = acceleration.upper[j] if qdd[j] >= 0 else acceleration.lower[j]
            yield index, (float(np.sqrt(ratio[j])),
                          f"{label} = {speed:g} 1/s makes joint {j + 1}, which rests at s = {ends.s[index]:g} (q' = 0 "
                          f"there), accelerate at {qdd[j]:.4g} rad/s² (q'' ṡ²), beyond its acceleration limit "
                          f"{bound:g} rad/s²",
                          dict(limit="acceleration", joint=j + 1, s_interval=(float(ends.s[index]),) * 2,
                               s_worst=float(ends.s[index]), pose=ends.q[index].copy(),
                               excess=float(abs(qdd[j]) - abs(bound))))


def explain_infeasibility(rows: LinearRows, positions: np.ndarray, q_at_points: np.ndarray,
                          col_caps: np.ndarray, z_start: float, z_end: float, bounds: dict,
                          static_torque: np.ndarray | None = None, time_unit: TimeUnit = TimeUnit(),
                          rows_at=None, speed_scale: float = 1.0, z_floor: np.ndarray | None = None) -> Infeasible:
    """The Infeasible error naming the limit and joint (or frame) that must give, where, and by how much.

    ``positions`` (M,) and ``q_at_points`` (M, n) describe the rows' points; ``col_caps`` the variables' upper
    bounds; ``bounds`` the imposed limits (a row's ``quantity`` is its limit's place among them);
    ``static_torque`` (M, n) gravity plus Coulomb friction there (the torque at rest). The rows, bounds, speeds
    and torques are in the ``time_unit`` of the planner's problem; the error is in SI.
    ``rows_at(x)``: the rows linearised at the variables x, for jerk limits and viscous friction (``rows`` then
    leave them out): the raise is found again on the rows linearised at the diagnosis's own profile until it stops
    growing, and since those tangents are conservative, a raise found on them is one with which the job plans.
    ``positions`` are the user's path parameter s; ``speed_scale`` is ṡ per unit of the planned parameter's speed
    at a moving end (not 1 where the B-spline method plans on a stretched parameter, pathpacer.rest_points).
    ``z_floor`` (n_var,): lower bounds of the variables above zero (what a stall's diagnosis asks for).
    """
    R, n_var = rows.A.shape
    col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
    if z_floor is not None:
        col_lower = np.maximum(col_lower, z_floor)
    kinds = list(bounds.values())
    rows = _by_component(rows, kinds)
    # one stretch σ per limit and joint (not per row: an LP of a few more columns, not of thousands)
    pairs, labels = np.unique(np.stack([rows.quantity, rows.joint], axis=1), axis=0, return_inverse=True)
    first = _elastic(rows, labels.ravel(), col_lower, col_upper, n_var)
    if first is None:
        return Infeasible("no speed profile satisfies the limits, and the elastic diagnosis found no single "
                          "cause; check the boundary speeds and the torque limits against gravity.")
    sigmas, x = first
    needing = [(int(q), int(j)) for q, j in pairs[sigmas > 1e-9]]
    culprit = (int(pairs[np.argmax(sigmas)][0]), int(pairs[np.argmax(sigmas)][1]))
    found = _culprit_raise(rows, needing, culprit, col_lower, col_upper, n_var)
    if found is None:
        mine = (rows.quantity == culprit[0]) & (rows.joint == culprit[1])
        A = rows.A[mine] @ x
        found = (culprit, float(sigmas.max()), np.maximum(A - rows.upper[mine], rows.lower[mine] - A), x, [])
    for _ in range(MAX_RELINEARISATIONS if rows_at is not None else 0):
        tangent_rows = _by_component(rows_at(found[3]), kinds)
        again = _culprit_raise(tangent_rows, None, found[0], col_lower, col_upper, n_var, found[4])
        if again is None or again[1] <= found[1] * (1 + 1e-9) + 1e-12:
            break
        found, rows = again, tangent_rows
    (quantity, joint), sigma, stretch, _, others = found
    limit = kinds[quantity]
    name, unit = limit.quantity, limit.unit_of(joint)
    mine = np.flatnonzero((rows.quantity == quantity) & (rows.joint == joint))
    tight = mine[stretch >= sigma * (1 - 1e-6) - 1e-12] if sigma > 0 else mine[[int(np.argmax(stretch))]]
    worst = tight[0] if tight.size else mine[0]
    limit_value = float(rows.scale[worst])
    excess = time_unit.limit_in_si(limit, limit.raise_in_units(sigma, limit_value))
    s_worst = float(positions[rows.point[worst]])
    pose = q_at_points[rows.point[worst]].copy()
    where = positions[rows.point[tight]] if tight.size else np.array([s_worst])
    interval = (float(where.min()), float(where.max()))
    at_rest = ""
    if hasattr(limit, "static_ratio") and static_torque is not None:
        ratio = limit.static_ratio(static_torque[:, joint], joint)
        over = np.flatnonzero(ratio > 1.0)
        if over.size:
            static = (float(positions[over].min()), float(positions[over].max()))
            at_rest = (f"; at rest, gravity and friction alone need more than the limit for s in "
                       f"[{static[0]:.4f}, {static[1]:.4f}] (up to {100 * ratio.max():.1f} %), and moving "
                       f"through that stretch cannot make up all of it")
            # the stretch that binds is the static one, with the worst place (where motion adds to gravity) in it
            interval = (min(static[0], s_worst), max(static[1], s_worst))
            held = ratio[rows.point[worst]]
            if abs(held - (1.0 + sigma)) <= 1e-6 * held:  # the raise is the torque that holds the arm still there
                at_rest += (f"; at s = {s_worst:.4f} the raise is exactly what gravity and friction need to hold "
                            f"that pose ({100 * held:.1f} % of the limit), so no speed profile can lower it there")
    pose_text = np.array2string(pose, precision=3, separator=", ")
    boundary = _largest_boundary_speeds(rows, col_lower, col_upper, n_var, z_start, z_end, time_unit, speed_scale,
                                        rows_at)
    amount = (f"the limit must rise by {excess:.4g} {unit} ({100 * sigma:.3g} %)" if excess is not None
              else f"the rows must stretch by {100 * sigma:.3g} %")
    also = ""
    if others:
        listed = ", ".join(kinds[q].describe(j) for q, j in others[:4])
        also = f"; that alone is not enough: {listed}{' …' if len(others) > 4 else ''} must rise too"
    joint_kinds = next((limit.kinds for limit in kinds if getattr(limit, "kinds", None)), None)
    return Infeasible(f"no speed profile satisfies the {limit.limit_of(joint)} for s in "
                      f"[{interval[0]:.4f}, {interval[1]:.4f}]: {amount}, worst at s = {s_worst:.4f}, pose q = "
                      f"{pose_text} {units('position', joint_kinds)}{at_rest}{also}{boundary}; {limit.hint}.",
                      limit=name, **_whose(limit, joint),
                      s_interval=interval, s_worst=s_worst, pose=pose, excess=excess)


def explain_stall(rows: LinearRows, positions: np.ndarray, q_at_points: np.ndarray, col_caps: np.ndarray,
                  z_start, z_end, bounds: dict, columns: np.ndarray, floor: float, stretch: tuple[float, float],
                  refinements: int, intervals: int, static_torque: np.ndarray | None = None,
                  time_unit: TimeUnit = TimeUnit(), rows_at=None, speed_scale: float = 1.0,
                  remedy: str | Callable[[], str] = "plan it with method='socp' (the min-time SOCP), or on a finer "
                                                    "grid") -> PathpacerError:
    """Why the planned profile stops on s in ``stretch`` (z = 0 at both ends of an interval there, on a grid of
    ``intervals`` intervals, after ``refinements`` refinements there): the Infeasible that names the limit and
    joint that keep the variables ``columns`` below ``floor`` (in the time unit), or, if no limit does, a
    SolverFailed (saying ``remedy``, or what it returns: a caller may try its advice first): the stall is then
    the max-∫z objective's choice on that grid, not the limits'. Arguments as for ``explain_infeasibility``."""
    n_var = rows.A.shape[1]
    col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
    z_floor = np.zeros(n_var)
    z_floor[columns] = np.minimum(floor, col_upper[columns])
    where = f"s in [{stretch[0]:.4f}, {stretch[1]:.4f}]"
    grids = f" (also on a grid refined there {refinements} times, to {intervals} intervals)" if refinements else ""
    moving = solve_lp(LinearProgram(np.zeros(n_var), rows.A, rows.lower, rows.upper, np.maximum(col_lower, z_floor),
                                    col_upper, maximize=False))
    if moving.x is not None:
        return SolverFailed(f"the max-∫z profile stops on {where}{grids}, although the limits let the path move "
                            f"there: the max-∫z objective trades speed there for speed next to it on this grid; "
                            f"{remedy() if callable(remedy) else remedy}.")
    inner = explain_infeasibility(rows, positions, q_at_points, col_caps, z_start, z_end, bounds, static_torque,
                                  time_unit, rows_at, speed_scale, z_floor=z_floor)
    speed = np.sqrt(time_unit.z_per_s2(floor)) * speed_scale
    text = str(inner).replace("no speed profile satisfies", f"no speed profile that keeps ṡ ≥ {speed:.3g} 1/s there "
                              f"satisfies", 1)
    return Infeasible(f"the limits force the path speed to zero on {where}{grids}, so the motion cannot pass it: "
                      f"{text}", limit=inner.limit, joint=inner.joint, frame=inner.frame, s_interval=inner.s_interval,
                      s_worst=inner.s_worst, pose=inner.pose, excess=inner.excess)


def feasible_point(rows_at, x: np.ndarray, col_caps: np.ndarray, z_start, z_end) -> np.ndarray | None:
    """A point that keeps every row linearised at itself, found from ``x`` (whose linearised rows cannot all
    hold): each round minimises the rows' stretch (one slack per limit and joint) on the rows linearised at the
    last round's point. A point with no stretch keeps the rows of the round before, which lie within the true
    (convex) limits, so it keeps the true limits and the rows linearised at it. None if the stretch does not
    vanish within MAX_RELINEARISATIONS rounds (the caller then explains the infeasibility).

    The sequential scheme needs it where its first linearisation point, the optimum without jerk rows, lies
    so far from jerk-feasible that the tangents there cut off every profile the torque limits leave (a torque
    limit below gravity that motion must make up)."""
    col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
    for _ in range(MAX_RELINEARISATIONS):
        rows = rows_at(x)
        _, labels = np.unique(np.stack([rows.quantity, rows.joint], axis=1), axis=0, return_inverse=True)
        solved = _elastic(rows, labels.ravel(), col_lower, col_upper, x.size)
        if solved is None:
            return None
        sigmas, x = solved
        if sigmas.max(initial=0.0) <= 1e-9:
            return x
    return None


def _by_component(rows: LinearRows, kinds) -> LinearRows:
    """``rows`` with ``joint`` the component each row limits: a norm's rows (the sides of its polygon) all 0."""
    norm = np.array([limit.components == 1 for limit in kinds])
    if not norm.any():
        return rows
    return replace(rows, joint=np.where(norm[rows.quantity], 0, rows.joint))


MAX_RELINEARISATIONS = 4


def _culprit_raise(rows: LinearRows, needing, culprit, col_lower, col_upper, n_var, others=None):
    """(culprit, σ, stretch of its rows, x, others): one σ for all rows of the culprit (a (limit, joint) pair),
    every other row kept, minimised: the smallest raise of that one limit with which the rows hold. If no raise
    of it alone is enough, every (limit, joint) that needed a stretch in the first elastic solve (``needing``;
    or ``others`` of an earlier call) gets a σ of its own too, the one that must rise most becomes the culprit,
    and ``others`` are those that must rise with it. None if even that fails."""
    if others is not None:
        attempts = [[culprit] + others]
    else:
        attempts = [[culprit], [culprit] + sorted(set(needing) - {culprit})]
    for groups in attempts:
        labels = np.full(rows.count, -1)
        for g, (q, j) in enumerate(groups):
            labels[(rows.quantity == q) & (rows.joint == j)] = g
        solved = _elastic(rows, labels, col_lower, col_upper, n_var)
        if solved is None:
            continue
        sigmas, x = solved
        lead = int(np.argmax(sigmas))
        mine = labels == lead
        A = rows.A[mine] @ x
        stretch = np.maximum(A - rows.upper[mine], rows.lower[mine] - A)
        rest = [groups[g] for g in np.flatnonzero(sigmas > 1e-9) if g != lead]
        return groups[lead], float(sigmas[lead]), stretch, x, rest
    return None


def _elastic(rows: LinearRows, labels: np.ndarray, col_lower, col_upper, n_var):
    """Minimise Σ σ_g: rows with label g ≥ 0 may stretch by σ_g ≥ 0 (in units of their limit; rows sharing a
    label share one σ), rows labelled -1 hold. Returns (σ per label, x), or None if even that fails."""
    inf = np.inf
    hard_rows, soft = np.flatnonzero(labels < 0), np.flatnonzero(labels >= 0)
    n_slack = int(labels.max(initial=-1)) + 1
    A_soft = rows.A[soft]
    link = sp.csr_matrix((np.ones(soft.size), (np.arange(soft.size), labels[soft])), shape=(soft.size, n_slack))
    A = sp.vstack([sp.hstack([rows.A[hard_rows], sp.csr_matrix((hard_rows.size, n_slack))]),
                   sp.hstack([A_soft, -link]), sp.hstack([A_soft, link])]).tocsr()
    lower = np.concatenate([rows.lower[hard_rows], np.full(soft.size, -inf), rows.lower[soft]])
    upper = np.concatenate([rows.upper[hard_rows], rows.upper[soft], np.full(soft.size, inf)])
    lp = LinearProgram(np.concatenate([np.zeros(n_var), np.ones(n_slack)]), A, lower, upper,
                       np.concatenate([col_lower, np.zeros(n_slack)]), np.concatenate([col_upper, np.full(n_slack, inf)]),
                       maximize=False)
    outcome = solve_lp(lp)
    if outcome.x is None:
        return None
    return np.maximum(outcome.x[n_var:], 0.0), outcome.x[:n_var]


def _largest_boundary_speeds(rows: LinearRows, col_lower, col_upper, n_var, z_start, z_end,
                             unit: TimeUnit, speed_scale: float = 1.0, rows_at=None) -> str:
    """", the largest start_speed the limits allow is …" for each moving end, from an LP that maximises it.

    With ``rows_at`` (jerk limits, viscous friction: ``rows`` leave them out) the speed is the one found on rows
    linearised at the LP's own answer, again until it stops growing: those tangents are conservative, so the
    speed is one with which the job plans (on ``rows`` alone it was up to 30 % too high, measured on a Racer3 path
    with viscous friction). The figure is rounded down."""
    parts = []
    for label, index, value in (("start_speed", 0, z_start), ("end_speed", n_var - 1, z_end)):
        if value is None or np.ndim(value) or value <= 0:  # free, or held with its slope: no one speed to raise
            continue
        lower, upper = col_lower.copy(), col_upper.copy()
        lower[index], upper[index] = 0.0, np.inf
        c = np.zeros(n_var)
        c[index] = 1.0

        def largest(on: LinearRows):
            x = solve_lp(LinearProgram(c, on.A, on.lower, on.upper, lower, upper)).x
            return None if x is None else x[:n_var]

        x = largest(rows)
        if rows_at is not None and x is not None:
            best = None
            for _ in range(MAX_RELINEARISATIONS):
                x = largest(rows_at(x))
                if x is None or (best is not None and x[index] <= best[index] * (1 + 1e-9)):
                    break
                best = x
            x = best
        if x is not None:
            speed = speed_scale * np.sqrt(unit.z_per_s2(max(x[index], 0.0)))
            parts.append(f"the largest {label} the limits allow is {_rounded_down(speed)} 1/s")
    return ("; " + " and ".join(parts)) if parts else ""


def _rounded_down(value: float, digits: int = 4) -> str:
    """``value`` to ``digits`` significant digits, never above it (a largest allowed value, as printed)."""
    if value <= 0 or not np.isfinite(value):
        return f"{value:.{digits}g}"
    step = 10.0 ** (np.floor(np.log10(value)) - digits + 1)
    return f"{np.floor(value / step * (1 + 1e-12)) * step:.{digits}g}"
