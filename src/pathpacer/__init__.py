"""pathpacer: time-optimal, limit-respecting, densely verified trajectories along a given robot path."""

from . import paths, profiles, robots
from . import solvers
from .batch import JobRecord, plan_many
from .errors import (Infeasible, InvalidInput, PathpacerError, SolverFailed, SolverNotFound, TimeBudgetExceeded,
                     VerificationFailed)
from .frame_limits import FrameLimits
from .job import Job
from .limits import Limits
from .path import JointPath
from .planner import PlanResult, plan
from .robot import Robot
from .trajectory import SampledTrajectory, Trajectory
from .verify import VerificationReport, verify

__version__ = "0.1.0"

__all__ = ["plan", "plan_many", "JobRecord", "Job", "PlanResult", "JointPath", "Limits", "FrameLimits", "Robot", "robots",
           "paths", "profiles", "Trajectory",
           "SampledTrajectory", "VerificationReport", "verify", "PathpacerError", "InvalidInput", "Infeasible",
           "SolverFailed", "SolverNotFound", "TimeBudgetExceeded", "VerificationFailed", "solvers"]
