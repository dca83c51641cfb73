"""Typed exceptions, all under one root so that callers can catch pathpacer's own failures."""

from __future__ import annotations


class PathpacerError(Exception):
    """Root of every error pathpacer raises on purpose."""


class InvalidInput(PathpacerError, ValueError):
    """An argument is malformed: wrong shape, not finite, out of range. The message says which and how to fix it."""


class SolverNotFound(InvalidInput):
    """The solver backend asked for is not installed (or not known); the message names the install command."""


class Infeasible(PathpacerError):
    """No speed profile satisfies the limits along the path.

    ``limit`` (e.g. ``"torque"``, ``"linear speed"``), ``joint`` (1-based) or ``frame`` (a frame limit's frame
    name) and ``s_interval`` (s_from, s_to) say where, when they are known; ``s_worst`` and ``pose`` (q there [rad]) the worst place; ``excess`` the smallest
    raise of that joint's limit, in the limit's unit, with which the job would plan.
    """

    def __init__(self, message: str, *, limit: str | None = None, joint: int | None = None,
                 s_interval: tuple[float, float] | None = None, s_worst: float | None = None,
                 pose=None, excess: float | None = None, frame: str | None = None):
        super().__init__(message)
        self.limit = limit
        self.joint = joint
        self.frame = frame
        self.s_interval = s_interval
        self.s_worst = s_worst
        self.pose = pose
        self.excess = excess


class SolverFailed(PathpacerError):
    """The numerical backend returned no usable answer (error, iteration or time limit)."""


class TimeBudgetExceeded(SolverFailed):
    """Planning stopped because it ran past the wall-clock budget it was given (``plan(time_limit_s=...)``).

    ``time_limit_s`` the budget [s], ``elapsed_s`` the time spent when it stopped [s], ``step`` what it was about
    to do then."""

    def __init__(self, message: str, *, time_limit_s: float | None = None, elapsed_s: float | None = None,
                 step: str | None = None):
        super().__init__(message)
        self.time_limit_s = time_limit_s
        self.elapsed_s = elapsed_s
        self.step = step


class VerificationFailed(PathpacerError):
    """The dense check found a limit exceeded beyond tolerance and no repair was allowed or possible.

    ``report`` is the failing verification report; ``result`` the unverified plan, for diagnosis only.
    """

    def __init__(self, message: str, *, report=None, result=None):
        super().__init__(message)
        self.report = report
        self.result = result


class MissingDependency(PathpacerError, ImportError):
    """An optional package that a feature needs is not installed; the message names the install command."""
