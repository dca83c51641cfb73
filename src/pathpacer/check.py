"""Check an exported trajectory on its own samples, independently of the planner.

``check_samples`` looks only at the sampled t, q, qd, qdd (and qddd for jerk) of a file and at the robot
model: velocity and acceleration against their limits, torque recomputed by inverse dynamics (friction
included) against the torque limits, jerk (when asked) from the samples, positions against the robot's
joint ranges, any other limit kind (a frame point's speed and acceleration: Pinocchio's kinematics on the
samples' q, qd, qdd, and its speed again from forward kinematics of q alone, between samples), and the
consistency of the file's columns (qd against the finite-difference derivative of q). Where the samples record
the robot they were planned for (``SampledTrajectory.robot``), a ``robot`` finding says whether the robot
checked against is that one (links, planned and locked joints, payloads, gravity, friction).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .errors import InvalidInput
from .kinds import Motion, as_kinds, is_joint_limit, require_path_parameter
from .limits import UNITS, JointBounds, Limits, against, joint_label, unit
from .robot import Robot, setup_differences
from .trajectory import SampledTrajectory

DEFAULT_TOLERANCE = 1e-3
#: Largest allowed mismatch between qd and the finite-difference derivative of q, as a fraction of each
#: joint's velocity limit. The check compares (q[k+1] - q[k]) / Δt with the Hermite rule
#: (qd[k] + qd[k+1]) / 2 + Δt (qdd[k] - qdd[k+1]) / 12, exact for a cubic q (below 1e-6 of the limit for a
#: smooth motion at 1 kHz); where qdd jumps inside a step (a piecewise-linear z at its grid nodes) the rule is
#: off by up to |jump| Δt / 12, which JUMP_ALLOWANCE takes off first. 1 % catches a qd column off by more
#: than 1 % of the limit anywhere (scaled by 2 % where a joint runs at 50 % of its limit, or taken from
#: another motion), and positions that jump ahead of their velocities (issue 9, class 1: 7× the limit).
DEFAULT_CONSISTENCY_TOLERANCE = 1e-2
#: Δt |qdd[k+1] − qdd[k]| times this is the mismatch a jump of qdd inside step k may cause (at most 1/12 of
#: the jump's Δt, at a sample; the change of qdd across the step stands for the jump, with a margin of 1.5 for
#: the smooth change beside it): without it a pathpacer linear plan's 50 Hz samples failed at 1.1–1.7 %
#: (docs/verification.md, "The sampled trajectory")
JUMP_ALLOWANCE = 1 / 8
#: A sample whose every |qd| is below this fraction of the joint's velocity scale is at rest: a file that starts
#: (or ends) there is taken to start from (or end in) rest, q̈ = 0 before (after) it
REST_SPEED = 1e-9
#: the joint limits checked from the file's own columns, each by a route of its own (the jerk also from the finite
#: difference of qdd, the torque by inverse dynamics), in this order; every other kind from its values along the
#: samples' motion
CHECK_ORDER = ("velocity", "acceleration", "jerk", "torque")


@dataclass(frozen=True)
class Finding:
    """One check's worst case: ``ratio`` (|value| / limit, or mismatch / velocity limit for consistency) on
    ``joint`` (1-based) at time ``t_s``; ``passed`` if ``ratio`` ≤ ``allowed``; ``checked`` False if skipped."""

    name: str
    joint: int
    ratio: float
    t_s: float
    value: float
    bound: float
    allowed: float
    detail: str = ""
    checked: bool = True
    unit: str = ""     # of value and bound: rad/s … N·m, or m/s … N for a prismatic joint
    label: str = ""    # what the value is of, when not a joint: "frame 'tool0'", "frame 'tool0' along z"

    @property
    def passed(self) -> bool:
        return (not self.checked) or self.ratio <= self.allowed

    def of(self, joint_names=None) -> str:
        """What the value is of: its label ("frame 'tool0'"), or its joint ("joint 2 (shoulder_lift_joint)")."""
        return self.label or joint_label(self.joint - 1, joint_names)


def check_samples(samples: SampledTrajectory, robot: Robot | None, limits: Limits | dict | None,
                  tolerance: float = DEFAULT_TOLERANCE,
                  consistency_tolerance: float = DEFAULT_CONSISTENCY_TOLERANCE,
                  rest_ends: bool | tuple[bool, bool] = True) -> list[Finding]:
    """Check ``samples`` against ``limits`` (Limits, or a dict of JointBounds) and the ``robot`` model.

    Returns one Finding per imposed limit (its most utilised joint), one for the positions (with a robot whose
    joints have ranges: ``ratio`` is |q − middle| / half the range, 1 at either end), one not checked per limit
    left unset for some joints, and one for the file's consistency.
    A limit passes if its largest ratio is ≤ 1 + ``tolerance``. Torque is recomputed with
    ``robot.inverse_dynamics(q, qd, qdd)`` (the file's tau column is not trusted), Coulomb friction against
    ``travel_direction`` (at a rest sample, the direction of the motion that follows it); it is skipped without
    a robot. Jerk, when imposed, is the larger of the file's qddd and the finite difference of qdd between
    samples (what a controller stepping through the samples sees; a piecewise-linear z profile has jumps
    of qdd that its qddd column does not show); where the file starts or ends at rest (qd = 0) and
    ``rest_ends``, a rest sample is padded before the first and after the last, one step of the file's own
    rate away, so that a step of qdd from rest counts as the jerk it is (|qdd| / step). The consistency
    compares the finite differences of q with qd and qdd (q[k+1] − q[k] against the Hermite rule
    Δt (qd[k] + qd[k+1]) / 2 + Δt² (qdd[k] − qdd[k+1]) / 12, less what a jump of qdd inside the step may cause:
    JUMP_ALLOWANCE). ``rest_ends``: True, False, or (start, end), where to pad a rest sample when the file is at
    rest there.
    """
    _validate(samples, robot)
    n = samples.n_joints
    bounds = _bounds(limits, n, robot)
    t = np.asarray(samples.t, dtype=float)
    findings = [] if robot is None or not getattr(samples, "robot", None) else [robot_finding(samples.robot, robot)]
    derived = getattr(samples, "derived", ())
    values = {"velocity": (samples.qd, "derived from q: the file has no velocities" if "qd" in derived else ""),
              "acceleration": (samples.qdd, "derived: the file has no accelerations" if "qdd" in derived else "")}
    if "jerk" in bounds:
        asked = tuple(rest_ends) if isinstance(rest_ends, (tuple, list)) else (bool(rest_ends),) * 2
        at_rest = _rest_ends(samples, bounds.get("velocity"))
        values["jerk"] = _jerk(samples, bounds["jerk"], (asked[0] and at_rest[0], asked[1] and at_rest[1]))
    if "torque" in bounds:
        if robot is None:
            findings.append(Finding("torque", 0, 0.0, 0.0, 0.0, 0.0, 1 + tolerance,
                                    "needs a robot model", checked=False))
        else:
            values["torque"] = (robot.inverse_dynamics(samples.q, samples.qd, samples.qdd,
                                                       motion_direction=travel_direction(samples.qd)),
                                "inverse dynamics of q, qd, qdd")
    for name in CHECK_ORDER:
        if name not in bounds or name not in values:
            continue
        array, detail = values[name]
        findings.append(_worst(name, np.asarray(array, dtype=float), t, bounds[name], 1 + tolerance, detail))
        unset = bounds[name].unset
        if unset.size:
            findings.append(Finding(name, int(unset[0]) + 1, 0.0, 0.0, 0.0, 0.0, 1 + tolerance, "no limit set for "
                                    + ", ".join(bounds[name].label(j) for j in unset), checked=False))
    findings.extend(_other_kinds(samples, robot, bounds, t, 1 + tolerance))
    if robot is not None:
        findings.extend(_positions(samples, robot, 1 + tolerance))
    if "qd" in derived:
        findings.append(Finding("consistency", 0, 0.0, 0.0, 0.0, 0.0, consistency_tolerance,
                                "the file has no velocities to compare with q", checked=False))
    else:
        findings.append(_consistency(samples, bounds.get("velocity"), consistency_tolerance))
    return findings


#: the step [s] at which ``check_plan_samples`` judges the positions again where the samples are too far apart
#: (or the motion's duration over FINE_SAMPLES, for a motion longer than FINE_SAMPLES steps)
FINE_STEP_S = 1e-3
FINE_SAMPLES = 20_000


def check_plan_samples(result, samples: SampledTrajectory, tolerance: float | None = None,
                       consistency_tolerance: float = DEFAULT_CONSISTENCY_TOLERANCE) -> list[Finding]:
    """``check_samples`` of the samples of a plan (``result``: a PlanResult) with its robot and limits, as
    ``pathpacer check FILE`` checks them: a rest sample padded where the plan asked zero acceleration at a rest
    end (not where it asked "free" or a given acceleration), ``tolerance`` by default the plan's.

    Where samples coarser than FINE_STEP_S fail the consistency (their finite differences of q hold the motion's
    higher terms too, over a step of 0.1 s), the positions are judged on the motion sampled every FINE_STEP_S
    (at most FINE_SAMPLES steps) instead, and the finding says so."""
    tolerance = result.report.tolerance if tolerance is None else tolerance
    robot = result.trajectory.robot
    rest = tuple(x in result.steps and not np.any(result.steps[x]) for x in (0.0, 1.0))
    findings = check_samples(samples, robot, result.limits, tolerance, consistency_tolerance, rest)
    step = float(np.median(np.diff(samples.t)))
    fine_step = max(FINE_STEP_S, result.duration_s / FINE_SAMPLES)
    consistency = next((f for f in findings if f.name == "consistency" and f.checked), None)
    if consistency is None or consistency.passed or step <= fine_step * (1 + 1e-9):
        return findings
    fine = result.sample(fine_step)
    judged = next(f for f in check_samples(fine, robot, result.limits, tolerance, consistency_tolerance, rest)
                  if f.name == "consistency")
    judged = replace(judged, detail=f"{judged.detail}, on the motion sampled every {fine_step:g} s (the file's "
                                    f"{step:g} s steps are too far apart for finite differences: "
                                    f"{100 * consistency.ratio:.3g} % there)")
    return [judged if f is consistency else f for f in findings]


def travel_direction(qd: np.ndarray) -> np.ndarray:
    """The direction Coulomb friction acts against, per sample and joint (M, n): sign q̇, and where a joint rests
    (q̇ = 0: the start or end of a motion, a stop) the direction of the motion that follows the rest, or of the
    one before it at the end. This is the planner's convention (friction against the direction of travel along
    the path, sign q', also at rest: the torque the drive needs to set off that way, the limit of the moving
    torque as q̇ → 0), so that a plan and the check of its samples agree (docs/verification.md)."""
    direction = np.sign(np.asarray(qd, dtype=float))
    M = direction.shape[0]
    row = np.arange(M)[:, None]
    moving = direction != 0
    following = np.minimum.accumulate(np.where(moving, row, M)[::-1], axis=0)[::-1]   # next moving sample, or M
    preceding = np.maximum.accumulate(np.where(moving, row, -1), axis=0)              # last one before, or -1
    source = np.where(following < M, following, preceding)
    columns = np.broadcast_to(np.arange(direction.shape[1]), direction.shape)
    return np.where(moving | (source < 0), direction, direction[np.maximum(source, 0), columns])


def robot_finding(planned: dict, robot: Robot) -> Finding:
    """Whether ``robot`` is the robot of the ``planned`` record (``Robot.setup()``): passed if it is, failed
    with what differs if not."""
    differences = setup_differences(planned, robot)
    if differences:
        return Finding("robot", 0, 1.0, 0.0, 0.0, 0.0, 0.0, "not the robot the trajectory was planned for: "
                       + "; ".join(differences))
    setup = robot.setup()
    parts = [f"{robot.name!r}, {robot.n_joints} joints planned", f"{len(setup['locked'])} locked"]
    parts += [payload.describe() for payload in robot.payloads]
    parts.append(f"gravity ({', '.join(f'{g:.6g}' for g in setup['gravity_m_s2'])}) m/s²")
    return Finding("robot", 0, 0.0, 0.0, 0.0, 0.0, 0.0, "the one planned for: " + ", ".join(parts))


def passed(findings: list[Finding]) -> bool:
    return all(f.passed for f in findings)


def _validate(samples: SampledTrajectory, robot: Robot | None):
    t = np.asarray(samples.t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise InvalidInput(f"check: the trajectory needs at least 2 samples, got {t.size}.")
    for name in ("q", "qd", "qdd"):
        array = getattr(samples, name)
        if array is None or np.shape(array) != (t.size, samples.n_joints):
            raise InvalidInput(f"check: {name} must have one row per sample and one column per joint "
                               f"({t.size} × {samples.n_joints}), got shape {np.shape(array)}.")
    for name in ("t", "q", "qd", "qdd"):
        array = np.asarray(getattr(samples, name), dtype=float)
        bad = np.argwhere(~np.isfinite(array))
        if bad.size:
            raise InvalidInput(f"check: {name} is not finite in sample {bad[0][0] + 1} (of {t.size}).")
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0])
        raise InvalidInput(f"check: the times must increase from sample to sample; t = {t[k]:.6g} s at sample "
                           f"{k + 1} is followed by t = {t[k + 1]:.6g} s.")
    if robot is not None and robot.n_joints != samples.n_joints:
        raise InvalidInput(f"check: the trajectory has {samples.n_joints} joints but the robot {robot.name!r} "
                           f"has {robot.n_joints}.")


def _bounds(limits, n: int, robot: Robot | None) -> dict:
    if limits is None:
        return {}
    if isinstance(limits, Limits):
        if robot is not None:
            return limits.bounds(n, robot.joint_kinds, robot.joint_names, robot)
        return limits.bounds(n)
    return dict(limits)


def _other_kinds(samples: SampledTrajectory, robot, bounds: dict, t, allowed) -> list[Finding]:
    """A finding for each limit kind other than the joint limits of CHECK_ORDER, from its value along the samples'
    motion (not checked where the motion does not give it: a limit of the dynamics without a robot; a frame jerk
    without a qddd column takes the rate of qdd, np.gradient); a kind that can also be had from the positions alone
    (``from_positions``: a frame point's speed, from the chords between forward-kinematics positions) reports the
    worse of both."""
    others = [limit for name, limit in as_kinds(bounds).items()
              if not (name in CHECK_ORDER and is_joint_limit(name, limit))]
    if not others:
        return []
    require_path_parameter(others, samples.s, "check")
    qddd, kinematics = samples.qddd, "kinematics of q, qd, qdd"
    if qddd is None:    # a file without jerks (a ROS JointTrajectory): the rate of its accelerations
        qddd = np.gradient(np.asarray(samples.qdd, dtype=float), t, axis=0)
    motion = Motion(samples.q, samples.qd, samples.qdd, qddd, robot, travel_direction(samples.qd), samples.s)
    findings = []
    for limit in others:
        values = limit.values(motion)
        if values is None:
            needs = "a robot model" if limit.needs_robot and robot is None else "what the samples do not give"
            findings.append(Finding(limit.quantity, 0, 0.0, 0.0, 0.0, 0.0, allowed, f"needs {needs}", checked=False,
                                    label=limit.label(0)))
            continue
        third = getattr(limit, "derivatives", 2) >= 3
        detail = f"{kinematics}, " + ("qddd" if samples.qddd is not None else "the rate of qdd (the file has no "
                                                                              "qddd)") if third else kinematics
        candidates = [(values, t, samples.s, detail)]
        chords = limit.from_positions(samples.q, t, samples.s) if hasattr(limit, "from_positions") else None
        if chords is not None and chords[1].size:
            candidates.append((*chords, "forward kinematics of q, between samples"))
        worst = [_worst_of_kind(limit, values, at_t, at_s, allowed, detail) for values, at_t, at_s, detail in candidates]
        findings.append(max(worst, key=lambda f: f.ratio))
    return findings


def _worst_of_kind(limit, values, t, s, allowed, detail) -> Finding:
    ratio = limit.ratio(values, s)
    i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    value = float(values[i, j])
    lower, upper = limit.bounds_at(s[i:i + 1])
    bound = float(upper[0, j] if value >= 0 else lower[0, j])
    return Finding(limit.quantity, int(j) + 1, float(ratio[i, j]), float(t[i]), value, bound, allowed, detail,
                   unit=limit.unit_of(int(j)), label=limit.label(int(j)) or "the motion")


def _worst(name, values, t, bound: JointBounds, allowed, detail) -> Finding:
    ratio = bound.ratio(values)
    i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    value = float(values[i, j])
    limit = float(bound.upper[j] if value >= 0 else bound.lower[j])
    return Finding(name, int(j) + 1, float(ratio[i, j]), float(t[i]), value, limit, allowed, detail,
                   unit=bound.unit(int(j)))


def _positions(samples: SampledTrajectory, robot: Robot, allowed: float) -> list[Finding]:
    """The position finding: the joint closest to (or furthest beyond) an end of its range."""
    lower, upper = robot.position_lower, robot.position_upper
    ranged = np.isfinite(lower) & np.isfinite(upper)
    if not ranged.any():
        return []
    lower, upper = np.where(ranged, lower, -1.0), np.where(ranged, upper, 1.0)
    middle, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
    q = np.asarray(samples.q, dtype=float)
    ratio = np.where(ranged, np.abs(q - middle) / half, 0.0)
    i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    value = float(q[i, j])
    bound = float(upper[j] if value >= middle[j] else lower[j])
    return [Finding("position", int(j) + 1, float(ratio[i, j]), float(samples.t[i]), value, bound, allowed,
                    f"range [{lower[j]:.6g}, {upper[j]:.6g}]", unit=unit("position", robot.joint_kinds[j]))]


def _rest_ends(samples: SampledTrajectory, velocity: JointBounds | None) -> tuple[bool, bool]:
    """Whether the first and the last sample are at rest (every |qd| below REST_SPEED of its scale)."""
    qd = np.abs(np.asarray(samples.qd, dtype=float))
    scale = np.minimum(velocity.upper, -velocity.lower) if velocity is not None else np.max(qd, axis=0)
    scale = np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)
    return bool(np.all(qd[0] <= REST_SPEED * scale)), bool(np.all(qd[-1] <= REST_SPEED * scale))


def _jerk(samples: SampledTrajectory, bound: JointBounds, rest: tuple[bool, bool] = (False, False)):
    """Per-sample jerk: the worse of the qddd column and the forward difference of qdd (steps shorter than
    half the typical step, such as a short last step, are left out of the difference: they would turn a
    rounding-level change of qdd into a huge jerk); at an end at rest (``rest``: start, end), also the step
    from q̈ = 0 at a padded rest sample one typical step away."""
    t = np.asarray(samples.t, dtype=float)
    steps = np.diff(t)
    typical = np.median(steps)
    difference = np.zeros_like(samples.qdd)
    regular = steps >= 0.5 * typical
    difference[:-1][regular] = np.diff(samples.qdd, axis=0)[regular] / steps[regular, None]
    detail = "finite difference of qdd"
    if samples.qddd is not None:
        column = np.asarray(samples.qddd, dtype=float)
        use_column = bound.ratio(column) >= bound.ratio(difference)
        detail = "qddd column" if use_column.all() else "finite difference of qdd (the worse of it and qddd)"
        difference = np.where(use_column, column, difference)
    for at_rest, row, sign, where in ((rest[0], 0, 1.0, "before the start"), (rest[1], -1, -1.0, "after the end")):
        if not at_rest:
            continue
        step = sign * np.asarray(samples.qdd[row], dtype=float) / typical  # from (to) q̈ = 0 at the padded sample
        worse = bound.ratio(step) > bound.ratio(difference[row])
        if worse.any() and bound.ratio(step).max() >= bound.ratio(difference).max():
            detail = (f"a step of qdd from rest: the finite difference against a rest sample padded {where}, "
                      f"{typical:g} s away")
        difference[row] = np.where(worse, step, difference[row])
    return difference, detail


def _consistency(samples: SampledTrajectory, velocity: JointBounds | None, allowed: float) -> Finding:
    t = np.asarray(samples.t, dtype=float)
    q, qd = np.asarray(samples.q, dtype=float), np.asarray(samples.qd, dtype=float)
    step = np.diff(t)[:, None]
    derivative = np.diff(q, axis=0) / step
    mismatch = derivative - 0.5 * (qd[1:] + qd[:-1])
    if "qdd" not in getattr(samples, "derived", ()):  # Hermite: exact to O(Δt⁴) where the motion is smooth
        qdd = np.asarray(samples.qdd, dtype=float)
        mismatch = mismatch - step * (qdd[:-1] - qdd[1:]) / 12.0
        jumps = JUMP_ALLOWANCE * step * np.abs(np.diff(qdd, axis=0))
        mismatch = np.sign(mismatch) * np.maximum(np.abs(mismatch) - jumps, 0.0)  # beyond what a jump explains
    if velocity is not None:
        scale = np.minimum(velocity.upper, -velocity.lower)
        label = "velocity limit"
    else:
        scale = np.maximum(np.max(np.abs(qd), axis=0), 1e-9)
        label = "largest |qd| (no velocity limit)"
    ratio = np.abs(mismatch) / scale
    i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    return Finding("consistency", int(j) + 1, float(ratio[i, j]), float(0.5 * (t[i] + t[i + 1])),
                   float(mismatch[i, j]), float(scale[j]), allowed, label,
                   unit=velocity.unit(int(j)) if velocity is not None else unit("velocity"))


# ------------------------------------------------------------------------------------------- printing

def format_finding(finding: Finding, joint_names=None, width: int = 13) -> str:
    """One line of ``pathpacer check``'s printout, the finding's name in a column ``width`` wide."""
    name = f"{finding.name:<{width}}"
    if not finding.checked:
        return f"  {name} not checked: {finding.detail}"
    verdict = "ok" if finding.passed else "EXCEEDED"
    if finding.name == "robot":
        return f"  {name}{'ok' if finding.passed else 'DIFFERENT'}: {finding.detail}"
    where = f"{finding.of(joint_names)} at t = {finding.t_s:.4f} s"
    if finding.name == "consistency":
        return (f"  {name}{100 * finding.ratio:8.3f} %  {where}: qd differs from the derivative of q "
                f"by {abs(finding.value):.3g} {finding.unit or 'rad/s'}, relative to the {finding.detail} (allowed "
                f"{100 * finding.allowed:g} %)  {verdict}")
    source = f" [{finding.detail}]" if finding.detail else ""
    if finding.name == "position":     # signed: a range need not be symmetric about 0
        return (f"  {name}{100 * finding.ratio:8.2f} %  {where}: {finding.value:.6g} {finding.unit} in its "
                f"{finding.detail} {finding.unit}  {verdict}")
    return (f"  {name}{100 * finding.ratio:8.2f} %  {where}: "
            f"{against(finding.value, finding.bound, finding.unit or UNITS[finding.name])}{source}  {verdict}")


def name_width(names) -> int:
    """The width of a printout's name column: 13, or one more than its longest name ("linear acceleration norm")."""
    return max([13] + [len(name) + 1 for name in names])


def format_findings(findings, joint_names=None) -> str:
    width = name_width(f.name for f in findings)
    return "\n".join(format_finding(f, joint_names, width) for f in findings)
