"""Joint paths through waypoints that do not overshoot them: a shape-preserving C³ interpolant.

Per joint, a degree-7 Hermite piece joins each pair of waypoints, with q, q', q'', q''' given at both ends
(so q''' is continuous: the jerk of a smooth speed profile stays continuous). Where a joint moves on through
a waypoint, q' there is the weighted harmonic mean of the neighbouring secant slopes (as in PCHIP), at most
1.8 times the smaller of them, and q'' = 0; where it turns back (or stands still on either side), q' = 0 and
q'' points back with 2 × secant / spacing² (the smaller of the two sides). With those end values every piece
is monotone (checked for end slopes up to 1.8 × the secant and turning curvatures up to 8 × secant / spacing²),
so a joint never passes beyond the waypoints on either side: no new extremes, no new range violations.
At the path's ends q' is the secant slope of the first and last pieces.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import BPoly

MAX_SLOPE = 1.8        # end slope of a monotone piece, in units of its secant slope
TURN_CURVATURE = 2.0   # q'' where a joint turns back, in units of secant / spacing²


def monotone_c3(s: np.ndarray, Q: np.ndarray) -> BPoly:
    """The shape-preserving C³ spline through ``Q`` (m, n) at parameters ``s`` (m,), as a BPoly of degree 7."""
    h = np.diff(s)[:, None]                       # (m-1, 1)
    delta = np.diff(Q, axis=0) / h                # secant slopes (m-1, n)
    m, n = Q.shape
    slope = np.zeros((m, n))
    curvature = np.zeros((m, n))
    slope[0], slope[-1] = delta[0], delta[-1]
    if m > 2:
        left, right = delta[:-1], delta[1:]
        h_left, h_right = h[:-1], h[1:]
        onward = left * right > 0
        w1, w2 = 2 * h_right + h_left, h_right + 2 * h_left
        with np.errstate(divide="ignore", invalid="ignore"):
            mean = np.where(onward, (w1 + w2) / (w1 / left + w2 / right), 0.0)
        smaller = np.minimum(np.abs(left), np.abs(right))
        slope[1:-1] = np.sign(mean) * np.minimum(np.abs(mean), MAX_SLOPE * smaller)
        # turning back: curvature against the direction it came from (both sides' sizes, the smaller one)
        size = TURN_CURVATURE * np.minimum(np.abs(left) / h_left, np.abs(right) / h_right)
        curvature[1:-1] = np.where(onward, 0.0, -np.sign(left - right) * size)
    pieces = np.zeros((8, m - 1, n))
    for j in range(n):
        data = [[Q[k, j], slope[k, j], curvature[k, j], 0.0] for k in range(m)]
        pieces[:, :, j] = BPoly.from_derivatives(s, data).c
    return BPoly(pieces, s)
