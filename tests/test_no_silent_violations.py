"""Regression tests for the defect classes of issue 9 (a seeded sweep found plans that broke limits while their
own report passed, and errors of the wrong type); each test failed before its fix."""

import numpy as np
import pytest

import pathpacer as pp


# class 6: the problem reaches the solvers in a time unit of its own (z of order one)

@pytest.mark.parametrize("amplitude", [1e-4, 1e-6])
def test_socp_on_a_tiny_motion_matches_linear_and_rests_at_the_end(amplitude):
    robot = pp.robots.racer3()
    rng = np.random.default_rng(3)
    waypoints = np.array([0.3, 0.5, -0.8, 0.2, 0.6, 0.1]) + amplitude * rng.uniform(-1, 1, (4, 6))
    path = pp.JointPath.from_waypoints(waypoints)
    linear = pp.plan(path, robot=robot, method="linear", grid=100)
    socp = pp.plan(path, robot=robot, method="socp", grid=100)
    # before: socp 1.6x (1e-4 rad) and 250x (1e-6 rad) longer, solved to reduced accuracy, ṡ ≠ 0 at the end
    assert socp.duration_s == pytest.approx(linear.duration_s, rel=1e-5)
    assert socp.path_speed[-1] == 0.0 and socp.path_speed[0] == 0.0
    assert not any("reduced accuracy" in note for note in socp.notes)


# class 2: a cubic spline's q''' jumps at its knots: rows and the dense check sit on both sides of each

def _random_cubic_path(seed, bc_type):
    from scipy.interpolate import CubicSpline
    robot = pp.robots.racer3()
    rng = np.random.default_rng(seed)
    middle = 0.5 * (robot.position_lower + robot.position_upper)
    half = np.minimum(0.25 * (robot.position_upper - robot.position_lower), 2.0)
    m = int(rng.integers(4, 8))
    waypoints = middle + half * rng.uniform(-1, 1, (m, 6))
    x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.05, 1.0, m - 1))])
    return pp.JointPath(CubicSpline(x, waypoints, bc_type=bc_type)), rng


@pytest.mark.parametrize("seed, bc_type, method", [(51, "natural", "linear"), (41, "not-a-knot", "bspline")])
def test_limits_hold_on_both_sides_of_every_knot_of_a_cubic_path(seed, bc_type, method):
    robot = pp.robots.racer3()
    path, rng = _random_cubic_path(seed, bc_type)
    grid = int(rng.integers(20, 60))
    limits = pp.Limits(acceleration=0.5 * robot.acceleration_limit)
    result = pp.plan(path, limits, robot=robot, method=method, grid=grid)
    knots = path.corners()
    assert knots.size >= 2
    s = np.clip(np.concatenate([knots - 1e-9, knots + 1e-9]), 0.0, 1.0)
    # the profile is one along the planned parameter (a stretched σ where a jerk-limited plan comes to rest)
    planned, grid_x = result.path, result.profile.grid
    x = planned.stretch.parameter(s) if hasattr(planned, "stretch") else s
    k = np.clip(np.searchsorted(grid_x, x, side="right") - 1, 0, grid_x.size - 2)
    at = result.profile.at_points(k, (x - grid_x[k]) / np.diff(grid_x)[k], with_time=False)
    samples = planned.evaluate(x)
    acceleration = samples.ddq * at.z[:, None] + 0.5 * samples.dq * at.dz[:, None]
    # before: 100.11 % (seed 51) and 100.17 % (seed 41) at a knot, with the plan's own report passed
    assert np.max(np.abs(acceleration) / limits.acceleration) <= 1 + 1e-3


def test_a_spline_segment_far_shorter_than_the_path_is_refused():
    from scipy.interpolate import CubicSpline
    waypoints = np.array([[0.0, 0.0], [0.5, 0.2], [0.5 + 1e-9, 0.2], [1.0, -0.3]])
    with pytest.raises(pp.InvalidInput, match="segment 2"):
        pp.JointPath(CubicSpline([0.0, 1.0, 1.0 + 1e-7, 2.0], waypoints))


# class 8: near-duplicate waypoints

def test_near_duplicate_waypoints_are_refused_with_the_rows_named():
    waypoints = np.array([[0.1, -1.7, 0.4], [0.9, 2.1, -0.3], [0.9 + 2.7e-10, 2.1, -0.3], [1.5, 0.2, 0.8]])
    # before: a quintic reaching |q| in the thousands of rad through these, planned as a motion of hours
    with pytest.raises(pp.InvalidInput, match="waypoints 2 and 3 are only 2.7e-10 rad apart"):
        pp.JointPath.from_waypoints(waypoints)
    # apart by a millionth of the path or more, they stay a path
    waypoints[2, 0] = 0.9 + 1e-4
    path = pp.JointPath.from_waypoints(waypoints)
    assert np.abs(path(np.linspace(0, 1, 2001))).max() < 3.0


# class 3: one Coulomb-friction convention at rest samples, in the planner and in `pathpacer check`

def test_pathpacer_check_passes_pathpacers_own_plan_at_its_rest_samples(tmp_path):
    from pathpacer.check import check_samples, passed
    robot = pp.robots.racer3()
    waypoints = np.array([[0, 0, 0, 0, 0, 0], [0.3, -0.2, 0.2, 0.3, 0.1, 0.2], [0.6, 0.1, -0.2, 0.5, 0.3, 0.4]])
    result = pp.plan(pp.JointPath.from_waypoints(waypoints), robot=robot)
    assert result.report.utilisation()["torque"].ratio > 0.999  # torque binds
    result.sample(0.001).save(tmp_path / "plan.csv")
    samples = pp.SampledTrajectory.load(tmp_path / "plan.csv")
    findings = check_samples(samples, robot, robot.limits().replace(jerk=None, min_jerk=None))
    torque = next(f for f in findings if f.name == "torque")
    # before: 101.9 % on joint 2 at the rest sample at the end (friction taken as sign(q̇) = 0 there)
    assert passed(findings) and torque.ratio <= 1 + 1e-3


# class 4: Infeasible.excess works when applied

def _raised(limits, robot, quantity, joint, amount):
    effective = limits.merged_over(robot.limits().replace(jerk=None, min_jerk=None))
    bounds = effective.bounds(robot.n_joints)[quantity]
    upper, lower = bounds.upper.copy(), bounds.lower.copy()
    upper[joint - 1] += amount
    lower[joint - 1] -= amount
    return effective.replace(**{quantity: upper, "min_" + quantity: lower})


def test_raising_the_named_limit_by_its_excess_makes_the_job_plan_or_fail_elsewhere():
    robot = pp.robots.racer3()
    failures, infeasible = [], 0
    for seed in range(16):
        rng = np.random.default_rng(seed)
        path = pp.paths.random_joint_path(robot, seed, int(rng.integers(3, 6)))
        share = rng.uniform(0.05, 0.35, size=6)
        limits = pp.Limits(torque=share * robot.effort_limit, acceleration=rng.uniform(0.3, 1.0) * robot.acceleration_limit)
        method = ("linear", "bspline")[seed % 2]
        kwargs = dict(robot=robot, method=method, grid=int(rng.integers(20, 60)))
        if method == "bspline":
            limits = limits.replace(jerk=0.5 * robot.jerk_limit)
        try:
            pp.plan(path, limits, **kwargs)
            continue
        except pp.Infeasible as err:
            first = err
        infeasible += 1
        assert first.excess is not None and first.excess > 0, str(first)
        try:
            pp.plan(path, _raised(limits, robot, first.limit, first.joint, 1.02 * first.excess), **kwargs)
        except pp.Infeasible as again:
            if (again.limit, again.joint) == (first.limit, first.joint):
                failures.append((seed, str(first)[:120], str(again)[:120]))
    assert infeasible >= 8
    # before: "the limit must rise by 0 N·m" (the culprit's rows were relaxed without the others) and raises
    # that left the job infeasible on the same limit and joint
    assert not failures


# class 5 (b): SolverFailed with HiGHS status "Unknown" on infeasible B-spline LPs

def test_a_tiny_fast_motion_is_scaled_by_what_its_acceleration_limit_lets_it_reach():
    from scipy.interpolate import CubicSpline
    from pathpacer.scaling import time_unit
    robot = pp.robots.racer3()
    rng = np.random.default_rng(1)
    q0 = 0.5 * (robot.position_lower + robot.position_upper) + rng.uniform(-0.5, 0.5, 6)
    d = rng.uniform(-1, 1, 6) * 10 ** rng.uniform(-6, -4)   # a straight motion of 1e-6 … 1e-4 rad
    path = pp.JointPath(CubicSpline([0.0, 1.0], np.array([q0, q0 + d]), bc_type="natural"))
    share = rng.uniform(0.1, 0.5)
    velocity = share * robot.velocity_limit
    limits = pp.Limits(velocity=velocity, acceleration=share * robot.acceleration_limit)
    samples = path.evaluate(np.linspace(0.0, 1.0, 51))
    reach = np.min(limits.acceleration / np.abs(d))       # z from rest over half the path: ½ q' z' ≤ A
    unit = time_unit(samples, limits.bounds(6))
    # before: the unit made the velocity caps (10⁴ times above this) of order one
    assert 0.5 <= unit.z(reach) <= 2.0
    end_speed = float(rng.uniform(0.1, 0.5) * np.min(velocity / np.abs(d)))   # reaching the end at speed
    # before: SolverFailed "HiGHS could not solve the bspline problem (solver_error: Unknown)"
    with pytest.raises(pp.Infeasible) as error:
        pp.plan(path, limits, robot=robot, method="bspline", grid=int(rng.integers(20, 60)), end_speed=end_speed)
    assert error.value.limit == "acceleration" and error.value.excess > 0
    assert "the largest end_speed the limits allow is" in str(error.value)


def test_an_infeasible_bspline_lp_that_the_dual_simplex_leaves_unanswered_is_explained():
    robot = pp.robots.planar2()
    path = pp.JointPath.from_waypoints(np.array([[1.361684253781228, -0.10695425534007975],
                                                 [0.5923157140594187, 1.2028169248648024],
                                                 [1.2055196503456425, -0.6955330143600257]]))
    limits = pp.Limits(velocity=[2.8721608287972407, 3.829547771729654],
                       acceleration=[2.603494595979259, 2.408481074694141],
                       torque=[15.008456764637016, 6.25352365193209])
    # before: the live model's dual simplex ended in "Unknown" (SolverFailed); fixed by issue 14's fallbacks
    with pytest.raises(pp.Infeasible) as error:
        pp.plan(path, limits, robot=robot, method="bspline", grid=43, start_speed=0.6299723249238773,
                end_speed=0.6591525834234162)
    assert error.value.limit == "acceleration" and error.value.joint == 2


# class 5 (a): coarse-grid stalls of the max-∫z LP (an Infeasible on a feasible job, or a motion of days)

def test_a_coarse_grid_where_the_lp_crawls_is_refined_there():
    robot = pp.robots.racer3()
    waypoints = np.array([[0.780445, 0.588616, -1.005177, 0.901401, -0.239134, 0.758581],
                          [0.286045, -0.445903, -0.125132, -0.455235, 0.660077, 0.448271],
                          [0.216665, 1.006831, 0.165447, 1.147684, -0.706345, -0.232785],
                          [0.304880, 0.517442, -0.045961, -0.158030, 0.624684, -0.743378],
                          [0.389879, 0.417193, -0.930891, 1.229075, -0.697440, -0.213640],
                          [0.792046, 0.084017, -1.128025, 0.109199, -0.748143, -1.244426]])
    path = pp.JointPath.from_waypoints(waypoints)
    limits = pp.Limits(velocity=[0.3841, 0.39285, 0.43652, 0.5238, 0.5238, 0.7857],
                       acceleration=[4.5009, 15.115, 9.9084, 11.612, 6.8096, 13.825])
    socp = pp.plan(path, limits, robot=robot, method="socp", grid=20)
    linear = pp.plan(path, limits, robot=robot, grid=20)
    # before: 635 700 s (z ≈ 1e-11 at the node before the rest end: the LP traded it for its neighbour's z)
    assert linear.duration_s < 1.2 * socp.duration_s
    assert linear.grid.size - 1 > 20 and any("refined on s in [0.9500, 1.0000]" in note for note in linear.notes)


def test_a_stall_of_the_exact_lp_next_to_a_rest_end_is_refined_away():
    from scipy.interpolate import CubicSpline
    robot = pp.robots.racer3(friction=False)
    waypoints = np.array([[-0.704328, 0.677016, 0.230255, -0.844053, 0.941095, -0.474267],
                          [1.211312, -0.391895, 0.173726, 0.109048, 0.542748, -0.319188],
                          [-0.945461, 0.193384, -0.142850, -0.478886, -0.010104, 0.810458],
                          [-0.295314, 0.073746, 0.095291, -0.617526, 0.915488, -1.294921],
                          [-1.187723, 0.737607, -0.214523, -0.913422, -0.271444, -0.269850],
                          [-0.379100, -0.505041, -1.440891, -0.537356, 0.659541, -0.573663],
                          [-0.161728, -0.105296, -0.078832, 1.354788, -0.858323, 0.395767]])
    x = [0.0, 2.430345, 5.080223, 7.489015, 9.458842, 11.650299, 14.631266]
    path = pp.JointPath(CubicSpline(x, waypoints, bc_type="not-a-knot"))
    limits = pp.Limits(velocity=[3.5566, 3.6376, 4.0420, 4.8502, 4.8502, 7.2753],
                       acceleration=[104.75, 104.75, 94.277, 125.70, 125.70, 188.55],
                       torque=[195.46, 230.41, 95.787, 44.010, 29.772, 23.299])
    socp = pp.plan(path, limits, robot=robot, method="socp", grid=21)
    # before: Infeasible "the limits force the path speed to zero on s in [0.0000, 0.0476]"
    linear = pp.plan(path, limits, robot=robot, grid=21, solver="highs")
    assert linear.duration_s < 1.2 * socp.duration_s


def test_a_stall_the_limits_force_names_the_limit_and_its_raise_plans():
    robot = pp.robots.racer3(friction=False)
    q0 = np.array([0.0, 0.4, -0.3, 0.0, 0.5, 0.0])
    # only the base turns: joint 2 holds gravity alone, and the centrifugal torque of the turn adds to it
    path = pp.JointPath.from_waypoints(q0 + np.outer([0.0, 0.8, 1.6], [1, 0, 0, 0, 0, 0]))
    gravity = robot.project(path.evaluate(np.array([0.0]))).c[0, 1]
    torque = np.array(robot.effort_limit, dtype=float)
    torque[1] = abs(gravity)
    with pytest.raises(pp.Infeasible) as error:
        pp.plan(path, pp.Limits(torque=torque), robot=robot, grid=50)
    # before: "the limits force the path speed to zero …; check the torque limits against gravity there" (no
    # limit named); now refined 4 times, then the diagnosis of what keeps the path from moving
    assert (error.value.limit, error.value.joint) == ("torque", 2) and error.value.excess > 0
    assert "force the path speed to zero on s in [0.0000, 1.0000]" in str(error.value)
    torque[1] += 1.02 * error.value.excess
    assert pp.plan(path, pp.Limits(torque=torque), robot=robot, grid=50).duration_s > 0


# the dense check where a piecewise-linear z falls steeply across an interval (|q'| √z bends sharply there)

def test_the_velocity_holds_between_check_points_where_z_falls_steeply():
    robot = pp.robots.planar2()
    waypoints = np.array([[-1.278759, 1.078115], [0.832296, -0.149135], [-0.641487, -0.989724],
                          [-0.494700, -0.456989], [-0.727497, 0.586771], [0.373529, -0.841177],
                          [0.034174, -0.247433]])
    path = pp.JointPath.from_waypoints(waypoints)
    limits = pp.Limits(velocity=[0.168446, 0.224595], acceleration=[10.233637, 15.350455])
    result = pp.plan(path, limits, robot=robot, grid=270, end_speed=0.0037486)
    s = np.linspace(0.0, 1.0, 1_000_001)
    k = np.clip(np.searchsorted(result.grid, s, side="right") - 1, 0, result.grid.size - 2)
    at = result.profile.at_points(k, (s - result.grid[k]) / np.diff(result.grid)[k], with_time=False)
    velocity = path.evaluate(s).dq * np.sqrt(at.z)[:, None]
    # before: 100.52 % on joint 2 at s = 0.7042, next to a node where z had fallen to 1e-13, with the check passed
    assert np.max(np.abs(velocity) / limits.velocity) <= 1 + 1e-3


def test_the_velocity_holds_inside_an_interval_across_which_z_triples():
    # sweep seed 3599: z rose from 0.012 to 0.038 across one interval of a socp plan at N = 322; the parabola
    # through the interval's three check points peaked at 99.6 %, the velocity between them reached 100.26 %
    robot = pp.robots.planar2()
    waypoints = np.array([[-1.244008501499154, 1.0582367144461295], [1.075700382842213, 0.8494797307131127],
                          [-1.212368840048269, -0.17135515343647875], [1.0012542568408185, -0.39992223068860383],
                          [0.9677946251899776, 1.3011500034779393], [-0.4942779961985204, -0.6762840676138059],
                          [-1.2384371023972442, 0.1871839008196849]])
    path = pp.JointPath.from_waypoints(waypoints)
    limits = pp.Limits(velocity=[0.16676277484238305, 0.22235036645651074],
                       acceleration=[22.215564391873983, 33.323346587810974])
    result = pp.plan(path, limits, robot=robot, method="socp", grid=322)
    s = np.linspace(0.0, 1.0, 1_000_001)
    k = np.clip(np.searchsorted(result.grid, s, side="right") - 1, 0, result.grid.size - 2)
    at = result.profile.at_points(k, (s - result.grid[k]) / np.diff(result.grid)[k], with_time=False)
    velocity = path.evaluate(s).dq * np.sqrt(at.z)[:, None]
    assert np.max(np.abs(velocity) / limits.velocity) <= 1 + 1e-3


def test_the_acceleration_holds_inside_a_spline_segment_shorter_than_the_check_spacing():
    from scipy.interpolate import CubicSpline
    robot = pp.robots.racer3(friction=False)
    waypoints = np.array([[1.290149, 0.894888, 1.173629, 0.455122, 1.066940, -0.134294],
                          [1.290163, 0.894873, 1.173680, 0.455155, 1.066933, -0.134264],
                          [-0.545883, 1.001317, -0.128507, -0.371300, -0.772414, -0.421977],
                          [-1.324994, 0.257082, 0.569444, -0.453587, 0.012648, -0.045670]])
    # a clamped cubic whose first segment is 1.6e-5 of the path long, inside the first of 435 intervals
    path = pp.JointPath(CubicSpline([0.0, 7.535e-05, 3.102469, 4.692124], waypoints, bc_type="clamped"))
    result = pp.plan(path, pp.Limits(velocity=0.35, acceleration=1.33), robot=robot, grid=435)
    s = np.concatenate([np.linspace(0.0, 2e-4, 200001), np.linspace(0.0, 1.0, 200001)])
    k = np.clip(np.searchsorted(result.grid, s, side="right") - 1, 0, result.grid.size - 2)
    at = result.profile.at_points(k, (s - result.grid[k]) / np.diff(result.grid)[k], with_time=False)
    samples = path.evaluate(s)
    acceleration = samples.ddq * at.z[:, None] + 0.5 * samples.dq * at.dz[:, None]
    # before: 180 % at s = 9.6e-6, between the segment's ends (the only check points on it), the check passed
    assert np.max(np.abs(acceleration)) / 1.33 <= 1 + 1e-3


def test_a_bspline_profile_that_stops_on_a_coarse_grid_is_refined_there():
    from scipy.interpolate import CubicSpline
    robot = pp.robots.planar2()
    waypoints = np.array([[1.160958, -1.322982], [-0.057827, -0.099177], [-0.234505, 1.166968],
                          [0.122731, 0.502200], [-0.058784, 1.042886], [0.209596, 1.100682], [-1.375209, -1.201990]])
    x = [0.0, 39.762547, 46.036649, 79.526463, 104.232891, 114.577364, 149.589812]
    path = pp.JointPath(CubicSpline(x, waypoints, bc_type="clamped"))
    limits = pp.Limits(velocity=[0.305612, 0.407483], acceleration=[13.433152, 20.149728], torque=[18.800579, 7.833574])
    # before: "the max-∫z profile stops on s in [0.9073, 0.9500] …" (SolverFailed), or earlier an Infeasible
    # naming no limit; a plan exists (N = 400: 23.2 s)
    result = pp.plan(path, limits, robot=robot, method="bspline", grid=24)
    assert result.grid.size - 1 > 24 and result.duration_s < 40.0


def test_a_stop_the_limits_do_not_force_names_a_method_that_plans_and_it_does(monkeypatch):
    import pathpacer.planner as planner
    from scipy.interpolate import CubicSpline
    monkeypatch.setattr(planner, "MAX_REFINEMENTS", 0)  # the grid of the test above, left as it is
    robot = pp.robots.racer3(friction=False)
    waypoints = np.array([[-0.704328, 0.677016, 0.230255, -0.844053, 0.941095, -0.474267],
                          [1.211312, -0.391895, 0.173726, 0.109048, 0.542748, -0.319188],
                          [-0.945461, 0.193384, -0.142850, -0.478886, -0.010104, 0.810458],
                          [-0.295314, 0.073746, 0.095291, -0.617526, 0.915488, -1.294921],
                          [-1.187723, 0.737607, -0.214523, -0.913422, -0.271444, -0.269850],
                          [-0.379100, -0.505041, -1.440891, -0.537356, 0.659541, -0.573663],
                          [-0.161728, -0.105296, -0.078832, 1.354788, -0.858323, 0.395767]])
    x = [0.0, 2.430345, 5.080223, 7.489015, 9.458842, 11.650299, 14.631266]
    path = pp.JointPath(CubicSpline(x, waypoints, bc_type="not-a-knot"))
    limits = pp.Limits(velocity=[3.5566, 3.6376, 4.0420, 4.8502, 4.8502, 7.2753],
                       acceleration=[104.75, 104.75, 94.277, 125.70, 125.70, 188.55],
                       torque=[195.46, 230.41, 95.787, 44.010, 29.772, 23.299])
    with pytest.raises(pp.SolverFailed, match=r"although the limits let the path move there.*method 'socp' plans it"):
        pp.plan(path, limits, robot=robot, grid=21, solver="highs")
    assert pp.plan(path, limits, robot=robot, grid=21, method="socp").duration_s > 0   # the advice works


def test_socp_plans_a_path_that_nearly_stops_between_near_duplicate_waypoints():
    from scipy.interpolate import CubicSpline
    robot = pp.robots.racer3(friction=False)
    waypoints = np.array([[1.13267, -0.382954, 1.029855, -0.682913, 0.782209, -0.529449],
                          [0.845091, -1.073749, 0.139376, 0.718264, 0.347373, 0.319108],
                          [-0.100759, 1.122225, -0.103286, -1.210660, 0.718645, -1.378791],
                          [0.931646, -0.320744, 0.790924, -0.209020, -0.894710, -1.391203],
                          [-0.674863, -0.322785, -0.855065, 0.300370, -1.244135, 0.905920],
                          [-0.956806, 0.514034, -0.491333, -1.140610, -0.336939, -1.156041],
                          [0.175805, 1.289879, 1.344248, 0.573045, -0.133124, 0.170133]])
    waypoints = np.vstack([waypoints, waypoints[-1] + 1e-9])  # the last knot span barely moves: q' ≈ 0 there
    path = pp.JointPath(CubicSpline(np.linspace(0.0, 48.16, 8), waypoints, bc_type="clamped"))
    limits = pp.Limits(velocity=3.7, acceleration=3.38)
    linear = pp.plan(path, limits, robot=robot, grid=21)
    # before: Infeasible "the limits force the path speed to zero on s in [0.0000, 0.8988]": velocity caps of
    # 1e13 in the time unit where the path stops, and Clarabel's answer z = 0 on most of the path
    socp = pp.plan(path, limits, robot=robot, method="socp", grid=21)
    assert socp.duration_s == pytest.approx(linear.duration_s, rel=0.05)


def test_a_time_budget_stops_the_plan_after_the_step_that_spends_it(monkeypatch):
    # class 9: a jerk-limited plan's sequential scheme and repair rounds are many solves; time_limit_s bounds the
    # wall-clock time. The clock here advances 1 s per reading, so that the budget is spent after a few steps
    import pathpacer.planner as planner
    robot = pp.robots.racer3()
    path = pp.paths.paper("A")
    limits = pp.Limits(jerk=0.5 * robot.limits().jerk)
    ample = pp.plan(path, limits, robot=robot, method="bspline", grid=40, time_limit_s=1e6)
    assert ample.duration_s == pp.plan(path, limits, robot=robot, method="bspline", grid=40).duration_s
    clock, steps = iter(range(10**6)), []
    monkeypatch.setattr(planner.time, "perf_counter", lambda: float(next(clock)))
    with pytest.raises(pp.TimeBudgetExceeded) as caught:
        pp.plan(path, limits, robot=robot, method="bspline", grid=40, time_limit_s=5.0, progress=steps.append)
    err = caught.value
    assert isinstance(err, pp.SolverFailed) and err.time_limit_s == 5.0 and err.elapsed_s > 5.0
    assert steps and err.step not in steps and "time_limit_s = 5 s" in str(err)
    with pytest.raises(pp.InvalidInput, match="time_limit_s"):
        pp.plan(path, limits, robot=robot, method="bspline", grid=40, time_limit_s=0)


def test_both_boundary_speeds_over_their_limits_are_named_with_speeds_that_plan():
    # class 9, advice that works: a path through a cubic whose end speeds both drive a joint over its velocity
    # limit. Before, only the first end was named, and its advised speed was rounded to the nearest (up, too):
    # planned with it, the job failed again on the other end, or on the same one by 1e-7
    from scipy.interpolate import CubicSpline
    path = pp.JointPath(CubicSpline([0.0, 0.4, 1.0], [[0.0, 0.0], [0.3, -0.2], [0.5, 0.2]], bc_type="natural"))
    limits = pp.Limits(velocity=[0.7, 0.9], acceleration=[5.0, 5.0])
    speeds = dict(start_speed=1.234567, end_speed=2.345678)
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, limits, grid=40, **speeds)
    import re
    found = dict(re.findall(r"(start_speed|end_speed) up to ([0-9.e+-]+) 1/s", str(caught.value)))
    assert set(found) == {"start_speed", "end_speed"} and "too" in str(caught.value)
    advised = {label: float(value) for label, value in found.items()}
    assert all(advised[label] < speeds[label] for label in advised)
    result = pp.plan(path, limits, grid=40, **advised)
    assert result.report.passed
