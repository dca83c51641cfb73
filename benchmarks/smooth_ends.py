"""Zero end accelerations against free ones: the duration each costs, and q̈, q⃛ near the start (docs/methods.md,
"Starting and stopping", and docs/figures/smooth-start.png).

Seeded random Racer3 paths (pathpacer.paths.random_joint_path) and the paper's path A, method "bspline",
N = 100, the Racer3's limits with its jerk limit at 100 % and 50 %. Each pair is planned side by side; the
table gives the durations and the largest |q̈| at t = 0 and t = T against the acceleration limit, and whether
the 1 kHz samples pass `pathpacer check` (jerk by finite differences with a rest sample padded before t = 0
and after T).

Run: .venv/bin/python benchmarks/smooth_ends.py [--seeds 10] [--figure docs/figures/smooth-start.png]
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np

import pathpacer as pp
from pathpacer.check import check_samples, passed


def pair(path, robot, share):
    limits = pp.Limits(jerk=share * pp.robots.RACER3_JERK_LIMIT)
    zero = pp.plan(path, limits, robot=robot, method="bspline", grid=100)
    free = pp.plan(path, limits, robot=robot, method="bspline", grid=100, start_acceleration="free",
                   end_acceleration="free")
    return zero, free


def ends(result):
    samples = result.sample(1e-3)
    a = result.limits["acceleration"]
    start = float(np.abs(a.ratio(samples.qdd[0])).max())
    end = float(np.abs(a.ratio(samples.qdd[-1])).max())
    return samples, start, end, passed(check_samples(samples, result.trajectory.robot, result.limits))


def figure(path, robot, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    zero, free = pair(path, robot, 1.0)
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for column, (label, result) in enumerate((("end_acceleration=0 (the default with a jerk limit)", zero),
                                              ('end_acceleration="free"', free))):
        t = np.linspace(0.0, 0.06, 601)
        at = result.trajectory.at_time(t)
        # a rest sample before t = 0: what a controller holding the robot before the start commands
        before = np.linspace(-0.01, 0.0, 11)[:-1]
        t_all = np.concatenate([before, t])
        qdd = np.concatenate([np.zeros((before.size, at.qdd.shape[1])), at.qdd])
        qddd = np.concatenate([np.zeros((before.size, at.qdd.shape[1])), at.qddd])
        a_lim, j_lim = result.limits["acceleration"].upper, result.limits["jerk"].upper
        for j in range(qdd.shape[1]):
            axes[0, column].plot(1e3 * t_all, qdd[:, j] / a_lim[j], label=f"joint {j + 1}")
            axes[1, column].plot(1e3 * t_all, qddd[:, j] / j_lim[j])
        axes[0, column].set_title(label, fontsize=10)
        axes[1, column].set_xlabel("t [ms]")
        if result is free:  # the step at t = 0 is an unbounded jerk: a Dirac pulse the samples cannot show
            axes[1, column].annotate("", (0, 2.0), (0, 0), arrowprops=dict(arrowstyle="-|>", lw=1.5, color="k"))
            axes[1, column].text(2, 1.55, "the step of q̈ at t = 0:\nan unbounded jerk", fontsize=9)
        for row in range(2):
            axes[row, column].axhline(1.0, color="grey", lw=0.6, ls="--")
            axes[row, column].axhline(-1.0, color="grey", lw=0.6, ls="--")
            axes[row, column].set_ylim(-2.0, 2.0)
    axes[0, 0].set_ylabel("q̈ / acceleration limit")
    axes[1, 0].set_ylabel("q⃛ / jerk limit")
    axes[0, 1].legend(fontsize=8, ncol=2)
    fig.suptitle("Racer3, path A, method 'bspline', N = 100, the Racer3's default limits: the first 60 ms", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--figure", default="docs/figures/smooth-start.png")
    args = parser.parse_args()
    robot = pp.robots.racer3()
    paths = [("A", pp.paths.paper("A"))] + [(f"random {s}", pp.paths.random_joint_path(robot, s))
                                            for s in range(args.seeds)]
    print("| path | jerk limit | free [s] | zero [s] | cost | q̈(0), q̈(T) / limit, free | zero | check passes: free, zero |")
    print("|---|---|---|---|---|---|---|---|")
    costs = {1.0: [], 0.5: []}
    for name, path in paths:
        for share in (1.0, 0.5):
            zero, free = pair(path, robot, share)
            _, zs, ze, zp = ends(zero)
            _, fs, fe, fp = ends(free)
            cost = zero.duration_s / free.duration_s - 1
            costs[share].append(cost)
            print(f"| {name} | {100 * share:.0f} % | {free.duration_s:.4f} | {zero.duration_s:.4f} | "
                  f"{100 * cost:+.2f} % | {fs:.2f}, {fe:.2f} | {zs:.0e}, {ze:.0e} | {fp}, {zp} |", flush=True)
    for share, values in costs.items():
        print(f"jerk limit {100 * share:.0f} %: median cost {100 * statistics.median(values):+.2f} % "
              f"(from {100 * min(values):+.2f} to {100 * max(values):+.2f} %)")
    figure(pp.paths.paper("A"), robot, args.figure)
    print(f"figure: {args.figure}")


if __name__ == "__main__":
    main()
