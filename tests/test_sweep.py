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
