"""Why a plan is infeasible: which limit, which joint, where along the path, by how much.

1. An elastic copy of the LP lets the rows of every limit and joint stretch by a slack σ ≥ 0 (in units of that
   limit) and minimises Σ σ: the limit and joint that need the largest stretch are the culprit.
2. A second LP relaxes only the culprit's rows, all by one σ, and minimises it: σ · limit is the smallest
   raise of that joint's limit with which the job plans, and its tight rows are the worst place.
3. With a moving boundary, a third LP finds the largest boundary speed the limits allow.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .errors import Infeasible
from .formulations.max_speed_lp import LinearProgram, node_bounds
from .formulations.rows import QUANTITY_NAMES, LinearRows
from .limits import UNITS, JointBounds
from .path import JointPath
from .scaling import TimeUnit
from .solvers.highs import solve_lp


def check_boundary_speeds(path: JointPath, bounds: dict[str, JointBounds], start_speed: float, end_speed: float):
    """Raise Infeasible if a boundary path speed alone drives a joint over its velocity limit."""
    velocity = bounds.get("velocity")
    if velocity is None:
        return
    ends = path.evaluate(np.array([path.s_start, path.s_end]))
    for label, index, speed in (("start_speed", 0, start_speed), ("end_speed", 1, end_speed)):
        qd = ends.dq[index] * speed
        ratio = velocity.ratio(qd)
        j = int(np.argmax(ratio))
        if ratio[j] > 1.0:
            largest = speed / ratio.max()
            bound = velocity.upper[j] if qd[j] >= 0 else velocity.lower[j]
            raise Infeasible(f"{label} = {speed:g} 1/s makes joint {j + 1} move at {qd[j]:.4g} rad/s at "
                             f"s = {ends.s[index]:g}, beyond its velocity limit {bound:g} rad/s; the largest "
                             f"{label} the limits allow is {largest:.6g} 1/s.",
                             limit="velocity", joint=j + 1, s_interval=(float(ends.s[index]),) * 2,
                             s_worst=float(ends.s[index]), pose=ends.q[index].copy(),
                             excess=float(abs(qd[j]) - abs(bound)))


def explain_infeasibility(rows: LinearRows, positions: np.ndarray, q_at_points: np.ndarray,
                          col_caps: np.ndarray, z_start: float, z_end: float,
                          static_torque: np.ndarray | None = None,
                          torque: JointBounds | None = None, time_unit: TimeUnit = TimeUnit(),
                          rows_at=None, speed_scale: float = 1.0) -> Infeasible:
    """The Infeasible error naming the limit and joint that must give, where, and by how much.

    ``positions`` (M,) and ``q_at_points`` (M, n) describe the rows' points; ``col_caps`` the variables' upper
    bounds; ``static_torque`` (M, n) gravity plus Coulomb friction there (the torque at rest). The rows, bounds,
    speeds and torques are in the ``time_unit`` of the planner's problem; the error is in SI.
    ``rows_at(x)``: the rows linearised at the variables x, for jerk limits and viscous friction (``rows`` then
    leave them out): the raise is found again on the rows linearised at the diagnosis's own profile until it stops
    growing, and since those tangents are conservative, a raise found on them is one with which the job plans.
    ``positions`` are the user's path parameter s; ``speed_scale`` is ṡ per unit of the planned parameter's speed
    at a moving end (not 1 where the B-spline method plans on a stretched parameter, pathpacer.rest_points).
    """
    R, n_var = rows.A.shape
    col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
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
        tangent_rows = rows_at(found[3])
        again = _culprit_raise(tangent_rows, None, found[0], col_lower, col_upper, n_var, found[4])
        if again is None or again[1] <= found[1] * (1 + 1e-9) + 1e-12:
            break
        found, rows = again, tangent_rows
    (quantity, joint), sigma, stretch, _, others = found
    name, unit = QUANTITY_NAMES[quantity], UNITS[QUANTITY_NAMES[quantity]]
    mine = np.flatnonzero((rows.quantity == quantity) & (rows.joint == joint))
    tight = mine[stretch >= sigma * (1 - 1e-6) - 1e-12] if sigma > 0 else mine[[int(np.argmax(stretch))]]
    worst = tight[0] if tight.size else mine[0]
    limit_value = float(rows.scale[worst])
    excess = time_unit.limit_in_si(name, _raise_in_units(name, sigma, limit_value)) if name != "jerk" else None
    s_worst = float(positions[rows.point[worst]])
    pose = q_at_points[rows.point[worst]].copy()
    where = positions[rows.point[tight]] if tight.size else np.array([s_worst])
    interval = (float(where.min()), float(where.max()))
    at_rest = ""
    if name == "torque" and static_torque is not None and torque is not None:
        ratio = _static_ratio(static_torque[:, joint], torque, joint)
        over = np.flatnonzero(ratio > 1.0)
        if over.size:
            interval = (float(positions[over].min()), float(positions[over].max()))
            at_rest = (f"; at rest, gravity and friction alone need more than the limit for s in "
                       f"[{interval[0]:.4f}, {interval[1]:.4f}] (up to {100 * ratio.max():.1f} %), and moving "
                       f"through that stretch cannot make up all of it")
    pose_text = np.array2string(pose, precision=3, separator=", ")
    hint = {"torque": "raise the torque limit, slow the boundary speeds, or move the path away from this pose",
            "acceleration": "raise the acceleration limit or lower the boundary speeds",
            "velocity": "raise the velocity limit or lower the boundary speeds",
            "jerk": "raise the jerk limit or lower the boundary speeds"}[name]
    boundary = _largest_boundary_speeds(rows, col_lower, col_upper, n_var, z_start, z_end, time_unit, speed_scale)
    amount = (f"the limit must rise by {excess:.4g} {unit} ({100 * sigma:.3g} %)" if excess is not None
              else f"the rows must stretch by {100 * sigma:.3g} %")
    also = ""
    if others:
        listed = ", ".join(f"{QUANTITY_NAMES[q]} of joint {j + 1}" for q, j in others[:4])
        also = f"; that alone is not enough: {listed}{' …' if len(others) > 4 else ''} must rise too"
    return Infeasible(f"no speed profile satisfies the {name} limit of joint {joint + 1} for s in "
                      f"[{interval[0]:.4f}, {interval[1]:.4f}]: {amount}, worst at s = {s_worst:.4f}, pose q = "
                      f"{pose_text} rad{at_rest}{also}{boundary}; {hint}.", limit=name, joint=joint + 1,
                      s_interval=interval, s_worst=s_worst, pose=pose, excess=excess)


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


def _static_ratio(static, torque: JointBounds, joint: int) -> np.ndarray:
    return np.where(static >= 0, static / torque.upper[joint], static / torque.lower[joint])


def _raise_in_units(name: str, sigma: float, limit_value: float) -> float | None:
    """The raise of the limit itself from a row stretch σ (rows are in the limit's unit, velocity rows in its square)."""
    if name == "velocity":
        return float(np.sqrt(limit_value) * (np.sqrt(1.0 + sigma) - 1.0))
    if name == "jerk":
        return None  # jerk rows are linearised and scaled by the reference speed: no plain unit
    return float(sigma * limit_value)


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
                             unit: TimeUnit, speed_scale: float = 1.0) -> str:
    """", the largest start_speed the limits allow is …" for each moving end, from an LP that maximises it."""
    parts = []
    for label, index, value in (("start_speed", 0, z_start), ("end_speed", n_var - 1, z_end)):
        if value is None or np.ndim(value) or value <= 0:  # free, or held with its slope: no one speed to raise
            continue
        lower, upper = col_lower.copy(), col_upper.copy()
        lower[index], upper[index] = 0.0, np.inf
        c = np.zeros(n_var)
        c[index] = 1.0
        outcome = solve_lp(LinearProgram(c, rows.A, rows.lower, rows.upper, lower, upper))
        if outcome.x is not None:
            largest = speed_scale * np.sqrt(unit.z_per_s2(max(outcome.x[index], 0.0)))
            parts.append(f"the largest {label} the limits allow is {largest:.4g} 1/s")
    return ("; " + " and ".join(parts)) if parts else ""
