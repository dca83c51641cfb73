"""Smooth starts and stops: zero acceleration at rest under a jerk limit, given end accelerations, stops along
the path with dwell, and the checks that see a step of acceleration (issue 14; issue 9, class 1)."""

import sys
from pathlib import Path

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS, random_racer3_path

import pathpacer as pp
from pathpacer.check import check_samples, passed
from pathpacer.profiles import BSplineBasis, BSplineProfile

ROBOT = pp.robots.racer3(friction=False)
JERK = pp.robots.RACER3_JERK_LIMIT
ACCELERATION = pp.robots.RACER3_ACCELERATION_LIMIT
LIMITS = pp.Limits(jerk=0.5 * JERK)
DT = 1e-3


def padded_jerk(samples, dt=DT):
    """Finite-difference jerk of the positions sampled every dt, with rest samples (same q) padded before t = 0
    and after the end: third differences, O(dt²) where the motion is smooth. The last step may be shorter than
    dt, so the end is padded from the last whole step back."""
    q = samples.q[:-1] if samples.t[-1] - samples.t[-2] < dt * (1 - 1e-9) else samples.q
    q = np.concatenate([np.repeat(q[:1], 3, axis=0), q, np.repeat(samples.q[-1:], 3, axis=0)])
    return (q[4:] - 2 * q[3:-1] + 2 * q[1:-3] - q[:-4]) / (2 * dt**3)


def jerk_ok(result, samples):
    """The 1 kHz finite differences of the sampled positions, rest padded at both ends, within the jerk limit
    (to the plan's tolerance plus the O(dt) of a third difference across a knot of z)."""
    return result.limits["jerk"].ratio(padded_jerk(samples)).max()


@pytest.mark.parametrize("path", [pp.paths.paper("A"), random_racer3_path(3), random_racer3_path(7)],
                         ids=["paper A", "random 3", "random 7"])
def test_a_jerk_limited_motion_from_rest_to_rest_starts_and_ends_with_zero_acceleration(path):
    result = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=100)
    samples = result.sample(DT)
    assert np.all(np.abs(samples.qdd[[0, -1]]) <= 1e-6 * ACCELERATION)
    assert np.all(samples.qd[[0, -1]] == 0.0) and samples.s[0] == 0.0 and samples.s[-1] == 1.0
    assert result.report.passed and result.report.utilisation()["jerk"].ratio > 0.99, "the jerk limit binds"
    assert jerk_ok(result, samples) <= 1.0 + 2 * result.report.tolerance
    # the independent check of the samples, a rest sample padded before and after, at the file's own rate
    findings = check_samples(samples, ROBOT, result.limits)
    assert passed(findings), [f for f in findings if not f.passed]


def test_free_end_accelerations_keep_a_step_at_rest_which_the_check_of_the_samples_flags():
    path = random_racer3_path(3)
    smooth = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=100)
    free = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=100, start_acceleration="free",
                   end_acceleration="free")
    samples = free.sample(DT)
    assert free.report.passed, "free ends ask no acceleration there: the plan's own check passes"
    step = np.abs(samples.qdd[0]).max()
    assert step > 0.3 * ACCELERATION.min()
    jerk = {f.name: f for f in check_samples(samples, ROBOT, free.limits)}["jerk"]
    assert not jerk.passed and jerk.t_s == 0.0 and "step of qdd from rest" in jerk.detail
    assert jerk.ratio == pytest.approx(np.max(np.abs(samples.qdd[0]) / free.limits["jerk"].upper) / DT, rel=1e-9)
    assert passed(check_samples(samples, ROBOT, free.limits, rest_ends=False))
    # zero acceleration at rest costs time: the jerk-limited ramp from rest (a few %, docs/methods.md)
    assert free.duration_s < smooth.duration_s < 1.05 * free.duration_s


def test_the_dense_check_counts_a_step_from_the_asked_acceleration_as_a_jerk():
    path = random_racer3_path(3)
    free = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=100, start_acceleration="free",
                   end_acceleration="free")
    report = pp.verify(free.path, free.profile, free.limits, ROBOT, steps={0.0: np.zeros(6)})
    jerk = report.utilisation()["jerk"]
    assert not report.passed and jerk.s == 0.0 and "step of q̈" in jerk.detail
    start = free.sample(DT).qdd[0]
    assert jerk.ratio == pytest.approx(np.max(np.abs(start) / free.limits["jerk"].upper) * 1000.0, rel=1e-6)


@pytest.mark.parametrize("end_acceleration", [None, "free"])
def test_issue9_class1_sampled_positions_follow_their_velocities_at_a_rest_end(end_acceleration):
    # issue 9, class 1: the LP made z ≈ c (1 − s)² at the rest end (its last two control points zero), the time
    # law gave a finite duration, and the samples jumped from s = 0.99 to the end: 7× the velocity limit by
    # finite differences of the exported positions, while qd and qdd stayed within the limits
    robot = pp.robots.racer3()
    path = pp.paths.random_joint_path(robot, 201351, 6)
    ends = {} if end_acceleration is None else dict(start_acceleration=end_acceleration,
                                                    end_acceleration=end_acceleration)
    result = pp.plan(path, pp.Limits(jerk=0.87 * JERK), robot=robot, method="bspline", grid=20, **ends)
    samples = result.sample(DT)
    moved = np.diff(samples.q, axis=0) / np.diff(samples.t)[:, None]
    assert result.limits["velocity"].ratio(moved).max() <= 1.0 + result.report.tolerance
    consistency = {f.name: f for f in check_samples(samples, robot, result.limits)}["consistency"]
    assert consistency.ratio < 1e-3


def test_a_profile_that_vanishes_with_its_slope_at_a_rest_end_never_arrives():
    # z ≈ c s² at s = 0: ṡ = √c s, the time to leave is infinite, not the finite number a quadrature makes of it
    basis = BSplineBasis(0.0, 1.0, 8, 3)
    stalled = BSplineProfile(basis, np.array([0, 0, 1, 1, 1, 1, 1, 1.0]), np.linspace(0, 1, 11))
    assert stalled.duration_s == np.inf and stalled.stalled_intervals[0] == 0


def test_a_coarse_grid_is_refined_where_the_profile_stalls_in_a_rest_stretch():
    # sweep case (seed 994330, random limits) at N = 20: a rest stretch spans ~4 intervals there, and the max-∫w
    # profile bought w at the end with three zero control points inside the end's stretch (a stall); it failed
    # with a SolverFailed advising socp (no jerk limits there), and planned from N = 24 on
    robot = pp.robots.racer3()
    share = (0.14482849977441684, 0.2909974901098082, 0.45184333556438544, 0.8479614649660754)
    limits = pp.Limits(velocity=share[0] * robot.velocity_limit, acceleration=share[1] * ACCELERATION,
                       torque=share[2] * robot.effort_limit, jerk=share[3] * JERK)
    path = pp.paths.random_joint_path(robot, 994330, 6)
    result = pp.plan(path, limits, robot=robot, method="bspline", grid=20)
    assert result.grid.size - 1 > 20 and any("the grid was refined on s in [0.9" in note for note in result.notes)
    samples = result.sample(DT)
    assert result.report.passed and passed(check_samples(samples, robot, result.limits))
    assert np.all(np.abs(samples.qdd[[0, -1]]) <= 1e-6 * ACCELERATION)


@pytest.mark.parametrize("p0, p1", [(0.0, 1e-9), (1e-10, 0.3), (1e-6, 1e-6)])
def test_the_time_law_is_exact_where_z_nearly_vanishes_at_an_end(p0, p1):
    # z ≈ ε + ε' s + c s²: no closed form for the whole spline, so the reference is scipy's adaptive quad
    from scipy.integrate import quad
    basis = BSplineBasis(0.0, 1.0, 8, 3)
    profile = BSplineProfile(basis, np.array([p0, p1, 1, 1, 1, 1, 1, 1.0]), np.linspace(0, 1, 11))
    z = basis.spline(profile.p)
    reference = quad(lambda s: 1 / np.sqrt(z(s)), 0, 1, points=[1e-12, 1e-9, 1e-6, 1e-3], limit=500,
                     epsabs=0, epsrel=1e-13)[0]
    assert profile.duration_s == pytest.approx(reference, rel=1e-10)


@pytest.mark.parametrize("epsilon", [1e-2, 1e-3, 1e-4, 1e-6, 1e-9])
def test_the_time_law_is_exact_inside_a_span_whose_end_z_is_tiny_but_positive(epsilon):
    # issue 9, class 1 (sweep seed 18, a near-rest moving end): z = ε + (1 − s), linear, so t(s) is known in
    # closed form; the last span [0.95, 1] falls from 0.05 + ε to ε. Before the fix, the part of that span from s
    # to the end was integrated without grading once its own end ratio rose above 1e-3: t(s) was off by up to
    # 1.7e-4 s (ε = 1e-4) and jumped where the grading switched on, which the exported positions inherited
    basis = BSplineBasis(0.0, 1.0, 12, 3)
    profile = BSplineProfile(basis, epsilon + 1.0 - basis.greville(), np.linspace(0, 1, 11))
    s = np.linspace(0.9, 1.0, 2001)
    exact = 2.0 * (np.sqrt(epsilon + 1.0) - np.sqrt(epsilon + 1.0 - s))
    np.testing.assert_allclose(profile.time_at(s), exact, rtol=0, atol=1e-11)
    assert profile.duration_s == pytest.approx(exact[-1], abs=1e-11)


def test_the_time_law_is_exact_where_z_dips_inside_a_span():
    # z falls to a quarter of both ends' values inside the one span [0.4, 0.6] (a knot span, as in a plan):
    # 12 Gauss points over it were off by 2.4e-7 of the duration; split at the lowest point, each side graded
    from scipy.integrate import quad
    basis = BSplineBasis(0.0, 1.0, 8, 3)
    profile = BSplineProfile(basis, np.array([1, 1, 1, 0, 0, 1, 1, 1.0]), np.linspace(0, 1, 6), spans_per_interval=1)
    z = basis.spline(profile.p)
    assert z(0.5) <= 0.25 * min(z(0.4), z(0.6)) + 1e-15
    pieces = [(0, 0.2), (0.2, 0.4), (0.4, 0.5), (0.5, 0.6), (0.6, 0.8), (0.8, 1)]
    reference = sum(quad(lambda s: 1 / np.sqrt(z(s)), lo, hi, epsabs=0, epsrel=1e-13)[0] for lo, hi in pieces)
    assert profile.duration_s == pytest.approx(reference, rel=1e-13)


def test_issue9_class1_positions_near_a_slow_moving_end_follow_the_profile():
    # sweep seed 18 (benchmarks/sweep.py): Z1, quintic path, no jerk limit, bspline N = 142, end speed 0.0021 1/s:
    # the time law's step of 3.5e-5 s in the last span made the exported positions jump (finite-difference
    # acceleration 330 %, jerk 482 % of the limits at t = 8.231 s) while the dense check (profile only) passed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import sweep
    if "z1" not in sweep.available_robots():
        pytest.skip("example-robot-data is not installed")
    case = sweep.Case(
        seed=18, robot="z1", friction=False, path_kind="quintic", spline="quintic", knots="chord",
        waypoints=[[-0.9831812491073973, 2.1107576675571744, -1.3570535180287782, 0.19722798838721448,
                    0.09297704762903974, -0.06192463719040765],
                   [-0.8896943510280725, 1.2346477153247235, -1.1337922843131352, 0.5567349211192943,
                    0.4700191712126848, 1.1267532711468056],
                   [-1.1182406655310262, 1.8013534791714785, -1.2162229907157254, 0.1710805286810397,
                    0.16645826801602012, -0.9392836972769188],
                   [0.2972718956259382, 1.866848211622004, -2.0782590592551933, 0.5753954645709644,
                    -0.4467564561091315, -0.31238471105576315]],
        x=None, method="bspline", grid=142,
        limits={"velocity": [0.5872409587110927] * 6, "acceleration": [3.853538244396253] * 6,
                "torque": [12.599545131663774, 25.199090263327548] + [12.599545131663774] * 4},
        start_speed=0.0, end_speed=0.018733747546055748)
    a, path, limits, kwargs = sweep.build(case)
    result = pp.plan(path, limits, robot=a.robot, **kwargs)
    assert result.report.passed
    assert sweep.check_plan(a, path, limits, result) == []


def test_stops_along_the_path_rest_with_zero_acceleration_for_their_dwell():
    path = random_racer3_path(3)
    stops, dwell = [0.35, 0.7], [0.25, 0.1]
    plain = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=100)
    result = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=100, stops=stops, dwell_s=dwell)
    assert result.report.passed
    samples = result.sample(DT)
    assert result.duration_s > plain.duration_s + sum(dwell)
    for s_stop, hold in zip(stops, dwell):
        resting = np.flatnonzero(np.abs(samples.s - s_stop) < 1e-12)
        assert resting.size >= round(hold / DT) - 1, "the samples hold still at the stop for its dwell"
        assert np.all(samples.qd[resting] == 0) and np.all(np.abs(samples.qdd[resting]) <= 1e-6 * ACCELERATION)
        np.testing.assert_allclose(samples.q[resting], path(np.array([s_stop]))[[0] * resting.size], atol=1e-12)
        assert samples.t[resting[-1]] - samples.t[resting[0]] == pytest.approx(hold, abs=1.5 * DT)
    assert jerk_ok(result, samples) <= 1.0 + 2 * result.report.tolerance
    assert passed(check_samples(samples, ROBOT, result.limits))
    assert np.all(np.diff(samples.s) >= 0), "a stop is passed, never reversed"


def test_a_free_stop_is_checked_from_both_sides():
    # a stop with a "free" notch is a corner of the stretched path (q̈ steps there, and q⃛ with it); checked and
    # bounded only from after it, the jerk just before it reached 104.5 % with the plan's check passed
    # (racer3 case of benchmarks/sweep.py seed 49, free ends and a stop)
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import sweep
    case = sweep.Case(
        seed=49, robot="racer3", friction=True, path_kind="cubic", spline="not-a-knot", knots="random",
        waypoints=[[0.33020287318515207, 0.6303078161535021, -1.5025203122346649, 0.7813205095376894,
                    0.9731164796966785, 0.02626071334421124],
                   [-1.0366238424325414, 1.0578768946530235, -0.3245162942991854, -0.36120722088294543,
                    0.42920631816789057, 1.2256762592260264],
                   [0.1824602587168103, -0.5198378468863124, -1.2571398762926576, 0.8196824884360305,
                    -0.9035074568725373, 0.9946619490988373],
                   [-0.28447858740156795, -0.494681358709376, -1.3346007843699716, 0.959838063161923,
                    0.15556469602823683, 1.0474526000103979]],
        x=[0.0, 0.05575960400618875, 0.37778891210629295, 0.43748643965443], method="bspline", grid=29,
        limits={"velocity": [2.2633033896298005, 2.3148827740789755, 2.5721902176454314, 3.0865103654386337,
                             3.0865103654386337, 4.629765548157951],
                "acceleration": [31.546300192704724, 31.546300192704724, 28.39167017343425, 37.85556023124567,
                                 37.85556023124567, 56.7833403468685],
                "torque": [65.28438881926644, 180.62653104119448, 25.176375700499836, 18.709585788951053,
                           12.213656423718609, 16.529163947195944],
                "jerk": [665.2623428100522, 665.2623428100522, 598.736108529047, 798.3148113720626,
                         798.3148113720626, 1197.472217058094]},
        start_speed=0.0, end_speed=0.0)
    a, path, limits, kwargs = sweep.build(case)
    stop = 0.2101416886871859
    result = pp.plan(path, limits, robot=a.robot, **kwargs, start_acceleration="free", end_acceleration="free",
                     stops=[stop])
    samples = result.sample(1e-4)
    near = np.abs(samples.s - stop) < 0.01
    assert result.report.passed and near.sum() > 50
    assert result.limits["jerk"].ratio(samples.qddd[near]).max() <= 1 + result.report.tolerance
    # what the independent check still sees is the step of q̈ that a free stop is (its finite differences)
    assert {f.kind for f in sweep.check_plan(a, path, limits, result)} <= {"fd jerk"}


def test_the_stretch_reads_an_end_rest_point_from_the_one_side_it_has():
    # σ of the rest point at s = 1 came out as 1 − 1e-16 for some stops (1/c + deficits rounds), and σ = 1 was
    # then read as past it, the free notch mirrored: φ″ and so q̈ at the end of the motion flipped their sign
    # (29 of these 200 sets of stops; sweep: a UR5 plan's last jerk 101 % just before the end, its check passed)
    from pathpacer.rest_points import FREE, ZERO, Reparametrisation, RestPoint
    rng = np.random.default_rng(0)
    for trial in range(200):
        kind = FREE if trial % 2 else ZERO
        stops = [RestPoint(s, kind, True, True) for s in sorted(rng.uniform(0.05, 0.95, rng.integers(0, 3)))]
        phi = Reparametrisation([RestPoint(0.0, kind, False, True), *stops, RestPoint(1.0, kind, True, False)])
        _, _, d2, d3 = phi.evaluate(np.array([0.0, 1e-13, 1 - 1e-13, 1.0]))
        assert phi.sigma[0] == 0.0 and phi.sigma[-1] == 1.0
        np.testing.assert_allclose(d2[[0, 3]], d2[[1, 2]], rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(d3[[0, 3]], d3[[1, 2]], rtol=1e-6, atol=1e-6)
    path = random_racer3_path(3)
    result = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=40, start_acceleration="free",
                     end_acceleration="free", stops=[0.24208245598500208])
    end = result.trajectory.at_time(result.duration_s - np.array([1e-7, 0.0]))
    np.testing.assert_allclose(end.qdd[1], end.qdd[0], rtol=1e-3, atol=1e-3)


@pytest.mark.parametrize("seed, robot, mode", [(1044, "planar2", 0), (1334, "racer3", 1), (956, "ur5", 0),
                                               (1272, "xarm7", 0), (1497, "z1", 3), (1160, "ur5", 1)])
def test_random_problems_with_stops_are_checked_close_to_their_rest_points(seed, robot, mode):
    # benchmarks/stops_sweep.py cases, each plan checked independently of its own report; all passed their own.
    # 1044 (two stops 0.003 apart): δ shrank to 0.0018 for every rest point, the start's stretch held 4 check
    # points and q̈ passed its limit between them (100.17 %); 1334 (free ends and a stop): q′ = 0 at s = 0 left
    # Coulomb friction out of the torque there, which the motion just after has (101.1 %); 956, 1272, 1497, 1160
    # (close stops, a given start acceleration, free ends on a near-duplicate path): q̈ or q⃛ 100.15 … 100.95 %
    # at 0.55 δ … δ/120 from a rest point, between check points (now graded towards it, 8 an octave)
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import stops_sweep
    if robot not in stops_sweep.sweep.available_robots():
        pytest.skip("example-robot-data is not installed")
    assert stops_sweep.run(seed) == ("plan", stops_sweep.MODES[mode], [])


def test_a_few_random_problems_with_stops_and_given_end_states_plan_within_their_limits():
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import stops_sweep
    outcomes = [stops_sweep.run(seed) for seed in range(40)]
    assert sum(outcome == "plan" for outcome, _, _ in outcomes) >= 10
    assert [(seed, o) for seed, o in enumerate(outcomes) if o[2]] == []


def test_stops_at_waypoints_of_from_waypoints():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    result = pp.plan(path, robot=ROBOT, method="linear", grid=100, stops=path.waypoint_s[[1, 2]], dwell_s=0.05)
    samples = result.sample(DT)
    for waypoint in (1, 2):
        at = np.flatnonzero(np.abs(samples.s - path.waypoint_s[waypoint]) < 1e-12)
        assert at.size >= 40 and np.all(samples.qd[at] == 0)
        np.testing.assert_allclose(samples.q[at[0]], RACER3_WAYPOINTS[waypoint], atol=1e-12)
    assert result.z[np.searchsorted(result.grid, path.waypoint_s[1])] == 0.0


def test_a_given_end_state_joins_two_motions_continuously():
    # the building block for replanning from a moving state: plan to s = ½ ending at a speed and an
    # acceleration, then from there on the rest of the path starting with the same; q̇ and q̈ agree at the join
    path = random_racer3_path(3)
    first_half = pp.JointPath(_piece(path, 0.0, 0.5))
    second_half = pp.JointPath(_piece(path, 0.5, 1.0))
    speed, acceleration = 0.8, -0.5  # ṡ [1/s], s̈ [1/s²] along the whole path at s = ½
    first = pp.plan(first_half, LIMITS, robot=ROBOT, method="bspline", grid=60, end_speed=2 * speed,
                    end_acceleration=2 * acceleration)
    second = pp.plan(second_half, LIMITS, robot=ROBOT, method="bspline", grid=60, start_speed=2 * speed,
                     start_acceleration=2 * acceleration)
    end, start = first.trajectory.at_time(first.duration_s), second.trajectory.at_time(0.0)
    p = path.evaluate(np.array([0.5]))
    asked = p.ddq[0] * speed**2 + p.dq[0] * acceleration
    np.testing.assert_allclose(end.qd, p.dq[0] * speed, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(start.qd, end.qd, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(end.qdd, asked, rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(start.qdd, asked, rtol=1e-7, atol=1e-7)
    assert first.report.passed and second.report.passed


def test_a_given_acceleration_from_rest():
    path = random_racer3_path(3)
    result = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=100, start_acceleration=0.5,
                     end_acceleration=-0.25)
    samples = result.sample(DT)
    ends = path.evaluate(np.array([0.0, 1.0]))
    np.testing.assert_allclose(samples.qdd[0], 0.5 * ends.dq[0], rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(samples.qdd[-1], -0.25 * ends.dq[1], rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("options, words", [
    (dict(stops=[1.0]), "not inside the path"),
    (dict(stops=[0.3, 0.3]), "the same stop"),
    (dict(stops=[0.3], dwell_s=-1.0), "dwell_s"),
    (dict(stops=[0.3, 0.5], dwell_s=[1.0]), "one per stop"),
    (dict(start_acceleration=-1.0), "≥ 0"),
    (dict(end_acceleration=2.0), "≤ 0"),
    (dict(start_acceleration="zero"), "'free'"),
    (dict(method="linear", limits=None, start_acceleration=0.0), "needs method 'bspline'"),
])
def test_bad_stop_and_end_options_name_the_input(options, words):
    options = {"method": "bspline", "limits": LIMITS, **options}
    with pytest.raises(pp.InvalidInput, match=words):
        pp.plan(random_racer3_path(3), robot=ROBOT, grid=40, **options)


def _piece(path, a, b):
    """The spline of ``path`` (a BSpline on s ∈ [0, 1]) on [a, b], reparametrised to [0, 1]: on each of its
    pieces the polynomial itself, from its Taylor coefficients at the piece's left end."""
    from math import factorial

    from scipy.interpolate import PPoly
    spline = path.spline
    k = spline.k
    knots = np.unique(spline.t)
    breaks = np.unique(np.concatenate([[a], knots[(knots > a) & (knots < b)], [b]]))
    taylor = [[spline.derivative(m)(left) / factorial(m) if m else spline(left) for m in range(k, -1, -1)]
              for left in breaks[:-1]]
    c = np.array(taylor).transpose(1, 0, 2) * ((b - a) ** np.arange(k, -1, -1))[:, None, None]
    return PPoly.construct_fast(c, (breaks - a) / (b - a))


def test_the_command_line_plans_a_jerk_limited_motion_whose_ends_and_stops_are_smooth(tmp_path, capsys):
    # issue 14, "done when": the first and last accelerations zero, the 1 kHz jerk with rest padded within J;
    # `pathpacer check` flags the free ends' steps; --stop-at-waypoint and --dwell hold still at a waypoint
    from pathpacer.cli import main
    waypoints = tmp_path / "W.csv"
    np.savetxt(waypoints, RACER3_WAYPOINTS, delimiter=",")
    smooth, free, stopped = tmp_path / "T.csv", tmp_path / "F.csv", tmp_path / "S.csv"
    plan = ["plan", "--robot", "racer3", "--waypoints", str(waypoints), "--method", "bspline", "--max-jerk", "50%",
            "--grid", "60"]
    assert main(plan + ["--out", str(smooth)]) == 0
    assert main(plan + ["--start-acceleration", "free", "--end-acceleration", "free", "--out", str(free)]) == 0
    assert main(plan + ["--stop-at-waypoint", "2", "--dwell", "0.2", "--out", str(stopped)]) == 0
    samples = pp.SampledTrajectory.load(smooth)
    assert np.all(samples.qdd[[0, -1]] == 0.0)
    jerk = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT).bounds(6)["jerk"]
    assert jerk.ratio(padded_jerk(samples)).max() <= 1.0 + 2e-3
    capsys.readouterr()
    check = ["check", "--robot", "racer3", "--max-jerk", "50%"]
    assert main(check + [str(smooth)]) == 0 and main(check + [str(stopped)]) == 0
    assert main(check + [str(free)]) == 1
    assert "a step of qdd from rest" in capsys.readouterr().out
    assert main(check + ["--free-ends", str(free)]) == 0
    held = pp.SampledTrajectory.load(stopped)
    at = np.flatnonzero(np.all(np.abs(held.q - RACER3_WAYPOINTS[1]) < 1e-9, axis=1))
    assert at.size >= 199 and np.all(held.qd[at] == 0)


def test_a_job_file_stops_at_a_path_parameter_and_at_a_waypoint():
    job = pp.Job.from_dict({"robot": "racer3", "path": {"waypoints": RACER3_WAYPOINTS.tolist()}, "method": "bspline",
                            "grid": 60, "stops": [0.3, {"waypoint": 3, "dwell_s": 0.25}], "dwell_s": 0.1,
                            "start_acceleration": "free"})
    assert pp.Job.from_dict(job.to_dict()) == job
    result = job.run(write=False)
    samples = result.sample(DT)
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    for s_stop, hold in ((0.3, 0.1), (path.waypoint_s[2], 0.25)):
        at = np.flatnonzero(np.abs(samples.s - s_stop) < 1e-12)
        assert at.size >= round(hold / DT) - 1
    assert np.abs(samples.qdd[0]).max() > 1.0 and np.all(samples.qdd[-1] == 0), "a free start, a smooth end"
    with pytest.raises(pp.InvalidInput, match=r"stops\[0\].waypoint.*1 to 4"):
        pp.Job.from_dict({"robot": "racer3", "path": {"waypoints": RACER3_WAYPOINTS.tolist()},
                          "stops": [{"waypoint": 4}]}).plan()
    with pytest.raises(pp.InvalidInput, match=r"stops\[1\]"):
        pp.Job.from_dict({"robot": "racer3", "path": {"paper": "A"}, "stops": [0.2, {"s": 0.3, "waypoint": 2}]})
