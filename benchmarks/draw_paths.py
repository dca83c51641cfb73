"""Draw the paper's paths A–D (``pathpacer.paths``) and write docs/paths.md with their geometry and where
each limit binds.

For each path: the tool path in 3-D (with the workspace cube; for A the flange's path by forward
kinematics), the joint path q(s), and the utilisation of velocity, acceleration and torque along s
(largest |value| / limit over the joints, on the dense check of the max-speed LP, N = 100) under the
Racer3's default limits and, unless ``--proposed-acceleration none``, under a proposed set of default
acceleration (and jerk) limits. Also the IK accuracy (and a check of q', q'', q''' against finite
differences of independently solved poses), LP vs SOCP durations, and the smooth-trajectory case
(B-spline z with jerk limits) on path A.

    .venv/bin/python benchmarks/draw_paths.py [--out docs/paths.md | --out-dir DIR] [--figures docs/figures]
        [--proposed-acceleration 100,100,90,120,120,180|none] [--proposed-jerk 8000,...]
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import platform
import shlex
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pathpacer as pp  # noqa: E402
from pathpacer import paths  # noqa: E402
from pathpacer.ik import IKOptions, frame_pose, solve_pose  # noqa: E402
from pathpacer.plot import binding_spans  # noqa: E402
from report_sections import add_out_arguments, report_file  # noqa: E402

GRID = 100
BINDS = 0.99
MERGE_GAP = 0.02
QUANTITIES = ("velocity", "acceleration", "torque")
COLOURS = {"velocity": "C0", "acceleration": "C2", "jerk": "C6", "torque": "C4"}
PAPER_T_T = {"A": 0.429, "B": 0.858, "C": 1.936, "D": 0.892}   # paper, Table 1, N = 100 (its own limits)
PROPOSED_ACCELERATION = "none"  # the proposed set became the default; give one to compare another
PROPOSED_JERK = "8000,8000,7200,9600,9600,14400"


# ------------------------------------------------------------------------------------------- analysis

@dataclasses.dataclass
class LimitSet:
    label: str
    robot: pp.Robot


def utilisation_along_s(result, robot):
    """Dense s (M,) and, per quantity, the largest |value| / limit over joints (M,) and the arg-max joint (M,)."""
    dense = result.profile.dense(10)
    s = dense.s.ravel()
    order = np.argsort(s, kind="stable")
    s, z, dz = s[order], dense.z.ravel()[order], dense.dz.ravel()[order]
    samples = result.trajectory.path.evaluate(s)
    values = {"velocity": samples.dq * np.sqrt(np.maximum(z, 0))[:, None],
              "acceleration": samples.ddq * z[:, None] + 0.5 * samples.dq * dz[:, None],
              "torque": robot.project(samples).torque(z, dz)}
    out = {}
    for name, value in values.items():
        if name in result.limits:
            ratio = result.limits[name].ratio(value)
            out[name] = (ratio.max(axis=1), ratio.argmax(axis=1) + 1)
    return s, out


def stretches(s, ratio, joint):
    """Binding stretches as text: 'j1 0.26–0.33, j3 0.52–0.55' (joints that bind within each stretch)."""
    parts = []
    for lo, hi in binding_spans(s, ratio >= BINDS, MERGE_GAP):
        inside = (s >= lo) & (s <= hi) & (ratio >= BINDS)
        joints = "/".join(f"j{j}" for j in np.unique(joint[inside]))
        parts.append(f"{joints} {lo:.3f}–{hi:.3f}" if hi - lo > 5e-4 else f"{joints} {lo:.3f}")
    return ", ".join(parts) if parts else "–"


def plan_pair(path, robot):
    lp = pp.plan(path, robot=robot, method="linear", grid=GRID)
    socp = pp.plan(path, robot=robot, method="socp", grid=GRID)
    return lp, socp


def derivative_check(entry, robot):
    """Largest error of q', q'', q''' of the IK joint path against Richardson-extrapolated central differences
    of poses solved independently (13 points, h = 2e-3 and 1e-3), relative to each derivative's largest value."""
    s = np.linspace(0.05, 0.95, 13)
    options = IKOptions(tolerance=1e-13)

    def solved(points):
        target = entry.tool_path.evaluate(points)
        return np.array([solve_pose(robot, p, r, entry.joint_path(x)[0], options)
                         for x, p, r in zip(points, target.position_m, target.rotation)])

    def estimates(h):
        q = [solved(s + m * h) for m in (-2, -1, 1, 2)]
        mid = solved(s)
        return ((q[2] - q[1]) / (2 * h), (q[2] - 2 * mid + q[1]) / h**2,
                (q[3] - 2 * q[2] + 2 * q[1] - q[0]) / (2 * h**3))
    coarse, fine = estimates(2e-3), estimates(1e-3)
    exact = entry.joint_path.evaluate(s)
    return [float(np.abs((4 * f - c) / 3 - e).max() / np.abs(e).max())
            for c, f, e in zip(coarse, fine, (exact.dq, exact.ddq, exact.dddq))]


# ------------------------------------------------------------------------------------------- figures

def cube_edges(ax):
    corners = paths.cube_corners()
    for i in range(8):
        for j in range(i + 1, 8):
            if np.sum(np.abs(corners[i] - corners[j]) > 1e-9) == 1:
                ax.plot(*np.c_[corners[i], corners[j]], color="0.6", lw=0.6, ls=":")


def draw(entry, tcp, analyses, file):
    n_util = len(analyses)
    fig = plt.figure(figsize=(13, 4.2 + 2.6 * n_util))
    grid = fig.add_gridspec(1 + n_util, 2, height_ratios=[1.6] + [1] * n_util, width_ratios=[1, 1.35])
    ax = fig.add_subplot(grid[0, 0], projection="3d")
    cube_edges(ax)
    ax.plot(*tcp.T, color="C3", lw=1.8)
    ax.scatter(*tcp[0], color="g", s=25, label="start")
    ax.scatter(*tcp[-1], color="k", s=25, marker="x", label="end")
    if entry.tool_path is not None:
        # a few tool axes (z, pointing down) to show the orientation
        samples = entry.tool_path.evaluate(np.linspace(0, 1, 9))
        for p, r in zip(samples.position_m, samples.rotation):
            ax.quiver(*p, *(0.04 * r[:, 0]), color="C1", lw=0.8)
            ax.quiver(*p, *(0.04 * r[:, 2]), color="C9", lw=0.8)
        ax.plot([], [], color="C1", label="tool x"), ax.plot([], [], color="C9", label="tool z")
    lo, hi = np.minimum(tcp.min(0), paths.cube_corners().min(0)), np.maximum(tcp.max(0), paths.cube_corners().max(0))
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2 + 0.02
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]"), ax.set_zlabel("z [m]")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("flange path (base frame); dotted: workspace cube", fontsize=9)

    ax = fig.add_subplot(grid[0, 1])
    s = np.linspace(0, 1, 2001)
    q = entry.joint_path(s)
    for j in range(q.shape[1]):
        ax.plot(s, q[:, j], lw=1.4, label=f"q{j + 1}")
    ax.set_xlabel("s [-]"), ax.set_ylabel("q [rad]"), ax.set_xlim(0, 1), ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=6, loc="upper center")
    ax.set_title("joint path q(s)", fontsize=9)

    for row, (label, (s_dense, util, lp)) in enumerate(analyses.items()):
        ax = fig.add_subplot(grid[1 + row, :])
        for name in QUANTITIES:
            if name in util:
                ax.plot(s_dense, util[name][0], color=COLOURS[name], lw=1.0, label=name)
        ax.axhline(BINDS, color="0.4", lw=0.6, ls="--")
        ax.set_ylim(0, 1.08), ax.set_xlim(0, 1), ax.grid(alpha=0.3)
        ax.set_xlabel("s [-]"), ax.set_ylabel("|value| / limit\n(largest joint)")
        ax.legend(fontsize=8, loc="lower right", ncol=3)
        ax.set_title(f"{label}: max-speed LP, N = {GRID}, duration {lp.duration_s:.4f} s", fontsize=9)
    fig.suptitle(f"path {entry.name}: {entry.title}", fontsize=11)
    fig.tight_layout()
    fig.savefig(file, dpi=90)
    plt.close(fig)


# ------------------------------------------------------------------------------------------- report

def fmt_point(p):
    return "(" + ", ".join(f"{x:.3f}" for x in p) + ")"


def geometry_lines(entry):
    g = entry.geometry
    if entry.name == "A":
        rows = ["| waypoint | " + " | ".join(f"q{j + 1} [rad]" for j in range(6)) + " |", "|---:|" + "---:|" * 6]
        rows += [f"| {i + 1} | " + " | ".join(f"{x:+.2f}" for x in w) + " |" for i, w in enumerate(g["waypoints_rad"])]
        return ["Quintic interpolating spline (`JointPath.from_waypoints`, s by joint-space chord length, q'' and "
                "q''' zero at both ends): C⁴, every joint moves. No task-space geometry; the 3-D view shows where "
                "the flange goes.", ""] + rows
    if entry.name == "B":
        return [f"- Plane: the workspace cube's diagonal plane through its upper edge nearest the robot "
                f"(x = {paths.CUBE_CENTRE_M[0] - paths.CUBE_EDGE_M / 2:.3f} m, z = "
                f"{paths.CUBE_CENTRE_M[2] + paths.CUBE_EDGE_M / 2:.3f} m) and its lower edge farthest from it "
                f"(x = {paths.CUBE_CENTRE_M[0] + paths.CUBE_EDGE_M / 2:.3f} m, z = "
                f"{paths.CUBE_CENTRE_M[2] - paths.CUBE_EDGE_M / 2:.3f} m): it falls 45° away from the robot, "
                f"a rectangle of a × a√2 = {paths.CUBE_EDGE_M:.3f} × {paths.CUBE_EDGE_M * np.sqrt(2):.3f} m.",
                f"- Rectangle: corners {paths.PATH_B_INSET:.0%} of the plane's diagonal in from its corners "
                f"(ISO 9283's P2–P5): {g['sides_m'][0]:.3f} m (along y) × {g['sides_m'][1]:.3f} m (down the "
                f"slope); corners " + ", ".join(fmt_point(c) for c in g["corners_m"]) + " m, in order of travel.",
                f"- Corners: C⁴ blends that leave each edge {g['blend_m']:.3f} m before the corner and rejoin "
                f"{g['blend_m']:.3f} m after it (smallest radius of curvature "
                f"{_min_radius(entry):.4f} m, at the blend's middle).",
                f"- Start and end: the middle of the upper edge, {fmt_point(g['start_m'])} m, once around "
                f"(+y first). Length {g['length_m']:.4f} m.",
                "- Tool: constant orientation, pointing straight down (tool z = −z, tool x = +x). With the tool "
                "vertical the wrist roll q4 stays 0 and q6 follows q1 (the two curves coincide in the plot)."]
    if entry.name == "C":
        return [f"- Plane: horizontal, z = {g['plane_z_m']:.3f} m (the cube's mid-plane), centred on the cube.",
                f"- {g['lanes']} lanes along y, {g['lane_m']:.3f} m straight each, {g['spacing_m']:.4f} m apart "
                f"(in x), starting at {fmt_point(g['start_m'])} m toward +y.",
                f"- U-turns: 180° turns whose curvature ramps up to 1/{g['turn_radius_m']:.3f} m and straight back "
                f"down (quintic smoothstep over {g['turn_ramp_m']:.4f} m each way, no arc in between); they bulge "
                f"{_bulge(entry):.3f} m beyond the lane ends, so the meander is "
                f"{_extent(entry)[0]:.3f} m × {_extent(entry)[1]:.3f} m (x × y), {_extent(entry)[1] - paths.CUBE_EDGE_M:.3f} m "
                f"wider than the cube in y. Length {g['length_m']:.4f} m.",
                "- Tool: constant orientation, pointing straight down (q4 stays 0, q6 follows q1)."]
    turns = "; ".join(f"{a:.2f} rad toward {fmt_point(t)}" for a, t in g["turns"])
    return [f"- Start {fmt_point(g['start_m'])} m, heading {fmt_point(g['start_direction'])} (normalised), "
            f"end {fmt_point(g['end_m'])} m.",
            f"- Three arcs of radius {g['radius_m']:.3f} m, each entered and left on C⁴ curvature ramps of "
            f"{g['ramp_m']:.3f} m; each bends in the plane of the current direction and a vector: {turns}. "
            f"The curvature vanishes only at the junctions, where the plane of bending changes: a spatial curve "
            f"(no plane holds it). Bounding box {fmt_point(_box(entry)[0])} – {fmt_point(_box(entry)[1])} m. Length "
            f"{g['length_m']:.4f} m.",
            f"- Tool: starts pointing down and turns {g['tool_turn_deg']:g}° about the vertical, in proportion to "
            f"the arc length (a constant angular rate per metre)."]


def _min_radius(entry):
    samples = entry.tool_path.evaluate(np.linspace(0, 1, 20001))
    kappa = np.linalg.norm(samples.ddp, axis=1) / entry.tool_path.length_m**2
    return 1 / kappa.max()


def _box(entry):
    p = entry.tool_path(np.linspace(0, 1, 4001))
    return p.min(0), p.max(0)


def _extent(entry):
    lo, hi = _box(entry)
    return hi[0] - lo[0], hi[1] - lo[1]


def _bulge(entry):
    return (_extent(entry)[1] - entry.geometry["lane_m"]) / 2


def report(args, results, ik_checks, smooth, elapsed, started):
    cmd = ".venv/bin/python benchmarks/draw_paths.py" + "".join(" " + shlex.quote(a) for a in sys.argv[1:])
    robot = pp.robots.racer3()
    L = ["# The paper's paths A–D for the Racer3", "",
         f"Generated by `{cmd}` on {started.isoformat(timespec='seconds')} ({elapsed:.0f} s; "
         f"{platform.platform()}, Python {platform.python_version()}, pathpacer {pp.__version__}). "
         "Re-run it after changing the paths or the Racer3's default limits.", "",
         "`pathpacer.paths.paper(name)` gives path A, B, C or D as a `JointPath` on s ∈ [0, 1]; "
         "`paper_path(name)` also gives the tool path, the IK result and the geometry. B–D are paths of the flange "
         "frame `ee_link` (the TCP; no tool offset) built with `pathpacer.taskspace` (lines, and turns whose "
         "curvature ramps up and down by a quintic smoothstep, so the path is C⁴ in arc length everywhere, junctions "
         "included; s is exactly proportional to arc length) and turned into joint paths by `pathpacer.ik` "
         "(damped least squares from `paths.SEED_Q`, one branch: elbow up, wrist bent; q', q'', q''' from the "
         "differential kinematics at nodes 2 mm apart; a piecewise degree-7 Hermite polynomial through them, so "
         "q''' is continuous). The paper gives no coordinates for its paths B–D (it refers to another article): "
         "these are pathpacer's own, sized like the paper's.", "",
         "## Summary", "",
         "| path | what | length | t_T, current defaults | " + ("t_T, proposed defaults | " if len(results[0][2]) > 1 else "")
         + "paper's t_T (its limits) |",
         "|---|---|---:|---:|" + ("---:|" if len(results[0][2]) > 1 else "") + "---:|"]
    for entry, _, analyses in results:
        length = f"{entry.tool_path.length_m:.3f} m" if entry.tool_path is not None else "–"
        times = " | ".join(f"{lp.duration_s:.4f} s" for (lp, _socp, _u) in analyses.values())
        L.append(f"| {entry.name} | {entry.title} | {length} | {times} | {PAPER_T_T[entry.name]:.3f} s |")
    L += ["", f"t_T: the max-speed LP at N = {GRID} (safe rows, dense check passed), `robot=racer3()` (friction "
          "on). The paper's figures come from its own limits and robot data and are for orientation only.", ""]
    L += ["## The workspace cube", "",
          f"ISO 9283 lays its test paths in the largest cube in the workspace. Here: edge a = {paths.CUBE_EDGE_M} m, "
          f"centre {fmt_point(paths.CUBE_CENTRE_M)} m (axis-aligned, in the base frame). Found by "
          "`benchmarks/workspace_cube.py` (about a minute): the largest edge, in 1 cm steps, for which some centre "
          "on a 1 cm grid in the x–z plane has every point of a 7 × 7 grid on each face reached with the tool "
          "pointing straight down, on the seed's branch, with the frame Jacobian's smallest singular value ≥ 0.05 "
          "and joints 1–5 at least 0.1 rad inside their ranges (|q4| ≤ 1 rad, no wrist flip). At a = 0.30 m no "
          "centre passes: the lower corner near the robot folds the elbow onto joint 3's limit (−2.704 rad) and "
          "nears the wrist singularity (q5 → 0), the upper far corner runs out of reach. A pointing-down tool is "
          "the usual test orientation (ISO 9283 leaves it to the user); the cube is smaller for other ones.", ""]
    labels = list(results[0][2].keys())
    for entry, tcp, analyses in results:
        L += [f"## Path {entry.name}: {entry.title}", "", f"![path {entry.name}](figures/path_{entry.name}.png)", ""]
        L += geometry_lines(entry) + [""]
        q = entry.joint_path(np.linspace(0, 1, 20001))
        lo, hi = robot.position_lower, robot.position_upper
        use = np.max(np.abs(q - (lo + hi) / 2) / ((hi - lo) / 2), axis=0)
        L.append("Joint travel [rad]: " + ", ".join(f"{x:.2f}" for x in q.max(0) - q.min(0)) + "; largest share of "
                 "each joint's range used (|q − centre| / half-range): " + ", ".join(f"{x:.2f}" for x in use) + ".")
        if entry.ik is not None:
            ik = entry.ik
            d1, d2, d3 = ik_checks[entry.name]
            L.append(f"IK: {ik.s_nodes.size} nodes; largest error of the joint path (forward kinematics at the nodes "
                     f"and 3 points inside each node interval) {ik.max_position_error_m:.1e} m and "
                     f"{ik.max_orientation_error_rad:.1e} rad (target 1e-6); smallest Jacobian singular value "
                     f"{ik.min_singular_value:.3f} at s = {ik.min_singular_value_s:.3f}. q', q'', q''' against "
                     f"Richardson-extrapolated central differences of independently solved poses (13 points): "
                     f"largest relative errors {d1:.1e}, {d2:.1e}, {d3:.1e}.")
        L += ["", "| limits | t_T LP [s] | t_T SOCP [s] | rel. diff. | velocity | acceleration | torque |",
              "|---|---:|---:|---:|---|---|---|"]
        for label, (lp, socp, (s_dense, util)) in analyses.items():
            cells = []
            for name in QUANTITIES:
                worst = lp.report.utilisation().get(name)
                if worst is None:
                    cells.append("–")
                    continue
                cells.append(f"{100 * worst.ratio:.1f} % (j{worst.joint}, s = {worst.s:.3f}); binds: "
                             f"{stretches(s_dense, *util[name])}")
            L.append(f"| {label} | {lp.duration_s:.4f} | {socp.duration_s:.4f} | "
                     f"{lp.duration_s / socp.duration_s - 1:+.1e} | " + " | ".join(cells) + " |")
        L.append("")
    L += ["Cells: the largest utilisation of the limit (joint, s) on the LP's dense check, then the stretches of s "
          f"where some joint is at ≥ {100 * BINDS:g} % of it (joints; stretches closer than {MERGE_GAP} in s "
          "merged: a piecewise-linear z touches a limit at the ends of each interval and dips between).", ""]
    if smooth:
        L += ["## Smooth trajectory on path A (B-spline z, jerk limits)", "",
              f"`pp.plan(paths.paper('A'), robot=..., method='bspline', grid={GRID})` (degree 3, 61 control points, "
              "the robot's default jerk limits imposed), against the LP on the same limits:", "",
              "| limits | t_T LP [s] | t_T B-spline [s] | velocity | acceleration | jerk | torque |",
              "|---|---:|---:|---:|---:|---:|---:|"]
        for label, (lp, spline) in smooth.items():
            u = spline.report.utilisation()
            L.append(f"| {label} | {lp.duration_s:.4f} | {spline.duration_s:.4f} | "
                     + " | ".join(f"{100 * u[n].ratio:.1f} % (j{u[n].joint})" if n in u else "–"
                                  for n in ("velocity", "acceleration", "jerk", "torque")) + " |")
        L.append("")
    L += ["## Your own task-space path", "",
          "```python",
          "import numpy as np",
          "import pathpacer as pp",
          "from pathpacer.taskspace import ToolPath, PathBuilder, ToolOrientation",
          "from pathpacer.ik import solve_path",
          "",
          "down = ToolOrientation(np.diag([1.0, -1.0, -1.0]))            # tool z pointing down, constant",
          "corners = [[0.30, -0.1, 0.30], [0.30, 0.1, 0.30], [0.45, 0.1, 0.30], [0.45, -0.1, 0.30]]",
          "square = ToolPath.polyline(corners + corners[:1], blend_m=0.04, orientation=down)",
          "# or: PathBuilder(start_m, direction).line(0.1).arc(radius_m=0.05, angle_rad=np.pi / 2,",
          "#          toward=[1, 0, 0], ramp_m=0.03).line(0.1).build(down)",
          "robot = pp.robots.racer3()",
          "ik = solve_path(robot, square, seed_q=[0.0, 0.5, -1.5, 0.0, 1.0, 0.0])   # raises OutOfReach,",
          "print(ik.summary())                                    # SingularPose, OutsideJointRange",
          "result = pp.plan(ik.joint_path, robot=robot)",
          "```", "",
          "`OutOfReach`, `SingularPose` and `OutsideJointRange` (in `pathpacer.ik`, subclasses of `InvalidInput`) "
          "carry `.s` and `.tcp_position_m` and say both in their message; a path that ends in a stretched arm is "
          "reported as leaving the workspace where it first does, one that only grazes a singularity where the "
          "Jacobian's smallest singular value falls below `IKOptions.min_singular_value` (0.01).", ""]
    L += ["## Limit sets", ""]
    for label in labels:
        L.append(f"- **{label}**: " + LIMIT_TEXT[label])
    L.append("")
    return "\n".join(L)


LIMIT_TEXT = {}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_out_arguments(parser, "paths.md")
    parser.add_argument("--figures", help="folder of the figures (default: figures/ beside the report; "
                                          "docs/figures with --out docs/paths.md)")
    parser.add_argument("--proposed-acceleration", default=PROPOSED_ACCELERATION,
                        help="comma-separated per-joint acceleration limits [rad/s²] to show beside the defaults, "
                             "or 'none'")
    parser.add_argument("--proposed-jerk", default=PROPOSED_JERK, help="per-joint jerk limits [rad/s³] of that set")
    args = parser.parse_args(argv)
    started = _dt.datetime.now().astimezone()
    t0 = time.perf_counter()
    default = pp.robots.racer3()
    sets = [LimitSet("current defaults", default)]
    LIMIT_TEXT["current defaults"] = (
        "`pp.robots.racer3()` as shipped: URDF velocity and effort limits, acceleration "
        f"{_list(default.acceleration_limit)} rad/s², jerk {_list(default.jerk_limit)} rad/s³ "
        "(`RACER3_*`), Coulomb and viscous friction on.")
    if args.proposed_acceleration.lower() != "none":
        acceleration = np.array([float(x) for x in args.proposed_acceleration.split(",")])
        jerk = np.array([float(x) for x in args.proposed_jerk.split(",")])
        proposed = dataclasses.replace(default, acceleration_limit=acceleration, jerk_limit=jerk, _pool=None)
        sets.append(LimitSet("proposed defaults", proposed))
        LIMIT_TEXT["proposed defaults"] = (
            f"the same with acceleration {_list(acceleration)} rad/s² and jerk {_list(jerk)} rad/s³, the values "
            "proposed for `RACER3_ACCELERATION_LIMIT` and `RACER3_JERK_LIMIT` so that velocity, acceleration and "
            "torque each bind somewhere on every path (and jerk too on the smooth trajectory of path A).")
    out = report_file(args, "paths.md")
    figures = Path(args.figures) if args.figures else out.parent / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    results, ik_checks, smooth = [], {}, {}
    for name in paths.NAMES:
        print(f"path {name} ...", file=sys.stderr, flush=True)
        entry = paths.paper_path(name)
        analyses = {}
        for limit_set in sets:
            lp, socp = plan_pair(entry.joint_path, limit_set.robot)
            analyses[limit_set.label] = (lp, socp, utilisation_along_s(lp, limit_set.robot))
        if entry.tool_path is not None:
            tcp = entry.tool_path(np.linspace(0, 1, 1500))
            ik_checks[name] = derivative_check(entry, default)
        else:
            tcp = frame_pose(default, entry.joint_path(np.linspace(0, 1, 1500)))[0]
            for limit_set in sets:
                smooth[limit_set.label] = (analyses[limit_set.label][0],
                                           pp.plan(entry.joint_path, robot=limit_set.robot, method="bspline",
                                                   grid=GRID))
        draw(entry, tcp, {label: (u[0], u[1], lp) for label, (lp, _socp, u) in analyses.items()},
             figures / f"path_{name}.png")
        results.append((entry, tcp, analyses))
    text = report(args, results, ik_checks, smooth, time.perf_counter() - t0, started)
    out.write_text(text, encoding="utf-8")
    print(text)
    print(f"wrote {out} and {figures}/path_[A-D].png", file=sys.stderr)
    return 0


def _list(values):
    return "(" + ", ".join(f"{x:g}" for x in values) + ")"


if __name__ == "__main__":
    sys.exit(main())
