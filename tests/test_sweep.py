"""The seeded sweep of benchmarks/sweep.py: random robots, paths, limits, methods, grids and boundary speeds,
each returned plan checked independently of pathpacer's own report (finite differences of the sampled
positions, inverse dynamics from our own Pinocchio model of the URDF, positions against the ranges), each
error judged (an Infeasible's excess re-planned). A few hundred cheap cases here, thousands behind `slow`."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import sweep  # noqa: E402


def _failures(outcomes):
    bad = []
    for o in outcomes:
        if o.findings or o.problems or o.outcome == "crash":
            bad.append((o.seed, o.robot, o.path_kind, o.method, o.grid, o.outcome, o.findings, o.problems,
                        o.message[:300] if o.outcome == "crash" else ""))
    return bad


def _assert_plans_and_passes(case, **overrides):
    """Plan a frozen sweep case (with ``overrides`` of its keyword arguments) and judge it by the sweep's own
    independent check; skipped where the case's robot needs example-robot-data."""
    if case.robot not in sweep.available_robots():
        pytest.skip("example-robot-data is not installed")
    a, path, limits, kwargs = sweep.build(case)
    result = sweep.pp.plan(path, limits, robot=a.robot, **dict(kwargs, **overrides))
    assert not sweep.check_plan(a, path, limits, result)


def test_a_few_hundred_random_problems_plan_within_their_limits_or_fail_with_the_right_error():
    outcomes = [sweep.run(seed, cross_check=False, largest_grid=80, max_samples=3000) for seed in range(150)]
    summary = sweep.summarise(outcomes)
    assert summary["outcomes"].get("plan", 0) >= 50, summary
    assert not _failures(outcomes), _failures(outcomes)


@pytest.mark.slow
def test_thousands_of_random_problems():
    outcomes = [sweep.run(seed) for seed in range(1000, 4000)]
    assert not _failures(outcomes), _failures(outcomes)


def test_the_excess_of_an_infeasible_jerk_limited_plan_works_when_applied():
    # seed 10331 of benchmarks/sweep.py: an xArm7 motion of 1e-5 rad, jerk-limited B-spline z, joint 4's torque
    # limit below gravity all along the path, so that motion must make it up
    case = sweep.Case(
        seed=10331, robot="xarm7", friction=True, path_kind="tiny", spline="not-a-knot", knots="random",
        waypoints=[[0.2429384621410468, -0.5552272272209556, 0.43899305765888447, 1.6430649600105962,
                    -0.7596084138686712, 1.16216656330081, -0.7876800367868633],
                   [0.24294524779207338, -0.5552411403488979, 0.4389998644985617, 1.6430634242004651,
                    -0.75961111131653, 1.1621654000444805, -0.7876798009314593],
                   [0.24294739394909093, -0.5552329994248123, 0.43899099169672706, 1.64306183403797,
                    -0.7596087766833087, 1.162164307521299, -0.7876701558499235],
                   [0.24294786314715794, -0.5552299495836391, 0.4389857508677882, 1.6430532857454538,
                    -0.7596177848689206, 1.1621595626310135, -0.7876744618727257]],
        x=[0.0, 19.596092639061546, 67.112775610235, 83.58141549369178], method="bspline", grid=21,
        limits={"velocity": [0.26558467087755855] * 7, "acceleration": [6.07727687040089] * 7,
                "torque": [12.806009410779017] * 2 + [7.683605646467411] * 3 + [5.122403764311607] * 2,
                "jerk": [319.5033808488153] * 7},
        start_speed=0.0, end_speed=0.0)
    if "xarm7" not in sweep.available_robots():
        pytest.skip("example-robot-data is not installed")
    a, path, limits, kwargs = sweep.build(case)
    with pytest.raises(sweep.pp.Infeasible) as error:
        sweep.pp.plan(path, limits, robot=a.robot, **kwargs)
    assert (error.value.limit, error.value.joint) == ("torque", 4)
    raised = sweep._raised(limits, a.robot, path.n_joints, "torque", 3, error.value.excess)
    # before: still infeasible, "must rise by 0.03493 N·m" more: the sequential scheme's first tangents (at the
    # jerk-free optimum) cut off every profile the raised limit allows; it now goes on from one that keeps them
    result = sweep.pp.plan(path, raised, robot=a.robot, **kwargs)
    assert not sweep.check_plan(a, path, raised, result)


def test_a_coarse_grid_that_falls_short_by_little_is_planned_on_a_finer_one():
    # seed 1555 of benchmarks/sweep.py: a Z1 path, B-spline z on 26 intervals, no profile keeps joint 3's torque
    # limit there (short by 0.38 %); on 400 intervals one does
    case = sweep.Case(
        seed=1555, robot="z1", friction=True, path_kind="quintic", spline="quintic", knots="chord",
        waypoints=[[-0.7131786280313014, 1.5480671811583868, -1.4352587143348008, -0.1000366261981776,
                    0.4339712526491811, 0.4842488588906631],
                   [-1.040175874190423, 1.2857619612917661, -2.0651096401276297, -0.6511382840593545,
                    -0.13194814784990105, -0.7270734537585644],
                   [0.6477380101037907, 1.7644822431130778, -1.2120007629545573, 0.0021913470527224594,
                    0.11992544755951504, -0.3476747105273099],
                   [1.0041554999726152, 2.1315885608628844, -1.1536882515268603, 0.229815498123391,
                    0.5689348417191389, 0.36165385414990436],
                   [-0.29073937978046666, 0.9066205735309506, -1.2872074773702764, -0.6131028083144733,
                    -0.20706642984223905, 0.7451017758373825]],
        x=None, method="bspline", grid=26,
        limits={"velocity": [0.268912978109369] * 6, "acceleration": [19.19469952027453] * 6,
                "torque": [8.700850114972011, 17.401700229944023] + [8.700850114972011] * 4},
        start_speed=0.35040982591848796, end_speed=0.058408630331218465)
    if "z1" not in sweep.available_robots():
        pytest.skip("example-robot-data is not installed")
    a, path, limits, kwargs = sweep.build(case)
    # before: Infeasible, "the limit must rise by 0.03313 N·m (0.381 %)"
    result = sweep.pp.plan(path, limits, robot=a.robot, **kwargs)
    assert result.grid.size - 1 >= 400 and any("no profile on the grid of 26 intervals" in n for n in result.notes)
    assert not sweep.check_plan(a, path, limits, result)


def _largest_speeds(message: str) -> dict:
    import re
    return {k: float(v) for k, v in re.findall(r"the largest (\w+) the limits allow is ([0-9.e+-]+) 1/s", message)}


def test_the_largest_boundary_speed_an_infeasible_plan_names_is_one_that_plans():
    # seed 11 of benchmarks/sweep.py: Racer3 with viscous friction, B-spline z, both ends moving, the end too
    # fast for joint 1's torque. Before, the diagnosis took the largest end speed from rows without the viscous
    # term (3.171 1/s); planned with it, the job was infeasible again (58 % short); on the rows linearised at
    # the diagnosis's own answer it is 2.428 1/s, which plans
    case = sweep.Case(
        seed=11, robot="racer3", friction=True, path_kind="cubic", spline="natural", knots="uniform",
        waypoints=[[-1.2581175610519313, -0.2866342469038612, 0.2565782604596787, -1.2146072058785802,
                    -0.726716714724118, 1.2676188377310438],
                   [0.3253560626106643, 0.11248018558176454, -0.5450935710657849, 0.4604276009840833,
                    -0.4410463255424793, -1.0236211583815156]],
        x=[0.0, 3.4446645882568823], method="bspline", grid=277,
        limits={"velocity": [11.626293312272322, 10.793544964403337, 10.016783311686055, 16.70648964686087,
                             10.211951946846453, 33.52284684044589],
                "acceleration": [91.27897460637578, 70.21239124934864, 48.332530845011526, 198.09552262957894,
                                 104.0584349971135, 105.68518544034175],
                "torque": [15.01912197400392, 17.70466034021654, 7.3603644111012585, 3.381789053749227,
                           2.2876808304774183, 1.7903589108084141]},
        start_speed=0.3803226611312035, end_speed=0.9967477727851167)
    a, path, limits, kwargs = sweep.build(case)
    with pytest.raises(sweep.pp.Infeasible) as error:
        sweep.pp.plan(path, limits, robot=a.robot, **kwargs)
    largest = _largest_speeds(str(error.value))
    assert largest["end_speed"] < kwargs["end_speed"]
    result = sweep.pp.plan(path, limits, robot=a.robot, **dict(kwargs, end_speed=largest["end_speed"]))
    assert not sweep.check_plan(a, path, limits, result)


def test_an_lp_the_interior_point_method_leaves_unanswered_gets_an_answer():
    # seed 33 of benchmarks/sweep.py at the end speed its diagnosis names (83.97 1/s): a 1e-5 rad Z1 motion,
    # jerk-limited B-spline z; a step of the sequential scheme is infeasible, and the dual simplex and then the
    # interior point (without crossover) ended in "Unknown": SolverFailed. HiGHS presolved answers it
    case = sweep.Case(
        seed=33, robot="z1", friction=True, path_kind="tiny", spline="natural", knots="random",
        waypoints=[[-0.3909441352319935, 1.2588164972503253, -1.1765340614761224, 0.2999795537412443,
                    0.24866218418708666, -0.3915383070898534],
                   [-0.3909417434122872, 1.2588173066195218, -1.1765419940371293, 0.2999816457375437,
                    0.24865868913443845, -0.39153644043784847],
                   [-0.39094207440326195, 1.2588164384351879, -1.1765436176372663, 0.29996773179365616,
                    0.24865500165434995, -0.39154419977891636],
                   [-0.39094090647655655, 1.2588128064266837, -1.176542157863213, 0.29997277586898996,
                    0.24865341942234592, -0.3915347023188232]],
        x=[0.0, 26.086598328163632, 43.77959804150449, 65.23268036511186], method="bspline", grid=203,
        limits={"velocity": [0.6018847271519729] * 6, "acceleration": [8.508399547207842] * 6,
                "jerk": [211.87506325701617] * 6},
        start_speed=0.0, end_speed=0.08212074148931077)
    _assert_plans_and_passes(case, end_speed=83.97)


def test_a_bspline_start_lp_next_to_a_rest_point_is_bounded():
    # seed 1509 of benchmarks/sweep.py: Racer3, jerk-limited B-spline z planned to rest; next to the rest point
    # (φ′ ≈ φ″ ≈ 0) only jerk rows bound the first control points, and the sequential scheme's start leaves
    # them out: the start stalled, the grid was refined there twice, and then HiGHS said "Unbounded"
    # (SolverFailed); the control points are now capped (at a z 1e8 times the usual)
    case = sweep.Case(
        seed=1509, robot="racer3", friction=True, path_kind="cubic", spline="clamped", knots="chord",
        waypoints=[[-0.8372020484519526, -0.27747950630992846, 0.2507295407926763, 1.04275590416171,
                    -0.70269608364867, -1.0352341380432954],
                   [0.33345139394979917, 1.163925925425592, -1.188100368950793, -1.3113399792032263,
                    0.19787496394306633, -0.500174402990637],
                   [-0.6056627351520026, 1.2507925221414373, 0.03769910267227805, -0.6705110142985052,
                    0.3137693952704619, 0.35281600087541304]],
        x=[0.0, 3.486745641701868, 5.369231075455913], method="bspline", grid=329,
        limits={"velocity": [0.9942865477533158, 1.5351759385755221, 2.8518679200754278, 1.7737530043522398,
                             2.712613031087772, 1.9100991108066203],
                "acceleration": [150.36758722805124, 136.34675764318325, 51.93220988785716, 63.87765941081325,
                                 100.79015055538825, 283.18805346886614],
                "jerk": [8473.169054552318, 8473.169054552318, 7625.852149097087, 10167.802865462781,
                         10167.802865462781, 15251.704298194174]},
        start_speed=0.0, end_speed=0.0)
    _assert_plans_and_passes(case)


def test_a_live_lp_the_simplex_cycles_on_is_solved_by_the_interior_point(monkeypatch):
    # seed 776 of benchmarks/sweep.py at the end speed its diagnosis names (12930 1/s): a 3e-5 rad xArm7 motion,
    # jerk-limited B-spline z on 488 intervals. The second step's LP (70 000 rows, coefficients up to 1.7e6) kept
    # the dual simplex busy until HiGHS's 60 s time limit: SolverFailed after a minute. After a first try the
    # interior point now takes over (0.17 s there); the first try is shortened here to keep the test quick
    import pathpacer.solvers.highs as highs
    monkeypatch.setattr(highs, "LIVE_FIRST_TRY_S", 1.0)
    case = sweep.Case(
        seed=776, robot="xarm7", friction=True, path_kind="tiny", spline="natural", knots="random",
        waypoints=[[-0.9417400521065087, 0.08714232920639038, -0.8976123554212636, 1.2274598166432906,
                    0.033212851745748055, 0.47616348941573816, -0.7177254129778917],
                   [-0.9417133041263, 0.08711822719654762, -0.897577112427232, 1.227462965840766,
                    0.03324500522748131, 0.4761621196462091, -0.7177501233063106]],
        x=[0.0, 2.725998351418188], method="bspline", grid=488,
        limits={"velocity": [1.8356900204314008, 3.020747940626976, 1.380079240855222, 3.698564882969449,
                             2.674673393689679, 2.212005521535223, 2.722263310120618],
                "acceleration": [1.2231450754404354] * 7,
                "torque": [44.37058996327804, 90.94529586958308, 52.56109910258814, 23.76737812293081,
                           21.967809290925814, 26.81051582347656, 14.236446152416665],
                "jerk": [5303.394306827654] * 7},
        start_speed=0.3301801345222272, end_speed=0.8172735291547386)
    _assert_plans_and_passes(case, end_speed=12930.0)


def test_the_excess_works_where_the_sequential_scheme_meets_an_infeasible_step_twice():
    # seed 2308 of benchmarks/sweep.py: UR5 with viscous friction, B-spline z, joint 2's torque limit below
    # gravity over most of the path. Raised by 1.02 × the excess named (38.32 N·m), the job was infeasible again
    # (0.076 N·m short): the sequential scheme went on from a feasible point after one infeasible step, and at a
    # second one gave up; it now goes on from a feasible point up to MAX_RESTARTS times
    case = sweep.Case(
        seed=2308, robot="ur5", friction=True, path_kind="cubic", spline="clamped", knots="chord",
        waypoints=[[-1.1047954938381777, -1.2326782243736618, -0.45954620858353873, 0.4233695023449183,
                    0.37372618188970425, 0.23634669908819358],
                   [1.249872663070392, 0.5348350161197668, -0.8268332575548675, -0.9508941880040862,
                    -0.7724017402892666, -0.3147124984901901],
                   [0.21939953476468213, 0.13319112371234582, -0.3912634159606851, 1.184670148179171,
                    0.4040376807496844, -1.0862384014278916],
                   [-1.3275104891676774, -1.1559145848969543, -0.5494097010541257, 0.7727632974577934,
                    -0.9097308050874331, -0.8314958041306589],
                   [-0.6905055429617414, 0.5858431169954134, 0.2028976020163409, 0.14883512400720894,
                    0.13919173202213714, -0.02618987656139525],
                   [-0.485848599881349, -0.3377151165859149, 0.5038418438811044, 0.5759833682958329,
                    0.7203511383145363, -1.1530345439357628],
                   [-1.3251496406540766, 0.7593266369594892, -0.02492032149064067, 0.2534059179542718,
                    0.5807893553936899, -0.11176309523379736]],
        x=[0.0, 3.5084670590824323, 6.328539883608575, 8.78623861952558, 11.264847899606917, 12.930798827572524,
           14.773431782394393],
        method="bspline", grid=149,
        limits={"velocity": [0.506865980040263, 0.3709022446710995, 0.5086155492224779, 0.6045472799525928,
                             0.6660296347641089, 1.2711137597180358],
                "acceleration": [16.38435325677876, 16.38435325677876, 16.38435325677876, 16.38435325677876,
                                 16.38435325677876, 16.38435325677876],
                "torque": [22.15075275041218, 22.15075275041218, 22.15075275041218, 4.13480718007694,
                           4.13480718007694, 4.13480718007694]},
        start_speed=0.0, end_speed=0.0)
    if "ur5" not in sweep.available_robots():
        pytest.skip("example-robot-data is not installed")
    a, path, limits, kwargs = sweep.build(case)
    with pytest.raises(sweep.pp.Infeasible) as error:
        sweep.pp.plan(path, limits, robot=a.robot, **kwargs)
    err = error.value
    raised = sweep._raised(limits, a.robot, path.n_joints, err.limit, err.joint - 1, 1.02 * err.excess)
    result = sweep.pp.plan(path, raised, robot=a.robot, **kwargs)
    assert not sweep.check_plan(a, path, raised, result)



def test_the_excess_at_a_rest_end_counts_the_friction_of_the_motion_beside_it():
    # seed 658 of benchmarks/sweep.py: UR5, jerk-limited B-spline z to rest, joint 2's torque limit below gravity.
    # On the stretched parameter q' = 0 at the rest point, so the rows there left Coulomb friction out (gravity
    # alone: 47.4 N·m) while the dense check's points beside it count it (50.4 N·m): the excess named (28.31 N·m,
    # raised by 1.02 ×) was 0.12 N·m short. The rows now take the user's path's direction there: 29 N·m, exactly
    # what gravity and friction need to hold the end pose
    case = sweep.Case(
        seed=658, robot="ur5", friction=True, path_kind="cubic", spline="natural", knots="uniform",
        waypoints=[[0.10531972253837382, 1.3163390068871268, 1.3100154143822762, 1.411993458257322,
                    -0.8176445175590696, 1.1286612941993919],
                   [-0.7281702839626466, -0.03751526668219497, 1.3422505837818024, 0.5303404958889053,
                    -1.1977978373333675, -1.2567210032157725]],
        x=[0.0, 8.109080978304231], method="bspline", grid=44,
        limits={"velocity": [3.409435498187497, 3.409435498187497, 3.409435498187497, 3.463553521968251,
                             3.463553521968251, 3.463553521968251],
                "acceleration": [1.3596031669367268, 0.8271740975880979, 1.255487708350813, 0.6519075393733862,
                                 0.48812418844981414, 0.9429182317166761],
                "torque": [33.11683541695883, 21.410907368344084, 60.26242313018788, 4.301252281794449,
                           8.230664873466571, 7.626701346152364],
                "jerk": [1876.7366192908125, 1876.7366192908125, 1876.7366192908125, 1876.7366192908125,
                         1876.7366192908125, 1876.7366192908125]},
        start_speed=0.0, end_speed=0.0)
    if "ur5" not in sweep.available_robots():
        pytest.skip("example-robot-data is not installed")
    a, path, limits, kwargs = sweep.build(case)
    with pytest.raises(sweep.pp.Infeasible) as error:
        sweep.pp.plan(path, limits, robot=a.robot, **kwargs)
    err = error.value
    assert (err.limit, err.joint) == ("torque", 2) and "exactly what gravity and friction need" in str(err)
    raised = sweep._raised(limits, a.robot, path.n_joints, err.limit, err.joint - 1, 1.02 * err.excess)
    result = sweep.pp.plan(path, raised, robot=a.robot, **kwargs)
    assert not sweep.check_plan(a, path, raised, result)
