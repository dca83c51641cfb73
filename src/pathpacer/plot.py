"""PNG plots of a plan or a sampled trajectory (matplotlib, Agg backend: no display needed).

``plot_result``: z(s) against the speed-limit curve (every limit that caps z alone: joint velocities, frame
speeds), with a bar per limit along s where it binds; then a panel over time for each limit, drawn by its
limit kind (``LimitKind.panel``: the joint limits each joint divided by its limit, so that all joints share
one axis with ±1 lines; a frame point's speed or acceleration against its limit, which may vary along the
path), shaded where it is above 99 %; a joint quantity without a limit is drawn in its unit. ``plot_samples``:
the time panels alone, for an exported trajectory. ``result_figure`` and ``samples_figure`` give the matplotlib
Figure instead, to change before saving. Legends sit right of the panels (the joints' in columns for many
joints), so that none covers a curve; the title names the robot and the method.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InvalidInput
from .kinds import JOINT_KINDS, AtPoints, Motion, as_kinds, combined_caps, require_path_parameter
from .kinds.base import axis_caps
from .limits import JointBounds, Limits

BINDING = 0.99          # shade where some joint is above this fraction of its limit
#: binding stretches closer than this fraction of the plotted span are drawn as one (a piecewise-linear z
#: touches a limit at both ends of each interval and dips between them)
MERGE_GAP = 0.02
_SPARE_COLOURS = ("C5", "C8", "C9", "C7", "C3", "C1")   # the bars of limits without a colour of their own, in turn
_FORMATS = (".png", ".pdf", ".svg")
FIGURE_WIDTH_IN = 12.0
DPI = 110
LEGEND_FROM = 0.80      # the axes end here (a fraction of the width); the legends are drawn right of it
LEGEND_CHARACTERS = 30  # longer legend entries are wrapped: the column right of LEGEND_FROM holds about this many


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


@dataclass(eq=False)
class PanelView:
    """What a limit kind's ``panel`` draws from: the motion (``kinds.Motion``) at the times ``t`` (M,) [s] and
    path parameters ``s`` (M,), the joints' names, and the drawing the panels share."""

    t: np.ndarray
    s: np.ndarray
    motion: Motion
    joint_names: tuple
    binding: float = BINDING

    @classmethod
    def of(cls, samples) -> "PanelView":
        """The view of a SampledTrajectory (its tau column as the torque; s = 0 where the file has none; without a
        qddd column, the rate of qdd, as `pathpacer check` takes it for a jerk)."""
        s = samples.s if samples.s is not None else np.zeros_like(samples.t)
        names = samples.joint_names or tuple(f"joint {j + 1}" for j in range(samples.n_joints))
        qddd = samples.qddd if samples.qddd is not None or samples.t.size < 2 else \
            np.gradient(np.asarray(samples.qdd, dtype=float), samples.t, axis=0)
        return cls(samples.t, s, Motion(samples.q, samples.qd, samples.qdd, qddd, s=s, torque=samples.tau),
                   tuple(names))

    def shade(self, ax, mask, label: str | None = None):
        """Shade the stretches of time where ``mask`` (M,) holds (the first one labelled ``label``)."""
        t = self.t
        for number, (start, stop) in enumerate(binding_spans(t, mask, MERGE_GAP * (t[-1] - t[0]))):
            ax.axvspan(start, max(stop, start + 1e-3 * (t[-1] - t[0])), color="C1", alpha=0.18, lw=0,
                       label=label if number == 0 else None)

    def side_legend(self, ax):
        """The panel's own legend, right of it (long entries wrapped)."""
        handles, labels = ax.get_legend_handles_labels()
        ax.legend(handles, [_wrapped(label) for label in labels], loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  fontsize=8, frameon=False, borderaxespad=0.0)

    def finish(self, ax, ylabel: str, title: str):
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.set_xlim(self.t[0], self.t[-1])
        ax.grid(alpha=0.3)
        ax.set_xlabel("time t [s]")


def binding_masks(samples, bounds, level: float = BINDING, view: PanelView | None = None) -> dict[str, np.ndarray]:
    """Per imposed limit, the samples (M,) where some joint (or component) is above ``level`` of it (limits the
    samples hold no values of, such as a torque without one, are left out); ``view``: the samples' PanelView, if
    made already."""
    view = view or PanelView.of(samples)
    masks = {}
    for name, limit in as_kinds(bounds).items():
        values = limit.values(view.motion)
        if values is not None:
            masks[name] = np.any(np.abs(limit.normalised(np.asarray(values, dtype=float), view.s)) > level, axis=1)
    return masks


def drawn_limits(samples, bounds, view: PanelView | None = None) -> dict:
    """The limits drawn over time, in the order of their panels: those whose components are the joints first
    (each joint quantity of the registry: its limit, or without one that quantity in its unit, when its kind
    draws it unlimited), then the others; only those the samples hold values of."""
    bounds = as_kinds(bounds)
    kinds = getattr(samples, "joint_kinds", None)
    candidates = {}
    for name, kind in JOINT_KINDS.items():
        if name in bounds or kind.drawn_unlimited:
            candidates[name] = bounds.get(name) or kind.unlimited(name, samples.n_joints, kinds, samples.joint_names)
    candidates.update(bounds)
    view = view or PanelView.of(samples)
    drawn = {name: limit for name, limit in candidates.items() if limit.values(view.motion) is not None}
    return dict(sorted(drawn.items(), key=lambda item: not item[1].shares_legend))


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
    view = PanelView.of(samples)
    drawn = drawn_limits(samples, bounds, view)
    count = len(drawn)
    fig, axes = plt.subplots(1 + count, 1, figsize=(FIGURE_WIDTH_IN, 3.0 * (1 + count)),
                             gridspec_kw={"height_ratios": [1.2] + [1] * count})
    ax = axes[0]
    s_dense = np.linspace(result.grid[0], result.grid[-1], 2000)
    z_max = float(np.max(result.z))
    speeds = [limit.short_label for limit in bounds.values() if limit.caps_z]
    if speeds:
        curve = combined_caps(bounds, AtPoints(result.trajectory.base_path.evaluate(s_dense)))
        ax.plot(s_dense, curve, color="0.35", lw=1.5, ls="--", label=f"speed-limit curve ({', '.join(speeds)})")
        z_max = max(z_max, float(np.min(curve)))
    profile = result.profile
    if getattr(profile, "kind", "") == "bspline":
        ax.plot(s_dense, result.trajectory.z_at(s_dense), color="C3", lw=1.8,
                label=f"planned z: cubic B-spline, {profile.basis.n_control} control points")
        ax.plot(result.grid, result.z, ls="none", color="C3", marker=".", ms=3,
                label=f"z at the {result.grid.size} grid points")
    else:
        ax.plot(result.grid, result.z, color="C3", lw=1.8, marker=".", ms=3,
                label=f"planned z: piecewise linear, {result.grid.size - 1} intervals")
    # one bar per limit along s, where some joint is above 99 % of it
    span = float(result.grid[-1] - result.grid[0])
    spare = iter(_SPARE_COLOURS * len(bounds))
    for row, (name, mask) in enumerate(binding_masks(samples, bounds, view=view).items()):
        bottom = 0.012 + 0.05 * row
        limit = bounds[name]
        colour = limit.colour or next(spare)
        spans = binding_spans(samples.s, mask, MERGE_GAP * span)
        for start, stop in spans:
            ax.axvspan(start, max(stop, start + 1e-3 * span), bottom, bottom + 0.04, color=colour, alpha=0.75, lw=0)
        label = (f"{limit.short_label} binds (> {100 * BINDING:g} %)" if spans
                 else f"{limit.short_label} never above {100 * BINDING:g} %")
        ax.plot([], [], color=colour, lw=6, alpha=0.75 if spans else 0.2, label=label)
    ax.set_ylim(0, 1.5 * z_max if z_max > 0 else 1.0)
    ax.set_xlim(result.grid[0], result.grid[-1])
    ax.set_xlabel("path parameter s [-]")
    ax.set_ylabel("z = ṡ² [1/s²]")
    ax.set_title("squared path speed along the path; bars: where each limit binds", fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    ax.legend(handles, [_wrapped(label) for label in labels], loc="upper left", bbox_to_anchor=(1.01, 1.0),
              fontsize=8, frameon=False, borderaxespad=0.0)
    ax.grid(alpha=0.3)
    shared = _draw(axes[1:], view, drawn)
    robot = result.trajectory.robot
    heading = title or (f"{robot.name if robot is not None else 'no robot'}: {result.method} method, grid "
                        f"{result.grid.size - 1} (rows: {result.row_rule}), duration {result.duration_s:.4f} s, "
                        f"dense check {'passed' if result.report.passed else 'FAILED'}")
    _finish(fig, shared, heading)   # the joints' legend, beside their panels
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
    require_path_parameter(as_kinds(bounds).values(), samples.s, "plot")
    view = PanelView.of(samples)
    drawn = drawn_limits(samples, bounds, view)
    fig, axes = plt.subplots(len(drawn), 1, figsize=(FIGURE_WIDTH_IN, 3.0 * len(drawn)), squeeze=False)
    shared = _draw(axes[:, 0], view, drawn)
    _finish(fig, shared, title or f"trajectory: duration {samples.duration_s:.4f} s, {samples.t.size} samples")
    return fig


def panel_quantities(samples, bounds) -> list[str]:
    """The limits (by name) drawn over time, in order: velocity, acceleration, jerk (only with a jerk limit),
    torque (only with torques in the samples), then the other limits (a frame point's …)."""
    return list(drawn_limits(samples, bounds))


def _draw(axes, view: PanelView, drawn: dict) -> list:
    """Each limit's panel on its axes; returns the axes whose curves share the joints' legend."""
    for ax, limit in zip(axes, drawn.values()):
        limit.panel(ax, view)
    return [ax for ax, limit in zip(axes, drawn.values()) if limit.shares_legend]


def _wrapped(label: str) -> str:
    """``label`` in lines of at most LEGEND_CHARACTERS (a number and its "%" kept together)."""
    return "\n".join(textwrap.fill(line.replace(" %", "\u00a0%"), LEGEND_CHARACTERS) for line in label.split("\n"))


def _finish(fig, time_axes, title):
    """Title, and the joints' legend (with the shading) right of the panels ``time_axes``, in as many columns
    as it needs to stay within their height: no legend covers a curve."""
    handles, labels = [], []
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
        fig.legend(handles, [_wrapped(label) for label in labels], loc="upper left",
                   bbox_to_anchor=(LEGEND_FROM + 0.01, top), ncol=columns, fontsize=8, frameon=False,
                   borderaxespad=0.0)
        if columns > 1:
            fig.set_figwidth(FIGURE_WIDTH_IN + (columns - 1) * 1.6)
            fig.subplots_adjust(right=LEGEND_FROM * FIGURE_WIDTH_IN / fig.get_figwidth())
            fig.legends[-1].set_bbox_to_anchor((fig.subplotpars.right + 0.01, top), transform=fig.transFigure)
