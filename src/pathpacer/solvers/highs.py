"""HiGHS (through highspy) for the LPs."""

from __future__ import annotations

import os
import sys
import time

import highspy
import numpy as np

from ..formulations.max_speed_lp import LinearProgram
from .status import SolverOutcome, Status

def _silence_banner() -> None:
    """HiGHS prints a banner on file descriptor 1 when a process makes its first Highs object, before any
    option can stop it; make that first object here, with descriptor 1 pointed at /dev/null."""
    try:
        sys.stdout.flush()
        saved = os.dup(1)
    except (OSError, ValueError):
        return
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)


_silence_banner()

_STATUS = {
    highspy.HighsModelStatus.kOptimal: Status.OPTIMAL,
    highspy.HighsModelStatus.kInfeasible: Status.INFEASIBLE,
    highspy.HighsModelStatus.kUnboundedOrInfeasible: Status.INFEASIBLE,
    highspy.HighsModelStatus.kIterationLimit: Status.LIMIT_REACHED,
    highspy.HighsModelStatus.kTimeLimit: Status.LIMIT_REACHED,
}


def solve_lp(lp: LinearProgram, time_limit_s: float = 60.0, warm_start=None) -> SolverOutcome:
    """Solve with the dual simplex; HiGHS's own infinity stands for unbounded sides.

    ``warm_start``: the ``warm_start`` of an earlier outcome on a problem of the same shape (an SCP step):
    its simplex basis starts this solve.
    """
    start = time.perf_counter()
    highs = highspy.Highs()
    highs.setOptionValue("output_flag", False)
    highs.setOptionValue("time_limit", float(time_limit_s))
    # measured on these banded LPs (benchmarks/plan_speed.py): presolve removes almost nothing and costs
    # a third of the time; Devex pricing halves the dual simplex time against the default at N = 1000
    highs.setOptionValue("presolve", "off")
    highs.setOptionValue("simplex_dual_edge_weight_strategy", 1)
    inf = highspy.kHighsInf
    model = highspy.HighsLp()
    n_col = lp.c.size
    A = lp.A.tocsc()
    model.num_col_ = n_col
    model.num_row_ = A.shape[0]
    model.col_cost_ = np.asarray(lp.c, dtype=float)
    model.col_lower_ = np.clip(lp.col_lower, -inf, inf)
    model.col_upper_ = np.clip(lp.col_upper, -inf, inf)
    model.row_lower_ = np.clip(lp.row_lower, -inf, inf)
    model.row_upper_ = np.clip(lp.row_upper, -inf, inf)
    model.sense_ = highspy.ObjSense.kMaximize if lp.maximize else highspy.ObjSense.kMinimize
    model.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    model.a_matrix_.start_ = A.indptr.astype(np.int32)
    model.a_matrix_.index_ = A.indices.astype(np.int32)
    model.a_matrix_.value_ = A.data.astype(float)
    highs.passModel(model)
    if warm_start is not None:
        highs.setBasis(warm_start)
    highs.run()
    model_status = highs.getModelStatus()
    status = _STATUS.get(model_status, Status.SOLVER_ERROR)
    x = np.array(highs.getSolution().col_value) if status.usable else None
    info = highs.getInfo()
    elapsed = time.perf_counter() - start
    return SolverOutcome(status, x, float(info.objective_function_value) if x is not None else np.nan,
                         elapsed, "HiGHS", highs.modelStatusToString(model_status),
                         int(info.simplex_iteration_count), highs.getBasis() if x is not None else None)
