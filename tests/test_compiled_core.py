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
