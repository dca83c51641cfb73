"""Draws docs/figures/waypoint-shapes.png: the quintic and the monotone shape of JointPath.from_waypoints through
the same Panda waypoints, joint 4 against its range (run from the repository root:
.venv/bin/python docs/figures/waypoint_shapes.py)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pathpacer as pp  # noqa: E402

WAYPOINTS = np.array([[0.0, -0.5, 0.0, -2.6, 0.0, 1.5, 0.0],      # tests/test_position_limits.py: NEAR_THE_END
                      [0.1, -0.45, 0.05, -0.3, 0.05, 1.55, 0.05],
                      [1.5, 0.5, 1.0, -0.1, 1.0, 2.5, 1.5]])
LOWER, UPPER = -3.0718, -0.0698                                     # panda_joint4's range [rad]


def main(out="docs/figures/waypoint-shapes.png"):
    s = np.linspace(0, 1, 1001)
    fig, ax = plt.subplots(figsize=(7, 3.6), constrained_layout=True)
    for shape, style in (("quintic", "C3-"), ("monotone", "C0-")):
        path = pp.JointPath.from_waypoints(WAYPOINTS, shape=shape)
        ax.plot(s, path(s)[:, 3], style, label=f'shape="{shape}"')
    knots = pp.JointPath.from_waypoints(WAYPOINTS, shape="monotone").spline.x
    ax.plot(knots, WAYPOINTS[:, 3], "ko", label="waypoints")
    ax.axhspan(UPPER, 0.3, color="0.85", label="outside the range")
    ax.axhline(UPPER, color="0.4", lw=0.8)
    ax.set_xlabel("path parameter s")
    ax.set_ylabel("panda_joint4 [rad]")
    ax.set_ylim(-2.8, 0.3)
    ax.legend(loc="lower right")
    ax.set_title("the quintic overshoots its last waypoint by 0.17 rad, out of the range;\nthe monotone shape does not", fontsize=10)
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
