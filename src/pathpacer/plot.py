"""PNG plots of a plan or a sampled trajectory (matplotlib, Agg backend: no display needed).

``plot_result``: z(s) against the speed-limit curve (joint velocities and frame speeds), with a bar per limit
along s where it binds; then joint velocity, acceleration, jerk (when a jerk limit is imposed) and torque over
time, each divided by its limit so that all joints share one axis with ±1 lines, shaded where some joint is
above 99 % of its limit; then a panel for each other limit (a frame point's speed, velocity, acceleration:
each component divided by its limit). ``plot_samples``: the time panels alone, for an exported trajectory. ``result_figure`` and ``samples_figure``
give the matplotlib Figure instead, to change before saving. Legends sit right of the panels (in columns for
many joints), so that none covers a curve; the title names the robot and the method.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import InvalidInput
from .kinds import AtPoints, Motion, as_kinds, combined_caps, is_joint_limit
from .kinds.base import axis_caps
from .limits import JointBounds, Limits, units

BINDING = 0.99          # shade where some joint is above this fraction of its limit
#: binding stretches closer than this fraction of the plotted span are drawn as one (a piecewise-linear z
#: touches a limit at both ends of each interval and dips between them)
MERGE_GAP = 0.02
_PANELS = (("velocity", "qd", "joint velocity"), ("acceleration", "qdd", "joint acceleration"),
           ("jerk", "qddd", "joint jerk"), ("torque", "tau", "joint torque"))
_COLOURS = {"velocity": "C0", "acceleration": "C2", "jerk": "C6", "torque": "C4"}
_OTHER_COLOURS = ("C5", "C8", "C9", "C7", "C3", "C1")   # the bars of the other limits, in turn
_FORMATS = (".png", ".pdf", ".svg")
FIGURE_WIDTH_IN = 12.0
DPI = 110
LEGEND_FROM = 0.80      # the axes end here (a fraction of the width); the legends are drawn right of it


def _pyplot():
    import matplotlib
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    return plt


def check_plot_file(file) -> Path:
    """The output path, if its extension is one matplotlib writes here (.png, .pdf, .svg)."""
    file = Path(file)
    if file.suffix.lower() not in _FORMATS:
        raise InvalidInput(f"plot file {str(file)!r}: unknown extension {file.suffix!r}; use "
                           f"{', '.join(_FORMATS)}.")
    return file


def velocity_limit_curve(path, s, velocity: JointBounds) -> np.ndarray:
    """The largest z = ṡ² each joint's velocity limit allows, minimised over joints, at ``s`` (M,).

    For q'(s) > 0 the bound is (upper / q')², for q'(s) < 0 (lower / q')²; a joint at q' = 0 allows any z."""
    return axis_caps(path.evaluate(np.asarray(s, dtype=float)).dq, velocity.lower, velocity.upper).min(axis=1)


def binding_masks(samples, bounds, level: float = BINDING) -> dict[str, np.ndarray]:
    """Per imposed limit, the samples (M,) where some joint (or component) is above ``level`` of it."""
    masks = {}
    for quantity, attribute, _ in _PANELS:
        values = getattr(samples, attribute)
        if quantity in bounds and values is not None:
            masks[quantity] = np.any(np.abs(_normalised(np.asarray(values, dtype=float), bounds[quantity])) > level,
                                     axis=1)
    for name, shown in _other_limits(samples, bounds).items():
        masks[name] = np.any(np.abs(shown) > level, axis=1)
    return masks


def _other_limits(samples, bounds) -> dict[str, np.ndarray]:
    """Each limit other than the four joint limits (a frame point's speed …) along the samples, each component
    divided by its limit on the side of its sign (+1 the upper limit, −1 the lower one): (M, c) by name."""
    others = {name: limit for name, limit in as_kinds(bounds).items() if not is_joint_limit(name, limit)}
    if not others:
        return {}
    s = samples.s if samples.s is not None else np.zeros_like(samples.t)
    motion = Motion(samples.q, samples.qd, samples.qdd, samples.qddd, None, None, s)
    out = {}
    for name, limit in others.items():
        values = limit.values(motion)
        lower, upper = limit.bounds_at(s)
        out[name] = np.where(values >= 0, values / upper, values / -lower)
    return out


def binding_spans(x, mask, merge_gap: float = 0.0) -> list[tuple[float, float]]:
    """The stretches [x_from, x_to] of increasing ``x`` (M,) where ``mask`` (M,) holds; stretches apart by less
    than ``merge_gap`` (in units of x) are joined. A lone sample gives a stretch of zero width."""
    x = np.asarray(x, dtype=float)
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return []
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    spans = [[x[starts[0]], x[ends[0]]]]
    for a, b in zip(starts[1:], ends[1:]):
        if x[a] - spans[-1][1] < merge_gap:
            spans[-1][1] = x[b]
        else:
            spans.append([x[a], x[b]])
    return [(float(a), float(b)) for a, b in spans]


def plot_result(result, file, dt_s: float | None = None, title: str | None = None) -> Path:
    """Write the plot of a PlanResult to ``file`` (.png, .pdf or .svg); returns the path.

    ``dt_s``: sampling step of the time panels (default: fine enough for 2000 samples over the motion)."""
    file = check_plot_file(file)
    fig = result_figure(result, dt_s, title)
    fig.savefig(file, dpi=DPI)
    _pyplot().close(fig)
    return file


def result_figure(result, dt_s: float | None = None, title: str | None = None):
    """The matplotlib Figure ``plot_result`` writes, to change before saving it."""
    plt = _pyplot()
    samples = result.sample(dt_s if dt_s is not None else result.duration_s / 2000)
    bounds = as_kinds(result.limits)
    panels = _present_panels(samples, bounds)
    other = _other_limits(samples, bounds)
    count = len(panels) + len(other)
    fig, axes = plt.subplots(1 + count, 1, figsize=(FIGURE_WIDTH_IN, 3.0 * (1 + count)),
                             gridspec_kw={"height_ratios": [1.2] + [1] * count})
    ax = axes[0]
    s_dense = np.linspace(result.grid[0], result.grid[-1], 2000)
    z_max = float(np.max(result.z))
    speeds = [limit.quantity for limit in bounds.values() if limit.caps_z]
    if speeds:
        curve = combined_caps(bounds, AtPoints(result.trajectory.base_path.evaluate(s_dense)))
        what = "min over joints" if speeds == ["velocity"] else ", ".join(dict.fromkeys(speeds))
        ax.plot(s_dense, curve, color="0.35", lw=1.5, ls="--", label=f"speed-limit curve\n({what})")
        z_max = max(z_max, float(np.min(curve)))
    profile = result.profile
    if getattr(profile, "kind", "") == "bspline":
        ax.plot(s_dense, result.trajectory.z_at(s_dense), color="C3", lw=1.8,
                label=f"planned z: cubic B-spline,\n{profile.basis.n_control} control points")
        ax.plot(result.grid, result.z, ls="none", color="C3", marker=".", ms=3,
                label=f"z at the {result.grid.size} grid points")
    else:
        ax.plot(result.grid, result.z, color="C3", lw=1.8, marker=".", ms=3,
                label=f"planned z: piecewise linear,\n{result.grid.size - 1} intervals")
    # one bar per limit along s, where some joint is above 99 % of it
    span = float(result.grid[-1] - result.grid[0])
    others = iter(_OTHER_COLOURS * len(bounds))
    for row, (quantity, mask) in enumerate(binding_masks(samples, bounds).items()):
        bottom = 0.012 + 0.05 * row
        colour = _COLOURS.get(quantity) or next(others)
        spans = binding_spans(samples.s, mask, MERGE_GAP * span)
        for start, stop in spans:
            ax.axvspan(start, max(stop, start + 1e-3 * span), bottom, bottom + 0.04, color=colour, alpha=0.75, lw=0)
        limit = bounds[quantity]
        if not is_joint_limit(quantity, limit):   # "linear speed (tool0)": the legend is narrow
            frame = getattr(limit, "frame", "")
            quantity = f"{limit.quantity} ({frame})" if frame else limit.quantity
        label = f"{quantity} binds (> {100 * BINDING:g} %)" if spans else f"{quantity} never above {100 * BINDING:g} %"
        ax.plot([], [], color=colour, lw=6, alpha=0.75 if spans else 0.2, label=label)
    ax.set_ylim(0, 1.5 * z_max if z_max > 0 else 1.0)
    ax.set_xlim(result.grid[0], result.grid[-1])
    ax.set_xlabel("path parameter s [-]")
    ax.set_ylabel("z = ṡ² [1/s²]")
    ax.set_title("squared path speed along the path; bars: where each limit binds", fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False, borderaxespad=0.0)
    ax.grid(alpha=0.3)
    _time_panels(axes[1:], samples, bounds, panels)
    _other_panels(axes[1 + len(panels):], samples, bounds, other)
    robot = result.trajectory.robot
    heading = title or (f"{robot.name if robot is not None else 'no robot'}: {result.method} method, grid "
                        f"{result.grid.size - 1} (rows: {result.row_rule}), duration {result.duration_s:.4f} s, "
                        f"dense check {'passed' if result.report.passed else 'FAILED'}")
    _finish(fig, axes[:1 + len(panels)], len(panels), heading)   # the joints' legend, beside their panels
    return fig


def plot_samples(samples, limits, file, title: str | None = None, robot=None) -> Path:
    """Write the time panels of a SampledTrajectory to ``file``; ``limits`` (Limits, a dict of limit kinds
    or None) normalises each quantity, a quantity without a limit is drawn in its own unit; frame limits need
    the ``robot``."""
    file = check_plot_file(file)
    fig = samples_figure(samples, limits, title, robot)
    fig.savefig(file, dpi=DPI)
    _pyplot().close(fig)
    return file


def samples_figure(samples, limits, title: str | None = None, robot=None):
    """The matplotlib Figure ``plot_samples`` writes."""
    plt = _pyplot()
    if limits is None:
        bounds = {}
    elif isinstance(limits, Limits):
        bounds = limits.bounds(samples.n_joints, robot=robot)
    else:
        bounds = dict(limits)
    panels = _present_panels(samples, bounds)
    other = _other_limits(samples, bounds)
    count = len(panels) + len(other)
    fig, axes = plt.subplots(count, 1, figsize=(FIGURE_WIDTH_IN, 3.0 * count), squeeze=False)
    axes = axes[:, 0]
    _time_panels(axes, samples, bounds, panels)
    _other_panels(axes[len(panels):], samples, bounds, other)
    _finish(fig, axes[:len(panels)], len(panels), title or f"trajectory: duration {samples.duration_s:.4f} s, "
                                         f"{samples.t.size} samples")
    return fig


def panel_quantities(samples, bounds) -> list[str]:
    """The quantities drawn over time: velocity, acceleration, jerk (only with a jerk limit), torque (only with
    torques in the samples)."""
    return [quantity for quantity, _, _ in _present_panels(samples, bounds)]


def _present_panels(samples, bounds):
    return [p for p in _PANELS if getattr(samples, p[1]) is not None and (p[0] != "jerk" or "jerk" in bounds)]


def _normalised(values: np.ndarray, bound: JointBounds) -> np.ndarray:
    """value / limit on the side of its sign: +1 is the upper limit, −1 the lower one."""
    return np.where(values >= 0, values / bound.upper, values / -bound.lower)


def _time_panels(axes, samples, bounds, panels):
    t = samples.t
    names = samples.joint_names or tuple(f"joint {j + 1}" for j in range(samples.n_joints))
    for ax, (quantity, attribute, label) in zip(axes, panels):
        values = np.asarray(getattr(samples, attribute), dtype=float)
        bound = bounds.get(quantity)
        if bound is not None:
            shown = _normalised(values, bound)
            binding = np.any(np.abs(shown) > BINDING, axis=1)
            for number, (start, stop) in enumerate(binding_spans(t, binding, MERGE_GAP * (t[-1] - t[0]))):
                ax.axvspan(start, max(stop, start + 1e-3 * (t[-1] - t[0])), color="C1", alpha=0.18, lw=0,
                           label=f"some joint > {100 * BINDING:g} % of its limit" if number == 0 else None)
            for level in (1.0, -1.0):
                ax.axhline(level, color="k", lw=1.0, ls="--")
            ax.set_ylabel(f"{quantity} / limit [-]")
            ax.set_ylim(-1.15, 1.15)
            worst = float(np.max(np.abs(shown)))
            ax.set_title(f"{label}, divided by its limit (largest {100 * worst:.1f} %)", fontsize=10)
        else:
            shown = values
            ax.set_ylabel(f"{quantity} [{units(quantity, getattr(samples, 'joint_kinds', None))}]")
            ax.set_title(f"{label} (no limit imposed)", fontsize=10)
        for j in range(samples.n_joints):
            ax.plot(t, shown[:, j], lw=1.2, color=f"C{j % 10}", label=names[j])
        ax.set_xlim(t[0], t[-1])
        ax.grid(alpha=0.3)
        ax.set_xlabel("time t [s]")


def _other_panels(axes, samples, bounds, shown: dict):
    """A panel per other limit (``_other_limits``): each component over time, divided by its limit."""
    t = samples.t
    for ax, (name, values) in zip(axes, shown.items()):
        limit = bounds[name]
        binding = np.any(np.abs(values) > BINDING, axis=1)
        for start, stop in binding_spans(t, binding, MERGE_GAP * (t[-1] - t[0])):
            ax.axvspan(start, max(stop, start + 1e-3 * (t[-1] - t[0])), color="C1", alpha=0.18, lw=0)
        signed = bool((values < 0).any())
        for level in (1.0, -1.0) if signed else (1.0,):
            ax.axhline(level, color="k", lw=1.0, ls="--")
        several = values.shape[1] > 1
        for j in range(values.shape[1]):
            ax.plot(t, values[:, j], lw=1.4, color=f"C{j}" if several else "C3", label=f"along {'xyz'[j]}")
        if several:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False, borderaxespad=0.0)
        ax.set_ylim(-1.15 if signed else 0.0, 1.15)
        ax.set_ylabel(f"{limit.quantity} / limit [-]")
        ax.set_title(f"{name} [{limit.unit_of(0)}], divided by its limit (largest "
                     f"{100 * float(np.max(np.abs(values))):.1f} %)", fontsize=10)
        ax.set_xlim(t[0], t[-1])
        ax.grid(alpha=0.3)
        ax.set_xlabel("time t [s]")


def _finish(fig, axes, n_time_panels, title):
    """Title, and the joints' legend (with the shading) right of the time panels, in as many columns as it needs
    to stay within their height: no legend covers a curve."""
    handles, labels = [], []
    time_axes = list(axes[-n_time_panels:]) if n_time_panels else []
    for ax in time_axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    height_in = fig.get_figheight()
    fig.suptitle(title, fontsize=11, wrap=True)
    fig.subplots_adjust(left=0.08, right=LEGEND_FROM, top=1 - 0.8 / height_in, bottom=0.6 / height_in,
                        hspace=0.45)
    if handles:
        top = time_axes[0].get_position().y1
        bottom = time_axes[-1].get_position().y0
        rows = max(1, int((top - bottom) * height_in / 0.22))          # 9 pt entries, ~0.22 in apart
        columns = -(-len(labels) // rows)
        fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(LEGEND_FROM + 0.01, top), ncol=columns,
                   fontsize=8, frameon=False, borderaxespad=0.0)
        if columns > 1:
            fig.set_figwidth(FIGURE_WIDTH_IN + (columns - 1) * 1.6)
            fig.subplots_adjust(right=LEGEND_FROM * FIGURE_WIDTH_IN / fig.get_figwidth())
            fig.legends[-1].set_bbox_to_anchor((fig.subplotpars.right + 0.01, top), transform=fig.transFigure)
