#!/usr/bin/env python3
"""A small study: plans a scene with several seeds and planners and plots the best cost against
planning time (each run's cost history), with the median over the seeds.

    PYTHONPATH=build/python python3 examples/python/cost_vs_time.py [SCENE] [--time 3] [--seeds 4] [--out cost.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gbt  # noqa: E402

SCENES = pathlib.Path(__file__).resolve().parents[1] / "scenes"


def best_cost_at(history, times):
    """The best cost found by each time (inf before the first solution)."""
    out = np.full(len(times), np.inf)
    for t, cost in history:
        out[times >= t] = np.minimum(out[times >= t], cost)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scene", nargs="?", default=str(SCENES / "env2_narrow_passage.yaml"))
    parser.add_argument("--time", type=float, default=3.0, help="planning time per run (s)")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--planners", default="sst,rrbt", help="comma-separated planner names")
    parser.add_argument("--out", default="cost.png")
    args = parser.parse_args()
    scene = gbt.load_scene(args.scene)
    times = np.linspace(0, args.time, 200)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for color, planner in zip(plt.rcParams["axes.prop_cycle"].by_key()["color"], args.planners.split(",")):
        curves = []
        for seed in range(1, args.seeds + 1):
            plan = gbt.Problem(scene, planner=planner, seed=seed).solve(args.time)
            print(f"{planner} seed {seed}: exact {plan.exact}, cost {plan.cost:.2f}, first solution "
                  f"{plan.time_to_first_solution:.2f} s, {plan.iterations} iterations")
            curve = best_cost_at(plan.cost_history, times)
            curves.append(curve)
            ax.step(times, curve, where="post", color=color, alpha=0.3, lw=0.8)
        ax.step(times, np.median(np.array(curves), axis=0), where="post", color=color, lw=2,
                label=f"{planner} (median of {args.seeds})")
    ax.set_xlabel("planning time (s)")
    ax.set_ylabel("best cost (nominal path length)")
    ax.set_title(f"{scene.name}: cost against time")
    ax.legend()
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
