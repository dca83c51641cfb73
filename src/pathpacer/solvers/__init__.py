"""Solver backends behind one status vocabulary; each module turns a built problem into a SolverOutcome."""

from .status import SolverOutcome, Status

__all__ = ["SolverOutcome", "Status"]
