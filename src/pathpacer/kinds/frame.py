"""What the frame limit kinds share: one point of one frame (``FrameKinematics``), bounds that may vary
along the path (``PathBound``), components that are base axes or one norm."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInput
from .base import LimitKind

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class PathBound:
    """One limit of a frame along the path: its upper and lower bounds at any s, validated where evaluated.

    ``upper`` and ``lower``: numbers, (c,) arrays, or functions of s; ``components`` c values each (1 for a
    norm, 3 for axes); ``lower`` None for a norm (bounded by 0 below)."""

    what: str          # e.g. "linear speed of frame 'tool0'"
    unit: str
    components: int
    upper: object
    lower: object = None

    @property
    def varies(self) -> bool:
        """A function of s on either side (a constant bound does not need s)."""
        return callable(self.upper) or callable(self.lower)

    def at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) (M, c) at ``s`` (M,): upper > 0 > lower (inf where an axis is free; a norm's lower
        bound is −inf: a norm is never negative)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        upper = self._checked(self._evaluate(self.upper, s, ""), s, "upper", 1.0)
        if self.lower is not None:
            lower = self._checked(self._evaluate(self.lower, s, "lower bound of the "), s, "lower", -1.0)
        else:
            lower = -upper if self.components > 1 else np.full_like(upper, -np.inf)
        return lower, upper

    def _checked(self, values, s, side: str, sign: float) -> np.ndarray:
        bad = ~(sign * values > 0)  # NaN too
        if bad.any():
            i, j = np.argwhere(bad)[0]
            axis = f" along {AXES[j]}" if self.components == 3 else ""
            raise InvalidInput(f"frame limits: the {side} bound of the {self.what}{axis} is {values[i, j]:g} "
                               f"{self.unit} at s = {s[i]:.4g}; it must be {'> 0' if sign > 0 else '< 0'} so that "
                               f"standing still is allowed (inf leaves an axis free).")
        return values

    def _evaluate(self, value, s, label) -> np.ndarray:
        shape = (s.size, self.components)
        if callable(value):
            try:
                out = np.asarray(value(s), dtype=float)
            except Exception as err:  # noqa: BLE001 — the user's function: say whose it was
                raise InvalidInput(f"frame limits: the {label}{self.what}, a function of s, failed on an array "
                                   f"of {s.size} path parameters: {err!r}; it must take an array s and "
                                   f"return one value per s.") from err
            if out.ndim == 1 and out.size == s.size:
                out = out[:, None]
            try:
                return np.broadcast_to(out, shape).astype(float)
            except ValueError as err:
                raise InvalidInput(f"frame limits: the {label}{self.what}, a function of s, returned shape "
                                   f"{out.shape} for {s.size} values of s; return ({s.size},)" +
                                   (f" or ({s.size}, 3)" if self.components == 3 else "") + ".") from err
        return np.broadcast_to(np.asarray(value, dtype=float), shape).astype(float)




class FrameLimit(LimitKind):
    """A limit on one Cartesian quantity of the point of ``kinematics``; ``bound`` a PathBound.

    A kind registered in ``FRAME_KINDS`` is a field of ``FrameLimits`` (``field``; with ``axes`` also
    ``min_<field>``), the job key ``limits.frames[i].<field>`` (and ``limits.tool.<field>``), and with a
    ``spelling.flag`` a flag of the tool frame's limits; ``doc`` says what it limits, in FrameLimits' docstring."""

    field = ""         # its FrameLimits field, e.g. "linear_speed"
    axes = False       # per base axis (3 components) or a norm (1)
    doc = ""           # "‖v‖ of the point"
    derivatives = 2    # the highest path derivative of the point it needs (3: the jerk's)
    time_power = 1

    def __init__(self, kinematics, bound):
        self.kinematics, self.bound = kinematics, bound

    @property
    def varies_along_path(self) -> bool:
        return self.bound.varies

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

    @property
    def cli_flag(self) -> str | None:
        return self.spelling.flag if self.spelling is not None else None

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
