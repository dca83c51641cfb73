"""The small vocabulary every backend's outcome is mapped to."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from ..errors import SolverFailed


class Status(str, enum.Enum):
    OPTIMAL = "optimal"
    INACCURATE = "inaccurate"        # solved, but to reduced accuracy: usable, the dense check decides
    INFEASIBLE = "infeasible"
    LIMIT_REACHED = "limit_reached"  # iteration or time limit
    SOLVER_ERROR = "solver_error"

    @property
    def usable(self) -> bool:
        return self in (Status.OPTIMAL, Status.INACCURATE)


@dataclass(frozen=True)
class SolverOutcome:
    """What a backend returns: ``status``, the primal ``x``, ``objective``, ``solve_time_s`` and its own words."""

    status: Status
    x: np.ndarray | None
    objective: float
    solve_time_s: float
    backend: str
    message: str = ""
    iterations: int = 0

    def raise_for_status(self) -> "SolverOutcome":
        if not self.status.usable:
            raise SolverFailed(f"{self.backend} returned {self.status.value}: {self.message}")
        return self
