"""How exact the B-spline time law t(s) is inside spans: t(s) at random s against scipy's adaptive quadrature of
∫ ds/√z from the span's start, on jerk-limited B-spline plans (Racer3, eight seeded random paths, N = 20 and
100) that rest, rest with free ends, stop halfway, or end (or start and end) slowly moving, and on one without a
jerk limit ending at 0.003 1/s (issue 9, class 1: near such a slow moving end t(s) was off by up to 3.5e-5 s).

    .venv/bin/python benchmarks/time_law_accuracy.py

Prints the number of plans and the largest |t(s) − reference| relative to the duration (docs/methods.md).
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.integrate import quad

import pathpacer as pp

ENDS = (dict(), dict(start_acceleration="free", end_acceleration="free"), dict(stops=[0.5]), dict(end_speed=0.01),
        dict(start_speed=0.002, end_speed=0.001), dict(limits=None, end_speed=0.003))


def main():
    robot = pp.robots.racer3()
    jerk = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)
    rng = np.random.default_rng(1)
    worst, plans = 0.0, 0
    for seed in range(8):
        path = pp.paths.random_joint_path(robot, seed)
        for ends in ENDS:
            ends = dict(ends)
            limits = ends.pop("limits", jerk)
            for grid in (20, 100):
                try:
                    profile = pp.plan(path, limits, robot=robot, method="bspline", grid=grid, **ends).profile
                except pp.PathpacerError:
                    continue
                plans += 1
                z, breaks = profile.basis.spline(profile.p), profile._breaks
                for s in rng.uniform(0.0, 1.0, 10):
                    j = np.searchsorted(breaks, s) - 1
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")  # quad's own roundoff notes near z ≈ 0
                        part = quad(lambda x: 1 / np.sqrt(max(z(x), 0.0)), breaks[j], s, epsabs=0, epsrel=1e-13,
                                    limit=200)[0]
                    error = abs(float(profile.time_at(s)) - profile._break_times[j] - part) / profile.duration_s
                    worst = max(worst, error)
    print(f"{plans} plans, 10 random s each: largest |t(s) - quad| / duration = {worst:.1e}")


if __name__ == "__main__":
    main()
