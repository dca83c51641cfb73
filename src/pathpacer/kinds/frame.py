"""What the frame limit kinds share: one point of one frame (``FrameKinematics``), bounds that may vary
along the path (``frame_limits.PathBound``), components that are base axes or one norm."""

from __future__ import annotations

import numpy as np

from ..frame_limits import AXES
from .base import LimitKind


class FrameLimit(LimitKind):
    """A limit on one Cartesian quantity of the point of ``kinematics``; ``bound`` a PathBound."""

    field = ""         # its FrameLimits field, e.g. "linear_speed"
    axes = False       # per base axis (3 components) or a norm (1)
    time_power = 1

    def __init__(self, kinematics, bound):
        self.kinematics, self.bound = kinematics, bound

    @property
    def frame(self) -> str:
        return self.kinematics.frame if self.kinematics is not None else ""

    @property
    def where(self) -> str:
        """"frame 'tool0'", with the point when it is not the frame's origin."""
        point = getattr(self.kinematics, "point", np.zeros(3))
        at = f" at ({', '.join(f'{x:g}' for x in point)}) m" if np.any(point) else ""
        return f"frame {self.frame!r}{at}"

    @property
    def name(self) -> str:
        return f"{self.quantity} of {self.where}"

    @property
    def components(self) -> int:
        return 3 if self.axes else 1

    def label(self, j: int) -> str:
        return f"{self.where} along {AXES[j]}" if self.axes else self.where

    @property
    def short_label(self) -> str:
        return f"{self.quantity} ({self.frame})"

    def panel(self, ax, view) -> None:
        """The quantity over time in its unit, each component against its limit (dashed: it may vary along the
        path, so with s(t)), shaded where some component is above ``view.binding`` of it."""
        values = self.values(view.motion)
        lower, upper = self.bounds_at(view.s)
        ratio = self.ratio(values, view.s)
        view.shade(ax, np.any(ratio > view.binding, axis=1))
        several = values.shape[1] > 1
        for j in range(values.shape[1]):
            colour = f"C{j}" if several else "C3"
            ax.plot(view.t, values[:, j], lw=1.4, color=colour, label=f"along {AXES[j]}" if several else self.quantity)
            for side, bound in (("upper", upper[:, j]), ("lower", lower[:, j])):
                if np.isfinite(bound).all():
                    ax.plot(view.t, bound, lw=1.0, ls="--", color=colour if several else "k",
                            label=None if side == "lower" else f"limit along {AXES[j]}" if several else "limit")
        finite = [a[np.isfinite(a)] for a in (values, upper, lower)]
        top = max([float(np.max(a)) for a in finite if a.size] + [0.0])
        bottom = min([float(np.min(a)) for a in finite if a.size] + [0.0])
        ax.set_ylim(1.15 * bottom, 1.15 * top if top > 0 else 1.0)
        view.side_legend(ax)
        view.finish(ax, f"{self.quantity} [{self.unit}]", f"{self.name} [{self.unit}] against its limit (largest "
                    f"{100 * float(np.max(ratio)):.1f} % of it)")

    @property
    def job_key(self) -> str:
        return f"limits.frames[].{self.field}"

    def limits_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        return self.bound.at(s)

    def caps(self, at) -> np.ndarray | None:
        return self.caps_along(at.frame(self.kinematics)) if self.caps_z else None

    def blocks(self, at, quantity: int, *, cap_rows=None, **_):
        """The rows of ``rows_along`` at the points of ``at``: a speed's where ``cap_rows`` holds, others at all."""
        path = at.frame(self.kinematics)
        if not self.caps_z:
            return self.rows_along(path, quantity, np.arange(path.s.size))
        if cap_rows is None or not cap_rows.any():
            return []
        return self.rows_along(path, quantity, np.flatnonzero(cap_rows))

    def motion_of(self, motion):
        """The FrameMotion of the point along ``motion`` (a Motion, or a FrameMotion already)."""
        return motion.frame(self.kinematics) if hasattr(motion, "frame") else motion
