"""Clarabel for the min-time SOCP baseline."""

from __future__ import annotations

import time

import clarabel
import numpy as np
import scipy.sparse as sp

from ..formulations.min_time_socp import ConicProgram
from .status import SolverOutcome, Status
from .whole import WholeProblem

_STATUS = {
    "Solved": Status.OPTIMAL,
    "AlmostSolved": Status.INACCURATE,
    "PrimalInfeasible": Status.INFEASIBLE,
    "AlmostPrimalInfeasible": Status.INFEASIBLE,
    "InsufficientProgress": Status.INACCURATE,  # Clarabel returns its best iterate; the dense check judges it
    "DualInfeasible": Status.SOLVER_ERROR,
    "MaxIterations": Status.LIMIT_REACHED,
    "MaxTime": Status.LIMIT_REACHED,
}

_CONES = {"zero": clarabel.ZeroConeT, "nonneg": clarabel.NonnegativeConeT, "soc": clarabel.SecondOrderConeT}


def solve_conic(problem: ConicProgram, time_limit_s: float = 60.0) -> SolverOutcome:
    """Interior point (Clarabel has no warm start)."""
    start = time.perf_counter()
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.time_limit = float(time_limit_s)
    n = problem.q.size
    P = sp.csc_matrix((n, n))
    cones = [_CONES[kind](size) for kind, size in problem.cones]
    solver = clarabel.DefaultSolver(P, problem.q, problem.A, problem.b, cones, settings)
    solution = solver.solve()
    name = str(solution.status).split(".")[-1]
    status = _STATUS.get(name, Status.SOLVER_ERROR)
    x = np.array(solution.x) if status.usable else None
    elapsed = time.perf_counter() - start
    return SolverOutcome(status, x, float(solution.obj_val) if x is not None else np.nan, elapsed,
                         "Clarabel", name, int(solution.iterations))


def engine(family, bounds, col_caps, z_start, z_end):
    """The min-time SOCP built whole at every step (no warm start to keep a model for)."""
    return WholeProblem(family, bounds, col_caps, z_start, z_end, solve_conic)
