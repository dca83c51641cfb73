"""The compiled core (rust/, built by maturin through `make test`) is importable and is the one of these sources."""

import re
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, make_interp_spline

import pathpacer
import pathpacer as pp
from pathpacer import _core

ROOT = Path(__file__).resolve().parents[1]


def test_the_extension_is_built_from_this_crate():
    manifest = (ROOT / "rust" / "Cargo.toml").read_text()
    version = re.search(r'^version = "([^"]+)"', manifest, re.M).group(1)
    assert _core.__version__ == version
    assert Path(_core.__file__).parent == Path(pathpacer.__file__).parent


@pytest.mark.parametrize("kind", ["quintic waypoints", "cubic spline", "bspline degree 3, one joint",
                                  "bspline degree 4 on [-1, 2]"])
def test_the_compiled_path_evaluation_agrees_with_scipys_derivatives(kind):
    rng = np.random.default_rng(4)
    spline = {"quintic waypoints": lambda: pp.JointPath.from_waypoints(rng.random((7, 6))).spline,
              "cubic spline": lambda: CubicSpline(np.linspace(0, 3, 6), rng.random((6, 2))),
              "bspline degree 3, one joint": lambda: make_interp_spline(np.linspace(0, 1, 9), rng.random(9), k=3),
              "bspline degree 4 on [-1, 2]": lambda: make_interp_spline(np.linspace(-1, 2, 9), rng.random((9, 3)),
                                                                        k=4)}[kind]()
    path = pp.JointPath(spline)
    s = np.concatenate([rng.random(500), [0.0, 1.0], path.corners()])  # breakpoints: the piece starting there
    compiled = path.evaluate(s)
    x = spline.x[0] if hasattr(spline, "x") else spline.t[spline.k]
    length = (spline.x[-1] if hasattr(spline, "x") else spline.t[-spline.k - 1]) - x
    for order, name in enumerate(("q", "dq", "ddq", "dddq")):
        expected = length**order * spline.derivative(order)(x + length * s) if order <= spline_degree(spline) \
            else np.zeros_like(compiled.q)
        expected = np.asarray(expected).reshape(compiled.q.shape)
        np.testing.assert_allclose(getattr(compiled, name), expected, rtol=0, atol=1e-13 * max(1, np.abs(expected).max()))


def spline_degree(spline):
    return spline.k if hasattr(spline, "k") else spline.c.shape[0] - 1


@pytest.mark.parametrize("seed, method, grid, torque_share", [(0, "linear", 100, None), (1, "linear", 37, 0.5),
                                                             (2, "bspline", 60, None)])
def test_the_compiled_dense_check_gives_the_reference_checks_report(seed, method, grid, torque_share):
    from pathpacer.verify import DenseCheck
    robot = pp.robots.racer3()  # Coulomb and viscous friction: points on both sides of every reversal too
    limits = None if torque_share is None else pp.Limits(torque=torque_share * robot.effort_limit)
    result = pp.plan(pp.paths.random_joint_path(robot, seed), limits, robot=robot, grid=grid, method=method)
    check = DenseCheck(result.path, result.profile.grid, result.limits, robot, 10)  # the planned parameter
    # the repair threshold at 0.05 % and far below the limits: many peaks and violating points to agree on
    for repair_above in (5e-4, -0.2):
        compiled = check(result.profile, 1e-3, repair_above)
        reference = check(result.profile, 1e-3, repair_above, compiled=False)
        assert compiled.summary() == reference.summary()
        assert compiled.peak_points == reference.peak_points > 0
        assert [c.ratio for c in compiled.checks] == [c.ratio for c in reference.checks]
        for a, b in zip(compiled.violating_points, reference.violating_points):
            np.testing.assert_array_equal(a, b)


def test_the_compiled_check_of_a_linear_plan_looks_where_the_reference_looks_beyond_the_peaks():
    """Where z changes fourfold across an interval (next to a rest end: always) and on a spline segment narrower
    than the check spacing, the reference looks at more points than the peak search finds (verify.steep_points,
    short_pieces); the compiled check looks at the same ones and reports the same."""
    from scipy.interpolate import CubicSpline

    from pathpacer.verify import DenseCheck, steep_points
    robot = pp.robots.racer3(friction=False)
    waypoints = np.array([[1.290149, 0.894888, 1.173629, 0.455122, 1.066940, -0.134294],
                          [1.290163, 0.894873, 1.173680, 0.455155, 1.066933, -0.134264],
                          [-0.545883, 1.001317, -0.128507, -0.371300, -0.772414, -0.421977],
                          [-1.324994, 0.257082, 0.569444, -0.453587, 0.012648, -0.045670]])
    short = pp.JointPath(CubicSpline([0.0, 7.535e-05, 3.102469, 4.692124], waypoints, bc_type="clamped"))
    for path, grid in ((pp.paths.random_joint_path(robot, 3), 80), (short, 435)):
        result = pp.plan(path, pp.Limits(velocity=0.35, acceleration=1.33), robot=robot, grid=grid)
        assert steep_points(result.profile)[0].size >= 2 * 24  # both rest ends
        check = DenseCheck(result.path, result.profile.grid, result.limits, robot)
        assert (check._piece_samples is not None) == (path is short)
        compiled, reference = check(result.profile), check(result.profile, compiled=False)
        assert compiled.summary() == reference.summary() and compiled.peak_points == reference.peak_points
        assert [c.ratio for c in compiled.checks] == [c.ratio for c in reference.checks]
