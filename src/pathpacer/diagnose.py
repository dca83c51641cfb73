"""Why a plan is infeasible: which limit, which joint, where along the path, by how much.

1. An elastic copy of the LP lets every row stretch by a slack σ_r ≥ 0 (in units of that row's limit) and
   minimises Σ σ_r: the limit and joint that need the largest stretch are the culprit.
2. A second LP relaxes only the culprit's rows, all by one σ, and minimises it: σ · limit is the smallest
   raise of that joint's limit with which the job plans, and its tight rows are the worst place.
3. With a moving boundary, a third LP finds the largest boundary speed the limits allow.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .errors import Infeasible
from .formulations.max_speed_lp import LinearProgram, node_bounds
from .formulations.rows import LinearRows
from .kinds import Motion
from .path import JointPath
from .scaling import TimeUnit
from .solvers.highs import solve_lp


def check_boundary_speeds(path: JointPath, bounds: dict, start_speed: float, end_speed: float, robot=None):
    """Raise Infeasible if a boundary path speed alone drives a joint (or a frame point) over a speed limit."""
    caps = [limit for limit in bounds.values() if limit.caps_z]
    if not caps or (start_speed == 0 and end_speed == 0):
        return
    ends = path.evaluate(np.array([path.s_start, path.s_end]))
    z = np.array([start_speed, end_speed], dtype=float) ** 2
    motion = Motion.along(ends, z, np.zeros(2), np.zeros(2), robot)
    for limit in caps:
        values = limit.values(motion)
        ratio = limit.ratio(values, ends.s)
        for label, index, speed in (("start_speed", 0, start_speed), ("end_speed", 1, end_speed)):
            j = int(np.argmax(ratio[index]))
            if ratio[index, j] > 1.0:
                value = values[index, j]
                lower, upper = limit.bounds_at(ends.s[index:index + 1])
                bound = float(upper[0, j] if value >= 0 else lower[0, j])
                unit = limit.unit_of(j)
                raise Infeasible(f"{label} = {speed:g} 1/s makes {limit.label(j) or 'the path'} move at {value:.4g} "
                                 f"{unit} at s = {ends.s[index]:g}, beyond its {limit.quantity} limit {bound:g} "
                                 f"{unit}; the largest {label} the limits allow is {speed / ratio[index, j]:.6g} 1/s.",
                                 limit=limit.quantity, **_whose(limit, j), s_interval=(float(ends.s[index]),) * 2,
                                 s_worst=float(ends.s[index]), pose=ends.q[index].copy(),
                                 excess=float(abs(value) - abs(bound)))


def _whose(limit, j: int) -> dict:
    """The Infeasible fields naming what is limited: the joint (1-based), or the frame."""
    frame = getattr(limit, "frame", None)
    return {"frame": frame} if frame is not None else {"joint": j + 1}


def explain_infeasibility(rows: LinearRows, positions: np.ndarray, q_at_points: np.ndarray,
                          col_caps: np.ndarray, z_start: float, z_end: float, bounds: dict,
                          static_torque: np.ndarray | None = None, time_unit: TimeUnit = TimeUnit()) -> Infeasible:
    """The Infeasible error naming the limit and joint (or frame) that must give, where, and by how much.

    ``positions`` (M,) and ``q_at_points`` (M, n) describe the rows' points; ``col_caps`` the variables' upper
    bounds; ``bounds`` the imposed limits (a row's ``quantity`` is its limit's place among them);
    ``static_torque`` (M, n) gravity plus Coulomb friction there (the torque at rest). The rows, bounds, speeds
    and torques are in the ``time_unit`` of the planner's problem; the error is in SI.
    """
    R, n_var = rows.A.shape
    col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
    slack = _elastic(rows, np.ones(R, dtype=bool), np.arange(R), col_lower, col_upper, n_var)
    if slack is None:
        return Infeasible("no speed profile satisfies the limits, and the elastic diagnosis found no single "
                          "cause; check the boundary speeds and the torque limits against gravity.")
    culprit = int(np.argmax(slack))
    quantity, joint = int(rows.quantity[culprit]), int(rows.joint[culprit])
    limit = list(bounds.values())[quantity]
    mine = rows.quantity == quantity
    if limit.components > 1:  # one component's rows (a norm's are the sides of its polygon: all of them)
        mine &= rows.joint == joint
    else:
        joint = 0
    mine = np.flatnonzero(mine)
    name, unit = limit.quantity, limit.unit_of(joint)
    # one σ for all of the culprit's rows: the smallest raise of that one limit that makes the job plan
    relaxed = _elastic(rows, np.zeros(R, dtype=bool), mine, col_lower, col_upper, n_var, shared=True)
    sigma, stretch = relaxed if relaxed is not None else (float(slack[culprit]), slack[mine])
    tight = mine[stretch >= sigma * (1 - 1e-6) - 1e-12] if sigma > 0 else mine[[int(np.argmax(slack[mine]))]]
    worst = tight[0] if tight.size else culprit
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
            interval = (float(positions[over].min()), float(positions[over].max()))
            at_rest = (f"; at rest, gravity and friction alone need more than the limit for s in "
                       f"[{interval[0]:.4f}, {interval[1]:.4f}] (up to {100 * ratio.max():.1f} %), and moving "
                       f"through that stretch cannot make up all of it")
    pose_text = np.array2string(pose, precision=3, separator=", ")
    boundary = _largest_boundary_speeds(rows, col_lower, col_upper, n_var, z_start, z_end, time_unit)
    amount = (f"the limit must rise by {excess:.4g} {unit} ({100 * sigma:.3g} %)" if excess is not None
              else f"the rows must stretch by {100 * sigma:.3g} %")
    return Infeasible(f"no speed profile satisfies the {limit.limit_of(joint)} for s in "
                      f"[{interval[0]:.4f}, {interval[1]:.4f}]: {amount}, worst at s = {s_worst:.4f}, pose q = "
                      f"{pose_text} rad{at_rest}{boundary}; {limit.hint}.", limit=name, **_whose(limit, joint),
                      s_interval=interval, s_worst=s_worst, pose=pose, excess=excess)


def _elastic(rows: LinearRows, hard: np.ndarray, soft: np.ndarray, col_lower, col_upper, n_var,
             shared: bool = False):
    """Minimise the stretch of the ``soft`` rows (one σ each, or one ``shared`` σ) with the ``hard`` rows kept.

    Returns the per-row slack (R,), or (σ, stretch of each soft row) when shared; None if even that fails.
    """
    inf = np.inf
    hard_rows = np.flatnonzero(hard & ~np.isin(np.arange(rows.count), soft))
    A_soft = rows.A[soft]
    n_slack = 1 if shared else soft.size
    link = sp.csr_matrix((np.ones(soft.size), (np.arange(soft.size), np.zeros(soft.size, dtype=int) if shared
                                  else np.arange(soft.size))), shape=(soft.size, n_slack))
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
    z, slack = outcome.x[:n_var], outcome.x[n_var:]
    if not shared:
        return slack
    Az = A_soft @ z
    stretch = np.maximum(Az - rows.upper[soft], rows.lower[soft] - Az)
    return float(slack[0]), stretch


def _largest_boundary_speeds(rows: LinearRows, col_lower, col_upper, n_var, z_start, z_end,
                             unit: TimeUnit) -> str:
    """", the largest start_speed the limits allow is …" for each moving end, from an LP that maximises it."""
    parts = []
    for label, index, value in (("start_speed", 0, z_start), ("end_speed", n_var - 1, z_end)):
        if value <= 0:
            continue
        lower, upper = col_lower.copy(), col_upper.copy()
        lower[index], upper[index] = 0.0, np.inf
        c = np.zeros(n_var)
        c[index] = 1.0
        outcome = solve_lp(LinearProgram(c, rows.A, rows.lower, rows.upper, lower, upper))
        if outcome.x is not None:
            parts.append(f"the largest {label} the limits allow is {np.sqrt(unit.z_per_s2(max(outcome.x[index], 0.0))):.4g} 1/s")
    return ("; " + " and ".join(parts)) if parts else ""
