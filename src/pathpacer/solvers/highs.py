"""HiGHS (through highspy) for the LPs."""

from __future__ import annotations

import os
import sys
import time

import highspy
import numpy as np
import scipy.sparse as sp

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
# a run that ended without an answer: the dual simplex lost its way (seen: "Unknown" on infeasible B-spline LPs,
# a torque limit below gravity or boundary speeds the acceleration limits cannot meet, from a warm or the slack
# basis, and on elastic LPs of the diagnosis far from feasible, after 4-25 s; the interior-point method found
# each infeasible in 0.1-1.5 s)
_NO_ANSWER = (highspy.HighsModelStatus.kUnknown, highspy.HighsModelStatus.kNotset,
              highspy.HighsModelStatus.kSolveError, highspy.HighsModelStatus.kPostsolveError)
# a diagnosis LP that the dual simplex has not solved by then is one it struggles with: it answers those it
# can in 0.02-0.3 s (measured on the elastic LPs of infeasible B-spline plans, 10 000-25 000 rows)
FIRST_TRY_S = 3.0
# a solve of the live model that the simplex has not finished by then is one it cycles on: the interior point
# solves it (measured: a B-spline step of a 3e-5 rad xArm7 motion at ṡ ≈ 1e4 1/s, 70 000 rows, coefficients up
# to 1.7e6: dual and primal simplex past 60 s, the interior point without crossover 0.17 s); a whole linear
# plan on 4000 intervals takes about a second
LIVE_FIRST_TRY_S = 10.0


def solve_lp(lp: LinearProgram, time_limit_s: float = 60.0) -> SolverOutcome:
    """Solve the whole LP with the dual simplex; HiGHS's own infinity stands for unbounded sides."""
    start = time.perf_counter()
    highs = _new_highs(min(time_limit_s, FIRST_TRY_S))
    highs.passModel(_model(lp))
    highs.run()
    return _outcome(_answered(highs, time_limit_s, highs.getModelStatus() == highspy.HighsModelStatus.kTimeLimit
                              and time_limit_s > FIRST_TRY_S), start)


def _answered(highs, time_limit_s, stuck: bool = False):
    """``highs`` after its run, or, if that run ended without an answer (or ``stuck``), a fresh HiGHS that
    solved the same model by interior point (the simplex options of ``_new_highs`` are tuned for speed on
    feasible LPs; with presolve on, the dual simplex still ended in "Unknown" on some), without crossover to
    a vertex (which took 20 s on one of them, and ended in "Unknown" too)."""
    if not stuck and highs.getModelStatus() not in _NO_ANSWER:
        return highs
    fresh = _new_highs(time_limit_s)
    fresh.setOptionValue("presolve", "on")
    fresh.setOptionValue("solver", "ipm")
    fresh.setOptionValue("run_crossover", "off")
    fresh.passModel(highs.getLp())
    fresh.run()
    if fresh.getModelStatus() not in _NO_ANSWER:
        return fresh
    # the interior point can end in "Unknown" too, without crossover (measured: an infeasible B-spline LP of a
    # 1e-5 rad Z1 motion, rows with coefficients from 1e-13 to 6e4): HiGHS's own choice, presolved, answers it
    # (in 0.1 s there; on others it ran into the time limit, so it gets a few seconds)
    last = _new_highs(min(time_limit_s, 3 * FIRST_TRY_S))
    last.setOptionValue("presolve", "on")
    last.setOptionValue("simplex_dual_edge_weight_strategy", -1)
    last.passModel(highs.getLp())
    last.run()
    return last


def _outcome(highs, start: float) -> SolverOutcome:
    model_status = highs.getModelStatus()
    status = _STATUS.get(model_status, Status.SOLVER_ERROR)
    x = np.array(highs.getSolution().col_value) if status.usable else None
    info = highs.getInfo()
    return SolverOutcome(status, x, float(info.objective_function_value) if x is not None else np.nan,
                         time.perf_counter() - start, "HiGHS", highs.modelStatusToString(model_status),
                         max(int(info.simplex_iteration_count), 0))


def _new_highs(time_limit_s):
    highs = highspy.Highs()
    highs.setOptionValue("output_flag", False)
    highs.setOptionValue("time_limit", float(time_limit_s))
    # measured on these banded LPs (benchmarks/plan_speed.py): presolve removes almost nothing and costs
    # a third of the time; Devex pricing halves the dual simplex time against the default at N = 1000
    highs.setOptionValue("presolve", "off")
    highs.setOptionValue("threads", 1)  # far too small for the parallel simplex: leave the core to Pinocchio
    highs.setOptionValue("simplex_dual_edge_weight_strategy", 1)
    return highs


def _finite(values):
    return np.clip(np.asarray(values, dtype=float), -highspy.kHighsInf, highspy.kHighsInf)


def _model(lp: LinearProgram):
    A = sp.csr_matrix(lp.A)  # rows are what these problems are built from: pass them as they are
    model = highspy.HighsLp()
    model.num_col_ = lp.c.size
    model.num_row_ = A.shape[0]
    model.col_cost_ = np.asarray(lp.c, dtype=float)
    model.col_lower_ = _finite(lp.col_lower)
    model.col_upper_ = _finite(lp.col_upper)
    model.row_lower_ = _finite(lp.row_lower)
    model.row_upper_ = _finite(lp.row_upper)
    model.sense_ = highspy.ObjSense.kMaximize if lp.maximize else highspy.ObjSense.kMinimize
    model.a_matrix_.format_ = highspy.MatrixFormat.kRowwise
    model.a_matrix_.start_ = A.indptr.astype(np.int32)
    model.a_matrix_.index_ = A.indices.astype(np.int32)
    model.a_matrix_.value_ = A.data.astype(float)
    return model


class LiveLp:
    """One HiGHS model kept through a whole plan, for row generation: rows come in as they are found violated
    and stay; rows whose coefficients move with the linearisation (jerk tangents) are replaced by new rows that
    take over their basis status, and the old ones leave. Every solve starts from the last basis, so that a
    step whose active rows only moved a little takes a few simplex iterations, often none.

    maximise (or minimise) c·x, col_lower ≤ x ≤ col_upper, and the rows added so far.
    """

    def __init__(self, c, col_lower, col_upper, maximize: bool = True, time_limit_s: float = 60.0):
        self._highs = _new_highs(time_limit_s)
        self._time_limit_s = time_limit_s
        n = int(np.size(c))
        self._highs.addVars(n, _finite(col_lower), _finite(col_upper))
        self._highs.changeColsCost(n, np.arange(n, dtype=np.int32), np.asarray(c, dtype=float))
        self._highs.changeObjectiveSense(highspy.ObjSense.kMaximize if maximize else highspy.ObjSense.kMinimize)
        self.n_rows = 0
        self.unbounded = False  # the last solve found the rows held so far too few to bound the objective
        self.changed = True     # rows were added or replaced since the last solve

    def add_rows(self, entries, lower, upper) -> np.ndarray:
        """Append the rows lower ≤ A x ≤ upper, A given compressed by rows: ``entries`` = (row starts (R+1,),
        column indices, values). Returns the new rows' indices in the model."""
        starts, indices, values = entries
        count = starts.size - 1
        if count == 0:
            return np.empty(0, dtype=int)
        self._highs.addRows(count, _finite(lower), _finite(upper), indices.size, starts[:-1].astype(np.int32),
                            indices.astype(np.int32), np.asarray(values, dtype=float))
        first, self.n_rows = self.n_rows, self.n_rows + count
        self.changed = True
        return np.arange(first, self.n_rows)

    def replace_rows(self, old: np.ndarray, entries, lower, upper) -> tuple[np.ndarray, np.ndarray]:
        """New rows in place of ``old`` (one each, in order), each taking over its basis status; the old rows
        leave the model. Returns the new rows' indices and, for every row index before the call, its index
        after it (-1 for the rows that left)."""
        old = np.asarray(old, dtype=int)
        new = self.add_rows(entries, lower, upper)
        renumber = np.arange(self.n_rows)
        if old.size == 0:
            return new, renumber
        basis = self._highs.getBasis()
        if basis.valid:
            status = list(basis.row_status)
            for o, r in zip(old.tolist(), new.tolist()):
                status[r], status[o] = status[o], highspy.HighsBasisStatus.kBasic
            basis.row_status = status
            self._highs.setBasis(basis)
        gone = np.sort(old)
        # basic rows leave without disturbing the basis of the others
        self._highs.deleteRows(gone.size, gone.astype(np.int32))
        renumber = renumber - np.searchsorted(gone, renumber)
        renumber[gone] = -1
        self.n_rows -= gone.size
        return renumber[new], renumber

    def start_from(self, columns: np.ndarray, rows: np.ndarray, at_upper: np.ndarray) -> None:
        """A guessed start basis: ``columns`` basic, each paired with one of ``rows`` made active (nonbasic, at
        its upper bound where ``at_upper``, else at its lower). The simplex repairs a wrong guess; a good one
        saves most of its iterations."""
        basis = self._highs.getBasis()
        if basis.valid:
            column_status, row_status = list(basis.col_status), list(basis.row_status)
        else:  # nothing solved yet: the slack basis, every variable at its lower bound (all are bounded below)
            column_status = [highspy.HighsBasisStatus.kLower] * self._highs.getNumCol()
            row_status = [highspy.HighsBasisStatus.kBasic] * self.n_rows
        for c, r, up in zip(columns.tolist(), rows.tolist(), at_upper.tolist()):
            column_status[c] = highspy.HighsBasisStatus.kBasic
            row_status[r] = highspy.HighsBasisStatus.kUpper if up else highspy.HighsBasisStatus.kLower
        basis.col_status, basis.row_status = column_status, row_status
        self._highs.setBasis(basis)

    def forget_start(self) -> None:
        """Back to the slack basis (after a start the simplex could not use), with the solver's state cleared:
        after an "Unknown" end HiGHS may keep it and end the next run at once ("Not Set")."""
        self._highs.clearSolver()
        self._highs.setBasis()
        self.changed = True

    def solve(self, primal: bool = False) -> SolverOutcome:
        """Solve from the last basis, by dual simplex (or primal, a fallback where the dual one ends without an
        answer)."""
        start = time.perf_counter()
        self.changed = False
        if primal:
            self._highs.setOptionValue("simplex_strategy", 4)
        first_try = min(self._time_limit_s, LIVE_FIRST_TRY_S)
        self._highs.setOptionValue("time_limit", first_try)
        self._highs.run()
        self._highs.setOptionValue("time_limit", float(self._time_limit_s))
        if primal:
            self._highs.setOptionValue("simplex_strategy", 1)
        stuck = (self._highs.getModelStatus() == highspy.HighsModelStatus.kTimeLimit
                 and self._time_limit_s > first_try)
        solved = _answered(self._highs, self._time_limit_s, stuck)
        if solved is not self._highs:
            self._highs.clearSolver()  # the live model goes on from the slack basis
            self._highs.setBasis()
        self.unbounded = solved.getModelStatus() in (highspy.HighsModelStatus.kUnbounded,
                                                     highspy.HighsModelStatus.kUnboundedOrInfeasible)
        return _outcome(solved, start)


def engine(family, bounds, col_caps, z_start, z_end):
    """Row generation in one live model (row_generation.py), for the max-speed LP of either family: for
    piecewise-linear z (about 25 rows per variable), against the whole LP held, faster at N = 1000 and with
    viscous friction, about even at N = 100, slower on a chain of rows (benchmarks/row_generation_ablation.py);
    a repair round adds to a warm model."""
    from ..row_generation import RowGeneration  # it builds on LiveLp above: imported here, not at the top
    return RowGeneration(family, bounds, col_caps, z_start, z_end)
