"""Why a plan is infeasible: which limit, which joint, where along the path, by how much.

An elastic copy of the LP lets every row stretch by a slack σ_r ≥ 0 (in units of that row's limit) and
minimises Σ σ_r: the rows that must stretch are the ones no speed profile can satisfy.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .errors import Infeasible
from .formulations.max_speed_lp import LinearProgram, node_bounds
from .formulations.rows import QUANTITY_NAMES, LinearRows
from .limits import UNITS, JointBounds
from .path import JointPath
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
                             limit="velocity", joint=j + 1, s_interval=(float(ends.s[index]),) * 2)


def explain_infeasibility(rows: LinearRows, positions: np.ndarray, q_at_points: np.ndarray,
                          col_caps: np.ndarray, z_start: float, z_end: float) -> Infeasible:
    """The Infeasible error naming the limit and joint that need the largest stretch, and where.

    ``positions`` (M,) and ``q_at_points`` (M, n) describe the rows' points; ``col_caps`` the variables' upper bounds.
    """
    R, n_var = rows.A.shape
    stretch = sp.diags(rows.scale)
    A = sp.vstack([sp.hstack([rows.A, -stretch]), sp.hstack([rows.A, stretch])]).tocsr()
    inf = np.inf
    row_lower = np.concatenate([np.full(R, -inf), rows.lower])
    row_upper = np.concatenate([rows.upper, np.full(R, inf)])
    col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
    lp = LinearProgram(np.concatenate([np.zeros(n_var), np.ones(R)]), A, row_lower, row_upper,
                       np.concatenate([col_lower, np.zeros(R)]), np.concatenate([col_upper, np.full(R, inf)]),
                       maximize=False)
    outcome = solve_lp(lp)
    if outcome.x is None:
        return Infeasible("no speed profile satisfies the limits, and the elastic diagnosis found no single "
                          f"cause ({outcome.backend}: {outcome.message}).")
    slack = outcome.x[n_var:]
    culprit = int(np.argmax(slack))
    stretched = slack > 1e-7
    same = stretched & (rows.quantity == rows.quantity[culprit]) & (rows.joint == rows.joint[culprit])
    where = positions[rows.point[same]]
    name = QUANTITY_NAMES[rows.quantity[culprit]]
    joint = int(rows.joint[culprit])
    amount = slack[culprit] * rows.scale[culprit]
    s_worst = positions[rows.point[culprit]]
    pose = np.array2string(q_at_points[rows.point[culprit]], precision=3, separator=", ")
    unit = UNITS[name]
    hint = {"torque": "raise the torque limit, slow the boundary speeds, or change the path away from this "
                      "pose (gravity or the boundary speed alone may exceed the joint's torque there)",
            "acceleration": "raise the acceleration limit or lower the boundary speeds",
            "velocity": "raise the velocity limit or lower the boundary speeds",
            "jerk": "raise the jerk limit or lower the boundary speeds"}[name]
    return Infeasible(f"no speed profile satisfies the {name} limit of joint {joint + 1} for s in "
                      f"[{where.min():.4f}, {where.max():.4f}]: it must be exceeded by at least {amount:.4g} {unit} "
                      f"({100 * slack[culprit]:.3g} % of the limit) at s = {s_worst:.4f}, pose q = {pose} rad; "
                      f"{hint}.", limit=name, joint=joint + 1, s_interval=(float(where.min()), float(where.max())))
