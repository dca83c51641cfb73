"""A progress bar on stderr for long runs (many jobs, benchmark loops); silent for short ones.

``Progress(total)`` draws nothing until ``delay_s`` seconds have passed, so a single fast plan stays quiet;
on a terminal it redraws one line, elsewhere (a log file) it writes one line per step. ``enabled=None``
(the default) means "only on a terminal"; True forces it (``pathpacer plan --progress``), False silences it.

    for job in progress_iter(jobs, label="planning"):
        ...
"""

from __future__ import annotations

import sys
import time


class Progress:
    """``total`` steps; ``advance(detail)`` after each; ``close()`` (or a ``with`` block) at the end."""

    def __init__(self, total: int, label: str = "", stream=None, enabled: bool | None = None,
                 delay_s: float = 0.5, width: int = 28):
        self.total = max(int(total), 0)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        is_terminal = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = is_terminal if enabled is None else bool(enabled)
        self.redraw = is_terminal
        self.delay_s = float(delay_s)
        self.width = int(width)
        self.done = 0
        self.started = time.perf_counter()
        self.drawn = False

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def line(self, detail: str = "") -> str:
        """The bar as text: ``label [#####.....] 3/10 (30 %) 1.2 s detail``; without a total (0 steps: a run of
        unknown length, such as one plan), ``label 1.2 s detail``."""
        if not self.total:
            return f"{self.label + ' ' if self.label else ''}{time.perf_counter() - self.started:.1f} s {detail}".rstrip()
        fraction = self.done / self.total if self.total else 1.0
        filled = int(round(fraction * self.width))
        elapsed = time.perf_counter() - self.started
        text = (f"{self.label + ' ' if self.label else ''}[{'#' * filled}{'.' * (self.width - filled)}] "
                f"{self.done}/{self.total} ({100 * fraction:.0f} %) {elapsed:.1f} s")
        return f"{text} {detail}".rstrip()

    def advance(self, detail: str = "", steps: int = 1) -> None:
        self.done = min(self.done + steps, self.total)
        if not self.enabled or time.perf_counter() - self.started < self.delay_s:
            return
        if self.redraw:
            self.stream.write("\r\033[K" + self.line(detail))
        else:
            self.stream.write(self.line(detail) + "\n")
        self.stream.flush()
        self.drawn = True

    def status(self, detail: str) -> None:
        """Show ``detail`` (what the run does now) without counting a step."""
        self.advance(detail, steps=0)

    def close(self) -> None:
        if self.drawn and self.redraw:
            self.stream.write("\n")
            self.stream.flush()
        self.drawn = False


def progress_iter(items, label: str = "", stream=None, enabled: bool | None = None, delay_s: float = 0.5,
                  describe=str):
    """Yield ``items`` one by one, advancing a Progress after each (its detail: ``describe(item)``)."""
    items = list(items)
    with Progress(len(items), label, stream, enabled, delay_s) as bar:
        for item in items:
            yield item
            bar.advance(describe(item))
