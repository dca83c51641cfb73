"""The paper's four test paths for the Comau Racer3 (Marauli et al. 2023, Table 1), as joint paths.

    A  a joint path: quintic spline through five waypoints, moving all six joints (C⁴)
    B  an ISO 9283-style rectangle with blended corners in a diagonal plane of the largest cube in
       the Racer3's workspace, tool pointing down
    C  a meander: four lanes joined by U-turns, in the cube's horizontal mid-plane, tool pointing down
    D  a spatial curve: three arcs in changing planes through the cube, the tool turning 60° about
       the vertical on the way

B–D are paths of the flange frame ``ee_link`` (the TCP), turned into joint paths by ``pathpacer.ik``;
their s is proportional to the tool's arc length, and every junction is C⁴ (``pathpacer.taskspace``).
``paper(name)`` gives the JointPath (s ∈ [0, 1]); ``paper_path(name)`` the same with its geometry and
IK accuracy. The paper gives no coordinates for its paths (it refers to another article): these are
this project's, sized like the paper's; docs/paths.md shows and documents them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .errors import InvalidInput
from .ik import IKResult, solve_path
from .path import JointPath
from .robots import racer3
from .taskspace import PathBuilder, ToolOrientation, ToolPath, Turn

NAMES = ("A", "B", "C", "D")


def _constant(values) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


#: The largest axis-aligned cube in the Racer3's workspace for a downward-pointing tool, edge [m] and
#: centre [m] in the base frame (benchmarks/workspace_cube.py finds it; docs/paths.md says how).
CUBE_EDGE_M = 0.29
CUBE_CENTRE_M = _constant([0.40, 0.0, 0.37])
#: Tool pointing straight down: tool z along −z of the base, tool x along +x (a rotation matrix).
TOOL_DOWN = _constant(np.diag([1.0, -1.0, -1.0]))
#: Elbow up, wrist bent (q5 > 0): the IK of B–D starts from here and stays on its branch [rad].
SEED_Q = _constant([0.0, 0.5, -1.5, 0.0, 1.0, 0.0])

#: Path A: waypoints [rad], one row each, of a quintic spline whose q'', q''' vanish at both ends.
PATH_A_WAYPOINTS = _constant([
    [-0.9, 0.5, -1.3, -1.0, 0.6, -1.2],
    [-0.4, 0.9, -0.9, -0.3, 1.1, -0.4],
    [0.2, 1.1, -0.6, 0.4, 1.4, 0.5],
    [0.7, 0.8, -1.0, 0.9, 0.9, 1.1],
    [1.1, 0.5, -1.4, 0.5, 0.4, 1.6],
])
#: Path B: fraction of the plane's diagonal by which the corners lie inside the plane's corners
#: (ISO 9283: 10 %), and the corner blend distance [m] (where the blend leaves/rejoins each edge).
PATH_B_INSET = 0.1
PATH_B_BLEND_M = 0.09
#: Path C: lanes, straight length of each [m], and the U-turns joining them: 180° turns whose
#: curvature ramps up to 1/PATH_C_TURN_RADIUS_M and straight back down (no constant-curvature arc).
PATH_C_LANES = 4
PATH_C_LANE_M = 0.20
PATH_C_TURN_RADIUS_M = 0.04
#: Path D: start (offset from the cube's centre) [m] and direction; three arcs of radius
#: PATH_D_RADIUS_M [m], each (angle [rad], a vector toward which it bends), entered and left on
#: curvature ramps of PATH_D_RAMP_M [m]; the tool turns PATH_D_TOOL_TURN_DEG [°] about the vertical,
#: in proportion to the arc length.
PATH_D_START_OFFSET_M = _constant([-0.13, -0.02, -0.12])
PATH_D_DIRECTION = (0.0, 1.0, 0.45)
PATH_D_RADIUS_M = 0.11
PATH_D_RAMP_M = 0.10
PATH_D_TURNS = ((2.0, (1.0, 0.0, 0.0)), (2.0, (0.0, -1.0, 0.6)), (1.6, (-1.0, 0.0, 0.0)))
PATH_D_TOOL_TURN_DEG = 60.0


@dataclass(frozen=True, eq=False)
class PaperPath:
    """One of the paper's paths: ``joint_path`` (s ∈ [0, 1]); for B–D also the ``tool_path`` and the
    ``ik`` result it came from (accuracy, nodes). ``geometry``: the figures that define it [m, rad]."""

    name: str
    title: str
    joint_path: JointPath
    tool_path: ToolPath | None = None
    ik: IKResult | None = None
    geometry: dict = field(default_factory=dict)


def random_joint_path(robot, seed: int, n_waypoints: int = 5) -> JointPath:
    """A seeded random joint path for sweeps: the quintic spline (``JointPath.from_waypoints``) through
    ``n_waypoints`` waypoints drawn uniformly in the middle half of each joint's range of ``robot``, at most
    2 rad either side of its middle (a joint with many turns of range, like the Racer3's sixth, moves
    arm-sized)."""
    middle = 0.5 * (robot.position_lower + robot.position_upper)
    half = np.minimum(0.25 * (robot.position_upper - robot.position_lower), 2.0)
    rng = np.random.default_rng(seed)
    return JointPath.from_waypoints(middle + half * rng.uniform(-1, 1, size=(n_waypoints, robot.n_joints)))


def paper(name: str) -> JointPath:
    """The joint path of the paper's path ``name`` ("A", "B", "C" or "D") for the Racer3, s ∈ [0, 1]."""
    return paper_path(name).joint_path


def paper_path(name: str) -> PaperPath:
    """Path ``name`` with its geometry and, for B–D, the IK result (built once per process, then cached)."""
    key = str(name).strip().upper()
    if key not in NAMES:
        raise InvalidInput(f"paths.paper: unknown path {name!r}; the paper's paths are {', '.join(NAMES)}.")
    return _build(key)


@lru_cache(maxsize=None)
def _build(name: str) -> PaperPath:
    if name == "A":
        joint_path = JointPath.from_waypoints(PATH_A_WAYPOINTS, joint_names=list(racer3().joint_names))
        return PaperPath("A", "joint path through five waypoints (quintic spline)", joint_path,
                         geometry={"waypoints_rad": PATH_A_WAYPOINTS.tolist()})
    tool_path, title, geometry = {"B": _rectangle, "C": _meander, "D": _spatial_curve}[name]()
    result = solve_path(racer3(friction=False), tool_path, SEED_Q)
    return PaperPath(name, title, result.joint_path, tool_path, result,
                     {"length_m": tool_path.length_m, **geometry})


def cube_corners() -> np.ndarray:
    """The eight corners (8, 3) [m] of the workspace cube, x fastest: (−,−,−), (+,−,−), (−,+,−), …"""
    signs = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], dtype=float)
    return CUBE_CENTRE_M + 0.5 * CUBE_EDGE_M * signs


def rectangle_corners() -> np.ndarray:
    """Corners (4, 3) [m] of path B's rectangle, in order of travel.

    They lie in the cube's diagonal plane through its upper edge nearest the robot and its lower edge
    farthest from it (a rectangle a × a√2), each ``PATH_B_INSET`` of the plane's diagonal inside the
    plane's own corner, where ISO 9283 places its test points P2–P5."""
    h = 0.5 * CUBE_EDGE_M
    x, z = CUBE_CENTRE_M[0], CUBE_CENTRE_M[2]
    plane = np.array([[x - h, -h, z + h], [x - h, h, z + h], [x + h, h, z - h], [x + h, -h, z - h]])
    return plane + PATH_B_INSET * (plane[[2, 3, 0, 1]] - plane)


def _rectangle():
    corners = rectangle_corners()
    start = 0.5 * (corners[0] + corners[1])          # middle of the upper edge: no corner at the ends
    points = np.vstack([start, corners[1], corners[2], corners[3], corners[0], start])
    tool_path = ToolPath.polyline(points, PATH_B_BLEND_M, ToolOrientation(TOOL_DOWN))
    sides = [float(np.linalg.norm(corners[1] - corners[0])), float(np.linalg.norm(corners[2] - corners[1]))]
    return tool_path, "ISO 9283-style rectangle with blended corners in a diagonal plane of the workspace cube", {
        "cube_edge_m": CUBE_EDGE_M, "cube_centre_m": CUBE_CENTRE_M.tolist(), "corners_m": corners.tolist(),
        "sides_m": sides, "blend_m": PATH_B_BLEND_M, "start_m": start.tolist(), "tool_rotation": TOOL_DOWN.tolist()}


def _meander():
    radius, ramp = PATH_C_TURN_RADIUS_M, np.pi * PATH_C_TURN_RADIUS_M
    # the lanes lie as far apart as one U-turn carries the tool sideways
    spacing = float(Turn(np.zeros(3), [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], np.pi, radius, ramp).end_m[0])
    x0 = CUBE_CENTRE_M[0] - 0.5 * (PATH_C_LANES - 1) * spacing
    builder = PathBuilder([x0, -0.5 * PATH_C_LANE_M, CUBE_CENTRE_M[2]], [0.0, 1.0, 0.0])
    for lane in range(PATH_C_LANES):
        builder.line(PATH_C_LANE_M)
        if lane + 1 < PATH_C_LANES:
            builder.arc(radius, np.pi, [1.0, 0.0, 0.0], ramp)
    tool_path = builder.build(ToolOrientation(TOOL_DOWN))
    return tool_path, f"meander of {PATH_C_LANES} lanes in the horizontal mid-plane of the workspace cube", {
        "lanes": PATH_C_LANES, "lane_m": PATH_C_LANE_M, "spacing_m": spacing, "turn_radius_m": radius,
        "turn_ramp_m": ramp, "plane_z_m": float(CUBE_CENTRE_M[2]), "start_m": [x0, -0.5 * PATH_C_LANE_M,
                                                                               float(CUBE_CENTRE_M[2])],
        "tool_rotation": TOOL_DOWN.tolist()}


def _spatial_curve():
    start = CUBE_CENTRE_M + PATH_D_START_OFFSET_M
    builder = PathBuilder(start, PATH_D_DIRECTION)
    for angle, toward in PATH_D_TURNS:
        builder.arc(PATH_D_RADIUS_M, angle, toward, PATH_D_RAMP_M)
    orientation = ToolOrientation(TOOL_DOWN, axis=[0.0, 0.0, 1.0], angle_rad=np.radians(PATH_D_TOOL_TURN_DEG))
    tool_path = builder.build(orientation)
    return tool_path, (f"spatial curve: three arcs in changing planes, the tool turning {PATH_D_TOOL_TURN_DEG:g}° "
                       f"about the vertical"), {
        "start_m": start.tolist(), "start_direction": list(PATH_D_DIRECTION), "radius_m": PATH_D_RADIUS_M,
        "ramp_m": PATH_D_RAMP_M, "turns": [(a, list(t)) for a, t in PATH_D_TURNS],
        "end_m": tool_path(np.array([1.0]))[0].tolist(), "tool_rotation_start": TOOL_DOWN.tolist(),
        "tool_turn_deg": PATH_D_TOOL_TURN_DEG}
