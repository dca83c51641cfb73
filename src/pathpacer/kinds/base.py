"""What every limit kind shares, and what it is given: the path at points (rows), a motion (checks).

A limit kind is one class in one module of this package; an instance is one imposed limit (the velocity
limit of every joint, the linear speed of one frame point, …), a value in the ``dict`` of limits that the
planner, the dense check, the diagnosis, the plots and ``pathpacer check`` iterate over. It holds
- ``name`` (its key in that dict, unique), ``quantity`` (what it limits, for messages), ``label(j)`` and
  ``unit_of(j)`` of its components j (joints, axes, or one norm);
- ``bounds_at(s)``: its (lower, upper) bounds (M, c) at path parameters s; ``ratio(values, s)``;
- ``blocks(at, quantity, …)``: its rows at a set of points as RowBlocks (coefficients of z, z', z'' per
  point and component, ``formulations.rows``), linear in any profile's variables, each coupling only the
  variables of its own point; ``moves(at)`` if they depend on a reference profile (a linearisation);
- ``caps(at)`` for a bound on z alone (a speed: exact, since ṡ is a scalar): z ≤ cap at the points, as
  column bounds where z is a variable itself and rows elsewhere (``cap_rows``);
- ``values(motion)`` (M, c) along a motion: the profile's motion at the check points, or sampled;
- ``hint`` (what to change when it makes a path infeasible) and ``raise_in_units(σ, scale)``;
- ``panel(ax, view)``: its plot over time (``plot.PanelView``: the motion, t, s, the shared drawing);
  ``short_label``, ``colour`` and ``shares_legend`` for the plot's legends;
- ``spelling`` (a ``Spelling``): how the command line and job files write it (flag, help, unit); the CLI's
  flags, their help and the job keys are made from it (``job_key``, ``cli_flag``).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class Spelling:
    """How users write a kind's limit outside Python: its command-line ``flag`` (None: job files only) with its
    ``metavar``, ``what`` the flag's help calls it and the ``unit`` of its values (a joint's: a revolute one's), a
    ``note`` after the unit (its default), and what the help of `pathpacer plan` (``plan``) and of `check` and
    `plot` (``files``) add. Its job key follows from where the kind is registered: ``limits.<name>`` for a joint
    limit, ``limits.tool.<field>`` and ``limits.frames[i].<field>`` for a frame limit."""

    flag: str | None
    metavar: str
    what: str
    unit: str
    note: str = ""
    plan: str = ""
    files: str = ""

    def help(self, command: str = "plan") -> str:
        """The flag's help in ``command`` ("plan", "check", "plot"), without its job key."""
        return f"{self.what} [{self.unit}]{self.note}{self.plan if command == 'plan' else self.files}"


class LimitKind:
    """The base of every limit kind, with the defaults a kind overrides where it differs (see the module
    docstring; docs/adding-a-limit.md walks through a new one). A subclass sets ``name`` (unique among a plan's
    limits), ``quantity`` and ``unit``, and implements ``limits_at(s)`` (its bounds in SI), ``blocks`` and
    ``values``; a bound on z alone sets ``caps_z`` and implements ``caps``."""

    name = ""
    quantity = ""
    unit = ""
    hint = ""
    components = 1
    caps_z = False          # a bound on z alone (a speed): ``caps(at)`` gives z ≤ cap at the points
    rows_in_square = False  # its rows bound the square of the quantity (speeds: ‖p'‖² z ≤ V²)
    time_power = 0          # in a time unit of T seconds the limit's value is value · T^time_power
    _factor = 1.0           # that T^time_power, once in a time unit
    spelling = None         # a Spelling, for a kind the CLI and job files take
    needs_robot = False     # its rows or values need the robot's dynamics (a torque)
    needs_smooth_profile = False  # bounded only for a profile with a bounded z'' (a jerk): method "bspline"
    missing = ""            # what a plan without this limit does, for a note (acceleration: "accelerates as hard …")
    colour = None           # its bar's colour in a plan's plot (None: the next spare one)
    shares_legend = False   # its components are the joints: their legend stands once beside all such panels
    varies_along_path = False  # its bounds change with s: checking it needs the path parameter of each sample

    def label(self, j: int) -> str:
        """What component j (0-based) is: "joint 3", "frame 'tool0' along x" ("" for a single value)."""
        return ""

    def describe(self, j: int) -> str:
        """The quantity of component j: "velocity of joint 3", "linear speed of frame 'tool0'"."""
        label = self.label(j)
        return f"{self.quantity} of {label}" if label else self.quantity

    def limit_of(self, j: int) -> str:
        """"torque limit of joint 2", "joint-space speed limit"."""
        label = self.label(j)
        return f"{self.quantity} limit of {label}" if label else f"{self.quantity} limit"

    def unit_of(self, j: int) -> str:
        return self.unit

    def limits_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) (M, c) in SI at path parameters ``s`` (M,); −inf / inf where a side is free."""
        raise NotImplementedError

    def bounds_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) (M, c) at ``s``, in the kind's time unit (SI unless ``in_time_unit``)."""
        lower, upper = self.limits_at(s)
        return lower * self._factor, upper * self._factor

    def ratio(self, values: np.ndarray, s) -> np.ndarray:
        return ratio(values, *self.bounds_at(s))

    def normalised(self, values: np.ndarray, s) -> np.ndarray:
        """Each value divided by its limit on the side of its sign, signed: +1 the upper limit, −1 the lower one."""
        lower, upper = self.bounds_at(s)
        return np.where(values >= 0, values / upper, values / -lower)

    @property
    def short_label(self) -> str:
        """What the plot's legends call it: "linear speed (tool0)", "joint velocity"."""
        return self.quantity

    def panel(self, ax, view) -> None:
        """Draw it over time on the matplotlib Axes ``ax``; ``view`` (``plot.PanelView``) holds the motion, its
        times t and path parameters s, and the panels' shared drawing. By default each component divided by its
        limit, shaded where some component is above ``view.binding`` of it."""
        shown = self.normalised(self.values(view.motion), view.s)
        view.shade(ax, np.any(np.abs(shown) > view.binding, axis=1))
        signed = bool((shown < 0).any())
        for level in (1.0, -1.0) if signed else (1.0,):
            ax.axhline(level, color="k", lw=1.0, ls="--")
        several = shown.shape[1] > 1
        for j in range(shown.shape[1]):
            ax.plot(view.t, shown[:, j], lw=1.4, color=f"C{j % 10}" if several else "C3",
                    label=self.label(j) or self.quantity)
        if several:
            view.side_legend(ax)
        ax.set_ylim(-1.15 if signed else 0.0, 1.15)
        view.finish(ax, f"{self.quantity} / limit [-]", f"{self.name} [{self.unit_of(0)}], divided by its limit "
                    f"(largest {100 * float(np.max(np.abs(shown))):.1f} %)")

    def in_time_unit(self, seconds: float) -> "LimitKind":
        """The same limit in a time unit of ``seconds``, for the solvers' well-scaled problem."""
        scaled = copy.copy(self)
        scaled._factor = self._factor * seconds**self.time_power
        return scaled

    def moves(self, at) -> bool:
        """True if its rows depend on the reference profile (a linearisation)."""
        return False

    def caps(self, at) -> np.ndarray | None:
        return None

    def typical_z(self, at) -> list[np.ndarray]:
        """Rough largest z (M,) it allows on its own at the points of ``at``, besides its ``caps``: what the
        solvers' time unit is chosen from (``scaling.time_unit``); none by default."""
        return []

    def raise_in_units(self, sigma: float, scale: float) -> float | None:
        """The raise of the limit itself from a stretch σ of its rows in units of ``scale``, the rows' unit."""
        if self.rows_in_square:
            return float(np.sqrt(scale) * (np.sqrt(1.0 + sigma) - 1.0))  # V² (1 + σ) = (V + ΔV)²
        return float(sigma * scale)


def ratio(values: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """|value| / limit on the side of the value's sign (0 where that side is free); > 1 means exceeded."""
    return np.where(values >= 0, values / upper, values / lower)


def require_path_parameter(limits, s, what: str) -> None:
    """InvalidInput if a limit of ``limits`` (its kinds) varies along the path and the samples ``what`` are of
    have no path parameter ``s`` (M,) (NaN: a file without an s column, such as a ROS JointTrajectory)."""
    from ..errors import InvalidInput
    varying = [limit.name for limit in limits if limit.varies_along_path]
    if varying and (s is None or not np.all(np.isfinite(s))):
        raise InvalidInput(f"{what}: the limit of the {', '.join(varying)} varies along the path (a function of "
                           f"s), but the samples have no path parameter s (a ROS JointTrajectory file has none); "
                           f"give a pathpacer .csv, .json or .npz export of the plan, which has its s column, or a "
                           f"limit that is constant along the path.")


def norm_caps(rate: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """Largest z (M,) with ‖rate‖ √z ≤ limit at M points: limit² / ‖rate‖² (inf where the rate is zero).
    ``rate`` (M, 3) a path derivative (per unit s), ``limit`` (M,)."""
    with np.errstate(divide="ignore"):
        return limit**2 / np.sum(rate**2, axis=1)


def axis_caps(rate: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Largest z (M, c) keeping each component of rate · √z within [lower, upper] (on the side of its sign):
    (bound / rate)², inf where the rate is zero or that side free."""
    side = np.where(rate >= 0, upper, -lower)
    with np.errstate(divide="ignore"):
        return (side / np.abs(rate)) ** 2


def combined_caps(limits, at: "AtPoints") -> np.ndarray:
    """Largest z (M,) that every cap kind among ``limits`` allows at the points (inf where none bounds it)."""
    caps = np.full(at.samples.s.size, np.inf)
    for limit in limits.values():
        if limit.caps_z:
            caps = np.minimum(caps, limit.caps(at))
    return caps


@dataclass(eq=False)
class AtPoints:
    """A path at M points, as the rows need it: ``samples`` (PathSamples), ``dynamics`` (ProjectedDynamics,
    with a torque limit) and the frame points' paths (FramePath per FrameKinematics), made when first asked."""

    samples: object
    dynamics: object = None
    frames: dict = field(default_factory=dict)

    def frame(self, kinematics):
        if kinematics not in self.frames:
            self.frames[kinematics] = kinematics.along_path(self.samples)
        return self.frames[kinematics]

    def take(self, index) -> "AtPoints":
        """The same at the points ``index`` (picked, reordered or repeated)."""
        from ..path import take_rows
        return AtPoints(take_rows(self.samples, index), None if self.dynamics is None else take_rows(self.dynamics, index),
                        {k: take_rows(v, index) for k, v in self.frames.items()})


class Motion:
    """A motion at M instants: joint positions ``q`` [rad], ``qd``, ``qdd``, ``qddd`` (each (M, n); ``qddd`` None
    when unknown) and, when first asked, its joint torque (inverse dynamics of ``robot``, friction against
    sign(``direction``); ``torque`` when given, None without either) and the motion of any frame point
    (Pinocchio's kinematics on q, q̇, q̈)."""

    def __init__(self, q, qd, qdd, qddd=None, robot=None, direction=None, s=None, torque=None):
        self.q, self.qd, self.qdd, self.qddd = q, qd, qdd, qddd
        self.robot, self.direction, self.s = robot, direction, s
        self._frames = {}
        if torque is not None:
            self.__dict__["torque"] = torque   # the cached property's value

    @classmethod
    def along(cls, samples, z, dz, d2z, robot=None) -> "Motion":
        """The motion of a path (PathSamples at M points) followed with z, z', z'' (M,) there."""
        root = np.sqrt(np.maximum(z, 0.0))[:, None]
        zc, dzc, d2zc = np.maximum(z, 0.0)[:, None], dz[:, None], d2z[:, None]
        return cls(samples.q, samples.dq * root, samples.ddq * zc + 0.5 * samples.dq * dzc,
                   (samples.dddq * zc + 1.5 * samples.ddq * dzc + 0.5 * samples.dq * d2zc) * root, robot,
                   samples.dq, samples.s)

    @cached_property
    def torque(self) -> np.ndarray | None:
        """Joint torque (M, n) [N·m] from inverse dynamics on the motion itself (RNEA plus friction)."""
        if self.robot is None:
            return None
        return self.robot.inverse_dynamics(self.q, self.qd, self.qdd, motion_direction=self.direction)

    def frame(self, kinematics):
        """The FrameMotion of ``kinematics``' point along this motion."""
        if kinematics not in self._frames:
            self._frames[kinematics] = kinematics.of_motion(self.q, self.qd, self.qdd, self.qddd)
        return self._frames[kinematics]
