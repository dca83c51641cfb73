"""The paper's Table 1 and its smooth-trajectory experiment (Fig. 2), regenerated on this machine.

Table 1: for paths A–D and each N, the conventional approach (min-time SOCP, Clarabel) and the presented
one (max-speed LP over a piecewise-linear z, HiGHS): travel time t_T, computation time t_comp (median of
``repeats`` interleaved runs, each a whole ``plan``: dynamics, assembly, solve and dense check), and the
relative differences p_tT = (t_T,conv − t_T,pres)/t_T,conv and p_tcomp likewise (positive: the presented
approach is shorter / quicker). Added to the paper's: both row rules (the paper's midpoint rule, run with
``on_violation="raise"`` so that its raw optimum and its dense-check utilisation are reported as they
are, and the safe default) and the dense-check utilisation of every row.

Fig. 2: path A, N = 100: z*, z*' and z*'' over s for the piecewise-linear and the B-spline profile
(d = 3, 61 control points), against the velocity-limit curve, with and without jerk limits.
"""

from __future__ import annotations

import datetime as _dt
import json
import platform
import statistics
import time
from dataclasses import asdict, dataclass
from importlib import metadata
from pathlib import Path

import numpy as np

from . import paths, robots
from .errors import VerificationFailed
from .limits import Limits
from .planner import plan

METHODS = (("conventional", "socp"), ("presented", "linear"))
RULES = ("midpoint", "safe")


@dataclass(frozen=True)
class TableRow:
    path: str
    grid: int
    rule: str
    approach: str
    duration_s: float
    compute_time_s: float       # median over repeats
    worst_limit: str            # dense check: the most utilised limit …
    worst_joint: int
    worst_ratio: float          # … and its |value|/limit (> 1.001: the raw optimum breaks it between rows)
    passed: bool


# the paper's problems solved exactly: its LP by HiGHS (pathpacer's default for "linear", the reachability
# solver, reaches a slightly different optimum: docs/methods.md), its SOCP by Clarabel
PAPER_SOLVER = {"linear": "highs", "socp": "clarabel"}


def table_robot():
    """The Racer3 with its illustrative limits and Coulomb friction; viscous friction off, so that each
    approach is a single LP or SOCP as in the paper's table."""
    return robots.racer3().with_friction(viscous=0.0)


def _plan_once(path, robot, method, grid, rule):
    """The paper's midpoint rule as it is (its raw optimum, whatever the dense check says); the safe rule as
    pathpacer plans by default (repaired until the dense check passes)."""
    started = time.perf_counter()
    try:
        result = plan(path, robot=robot, method=method, grid=grid, row_rule=rule, solver=PAPER_SOLVER[method],
                      on_violation="raise" if rule == "midpoint" else "repair")
    except VerificationFailed as failed:
        result = failed.result
    return result, time.perf_counter() - started


def run_table(grids=(100, 200), repeats=5, names=paths.NAMES, progress=None) -> list[TableRow]:
    robot = table_robot()
    rows = []
    for name in names:
        path = paths.paper(name)
        for grid in grids:
            for rule in RULES:
                times = {approach: [] for approach, _ in METHODS}
                last = {}
                for round_index in range(repeats + 1):  # round 0 warms up; both approaches interleaved
                    for approach, method in METHODS:
                        result, elapsed = _plan_once(path, robot, method, grid, rule)
                        if round_index:
                            times[approach].append(elapsed)
                        last[approach] = result
                for approach, _ in METHODS:
                    worst = last[approach].report.worst
                    rows.append(TableRow(name, grid, rule, approach, last[approach].duration_s,
                                         statistics.median(times[approach]), worst.limit, worst.joint,
                                         worst.ratio, last[approach].report.passed))
                if progress:
                    progress(f"{name} N={grid} {rule}")
    return rows


@dataclass(frozen=True)
class SmoothRow:
    profile: str
    jerk_limited: bool
    duration_s: float
    compute_time_s: float
    scp_steps: int
    worst_jerk_ratio: float | None


def run_smooth(repeats=5, grid=100, control_points=61):
    """Path A: piecewise-linear vs B-spline z, without and with the Racer3's default jerk limit."""
    robot = table_robot()
    path = paths.paper("A")
    # the paper's B-spline z starts and stops at rest with z' free, a step of acceleration there
    free = dict(start_acceleration="free", end_acceleration="free")
    cases = (("piecewise-linear", False, dict(method="linear", solver=PAPER_SOLVER["linear"])),
             ("B-spline d=3", False, dict(method="bspline", limits=Limits(jerk=1e12), control_points=control_points,
                                          **free)),
             ("B-spline d=3", True, dict(method="bspline", control_points=control_points, **free)))
    rows, results = [], []
    for label, jerk, options in cases:
        times = []
        for round_index in range(repeats + 1):
            started = time.perf_counter()
            result = plan(path, robot=robot, grid=grid, **options)
            if round_index:
                times.append(time.perf_counter() - started)
        jerk_check = result.report.utilisation().get("jerk") if jerk else None
        rows.append(SmoothRow(label, jerk, result.duration_s, statistics.median(times), len(result.scp_history),
                              None if jerk_check is None else jerk_check.ratio))
        results.append(result)
    return rows, results


def draw_figure(results, file) -> Path:
    """Fig. 2 redrawn: z*, z*', z*'' over s for each profile, against the velocity-limit curve."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plot import velocity_limit_curve
    linear, smooth, jerk = results
    s = np.linspace(0, 1, 2001)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    curve = velocity_limit_curve(linear.trajectory.base_path, s, linear.limits["velocity"])
    axes[0].plot(s, curve, "k--", lw=1, label="velocity-limit curve")
    axes[0].plot(linear.grid, linear.z, "o", ms=3, mfc="none", color="C0", label="piecewise-linear z*")
    for result, colour, label in ((smooth, "C1", "B-spline z*"), (jerk, "C2", "B-spline z*, jerk-limited")):
        z, dz, d2z = result.trajectory.z_derivatives(s)  # along s (the plan's own parameter is stretched at rest)
        axes[0].plot(s, z, color=colour, label=label)
        axes[1].plot(s, dz, color=colour, label=label)
        axes[2].plot(s, d2z, color=colour, label=label)
    axes[1].step(linear.grid[:-1], np.diff(linear.z) / np.diff(linear.grid), where="post", color="C0",
                 label="piecewise-linear z*' (constant per interval)")
    axes[2].text(0.02, 0.95, "piecewise-linear z*'' is a train of pulses at the nodes (not drawn)",
                 transform=axes[2].transAxes, va="top", fontsize=8)
    top = 1.3 * max(float(np.max(linear.z)), float(np.max(smooth.trajectory.z_at(s))))
    axes[0].set_ylim(0, top)
    # z'' of a B-spline planned on a stretched parameter grows without bound towards the rest ends: scale to the rest
    inner = (s > 0.05) & (s < 0.95)
    bend = np.concatenate([result.trajectory.z_derivatives(s[inner])[2] for result in (smooth, jerk)])
    axes[2].set_ylim(1.3 * np.min(bend), 1.3 * np.max(bend))
    for ax, label in zip(axes, ("z* = ṡ² [1/s²]", "z*' [1/s²]", "z*'' [1/s²]")):
        ax.set_xlabel("path parameter s [-]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower center")
    fig.suptitle("Path A, N = 100: optimal squared path speed and its derivatives (the paper's Fig. 2, redrawn)")
    fig.tight_layout()
    file = Path(file)
    file.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(file, dpi=110)
    plt.close(fig)
    return file


def machine() -> str:
    versions = ", ".join(f"{p} {metadata.version(p)}" for p in ("numpy", "scipy", "highspy", "clarabel", "pin"))
    import os
    return (f"{platform.platform()}, {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs; "
            f"Python {platform.python_version()}; {versions}")


def markdown(table: list[TableRow], smooth: list[SmoothRow], repeats: int, command: str, figure: str | None,
             elapsed_s: float) -> str:
    lines = ["# The paper's Table 1, regenerated", "",
             f"Command: `{command}`  ",
             f"Date: {_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')}; run took {elapsed_s:.0f} s  ",
             f"Machine: {machine()}  ",
             f"Each t_comp is the median of {repeats} runs of a whole `plan` (dynamics, sparse assembly, solve, dense "
             "check), the two approaches interleaved; the machine is shared, so read the medians and the ratios.", "",
             "Robot: Racer3 (`pathpacer.robots.racer3()`, illustrative acceleration limits, Coulomb friction; viscous "
             "friction off, so that each approach is one LP or SOCP). Paths: `pathpacer.paths.paper(\"A\"…\"D\")`, "
             "see [paths.md](paths.md). 1) conventional: min-time SOCP (Clarabel); 2) presented: max-speed LP, "
             "piecewise-linear z (HiGHS). p_tT, p_tcomp: relative differences against 1), in % (positive: 2) is "
             "shorter / quicker). *check*: the dense check's most utilised limit (joint) and its ratio. With the "
             "paper's midpoint rule the raw optimum is reported as it is (a ratio above 100.1 % means it breaks "
             "that limit between its rows); with the safe rule, the plan as pathpacer returns it (repaired where "
             "the dense check failed, which the times include).", ""]
    for rule in RULES:
        title = "the paper's midpoint rule" if rule == "midpoint" else "the safe rule (pathpacer's default)"
        lines += [f"## Rows: {title}", "",
                  "| N | path | t_T 1) [s] | t_T 2) [s] | p_tT [%] | t_comp 1) [ms] | t_comp 2) [ms] | p_tcomp [%] "
                  "| check 1) | check 2) |", "|---:|---|---:|---:|---:|---:|---:|---:|---|---|"]
        for grid in sorted({r.grid for r in table}):
            for name in sorted({r.path for r in table}):
                pair = {r.approach: r for r in table if r.rule == rule and r.grid == grid and r.path == name}
                if len(pair) < 2:
                    continue
                conv, pres = pair["conventional"], pair["presented"]
                p_t = 100 * (conv.duration_s - pres.duration_s) / conv.duration_s
                p_c = 100 * (conv.compute_time_s - pres.compute_time_s) / conv.compute_time_s
                lines.append(f"| {grid} | {name} | {conv.duration_s:.4f} | {pres.duration_s:.4f} | {p_t:+.3f} | "
                             f"{1e3 * conv.compute_time_s:.1f} | {1e3 * pres.compute_time_s:.1f} | {p_c:.1f} | "
                             f"{_check(conv)} | {_check(pres)} |")
        lines.append("")
    lines += ["## Findings", ""] + _findings(table) + [""]
    lines += ["## Smooth trajectories on path A (N = 100, B-spline d = 3, 61 control points)", "",
              "| profile | jerk limit | t_T [s] | t_comp [ms] | SCP steps | jerk use |", "|---|---|---:|---:|---:|---:|"]
    for r in smooth:
        jerk = "–" if r.worst_jerk_ratio is None else f"{100 * r.worst_jerk_ratio:.2f} %"
        lines.append(f"| {r.profile} | {'Racer3 default' if r.jerk_limited else 'none'} | {r.duration_s:.4f} | "
                     f"{1e3 * r.compute_time_s:.1f} | {r.scp_steps} | {jerk} |")
    lines += ["", "Paper, for orientation (MATLAB/YALMIP/MOSEK on an i5-9500, its own robot limits): path A, N = 100: "
              "conventional 4.969 s, presented 0.490 s, t_T 0.429 s both; B-spline 0.899 s, t_T 0.427 s."]
    if figure:
        lines += ["", f"![Fig. 2 redrawn]({figure})"]
    return "\n".join(lines) + "\n"


def _findings(table: list[TableRow]) -> list[str]:
    out = []
    for rule in RULES:
        pairs = {}
        for r in table:
            if r.rule == rule:
                pairs.setdefault((r.path, r.grid), {})[r.approach] = r
        p_t = [abs(v["conventional"].duration_s - v["presented"].duration_s) / v["conventional"].duration_s
               for v in pairs.values()]
        p_c = [1 - v["presented"].compute_time_s / v["conventional"].compute_time_s for v in pairs.values()]
        worst = max(pairs.items(), key=lambda kv: abs(kv[1]["conventional"].duration_s - kv[1]["presented"].duration_s)
                    / kv[1]["conventional"].duration_s)[0]
        broken = sum(not r.passed for r in table if r.rule == rule)
        out.append(f"- {rule} rule: travel times agree to {100 * max(p_t):.3g} % at worst (path {worst[0]}, "
                   f"N = {worst[1]}); the presented approach takes {100 * min(p_c):.0f}–{100 * max(p_c):.0f} % less "
                   f"computation time; {broken} of {2 * len(pairs)} results break a limit between their rows "
                   f"on the dense check.")
    out.append("- The max-speed LP and the min-time SOCP are different problems that share their optimum when the "
               "feasible set has a pointwise-largest profile; on coarse grids with the midpoint rule they can differ "
               "(the paper notes there is no proof that they coincide). The safe rule's repaired results agree closely.")
    return out


def _check(row: TableRow) -> str:
    return f"{row.worst_limit} j{row.worst_joint} {100 * row.worst_ratio:.1f} %"


def fresh_folder(prefix: str) -> Path:
    """``prefix-<date-time>`` in the working directory, a name no earlier run used."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    folder, n = Path(f"{prefix}-{stamp}"), 1
    while folder.exists():
        folder, n = Path(f"{prefix}-{stamp}-{n}"), n + 1
    return folder


def write(out_md, out_json, figure, grids, repeats, command, progress=None) -> tuple[Path, Path | None]:
    started = time.perf_counter()
    table = run_table(grids, repeats, progress=progress)
    smooth, results = run_smooth(repeats)
    figure_ref = None
    out_md = Path(out_md)
    if figure:
        drawn = draw_figure(results, figure)
        figure_ref = str(drawn.resolve().relative_to(out_md.parent.resolve())) \
            if drawn.resolve().is_relative_to(out_md.parent.resolve()) else str(drawn)
    text = markdown(table, smooth, repeats, command, figure_ref, time.perf_counter() - started)
    out_md.parent.mkdir(parents=True, exist_ok=True)
    out_md.write_text(text, encoding="utf-8")
    if out_json:
        Path(out_json).write_text(json.dumps({"command": command, "machine": machine(), "repeats": repeats,
                                              "table": [asdict(r) for r in table],
                                              "smooth": [asdict(r) for r in smooth]}, indent=1), encoding="utf-8")
    return out_md, Path(out_json) if out_json else None
