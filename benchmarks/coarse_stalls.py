"""How often the piecewise-linear profile stops or crawls on a coarse grid, and what the refinement of plan()
does about it: the sweep's Racer3 and planar2 problems, planned with method "linear" at N = 20, 21 and 30 by
both solvers, and by "socp" on the same grid for comparison.

    .venv/bin/python benchmarks/coarse_stalls.py [--cases 600] [--seed 0]

Prints, per plan that was refined, the grid it ended on and its duration against socp's, then the counts.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import warnings
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import sweep  # noqa: E402

import pathpacer as pp  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=600)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    counts, ratios = Counter(), []
    for seed in range(args.seed, args.seed + args.cases):
        case = sweep.draw(seed, robots=("racer3", "planar2"))
        for N in (20, 21, 30):
            a, path, limits, kwargs = sweep.build(dataclasses.replace(case, method="linear", grid=N))
            if isinstance(path, Exception):
                break
            for solver in (None, "highs"):
                counts["plans asked"] += 1
                try:
                    result = pp.plan(path, limits, robot=a.robot, solver=solver, **kwargs)
                except pp.PathpacerError as err:
                    counts[type(err).__name__] += 1
                    continue
                refined = result.grid.size - 1 - N
                if not any("refined" in note for note in result.notes):
                    continue
                counts[f"refined, {refined} nodes added"] += 1
                socp = pp.plan(path, limits, robot=a.robot, **dict(kwargs, method="socp"))
                ratios.append(result.duration_s / socp.duration_s)
                print(f"seed {seed} ({case.robot}, {case.path_kind}), N = {N}, solver {solver or 'reachability'}: "
                      f"N = {result.grid.size - 1}, {result.duration_s:.4g} s, socp {socp.duration_s:.4g} s",
                      flush=True)
    print(dict(counts))
    if ratios:
        print(f"refined linear / socp on the same grid: median {np.median(ratios):.4f}, max {np.max(ratios):.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
