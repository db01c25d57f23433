#!/usr/bin/env python3
"""Compares the chance checkers on a mesh world: each checker's bound on P(collision) against a
Monte Carlo estimate (with its Clopper-Pearson interval) on random beliefs near the obstacles,
plotted on log axes; a sound checker stays on or above the diagonal.

    PYTHONPATH=build/python python3 examples/python/compare_checkers.py [SCENE] [--samples 100] [--out checkers.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gbt  # noqa: E402

SCENES = pathlib.Path(__file__).resolve().parents[1] / "scenes"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scene", nargs="?", default=str(SCENES / "maze2d_mesh.yaml"))
    parser.add_argument("--samples", type=int, default=100, help="random beliefs")
    parser.add_argument("--mc-samples", type=int, default=20000, help="Monte Carlo samples per belief")
    parser.add_argument("--out", default="checkers.png")
    args = parser.parse_args()
    scene = gbt.load_scene(args.scene)
    rows = gbt.check(scene, samples=args.samples, mc_samples=args.mc_samples, per_belief=True)
    table = gbt.check(scene, samples=args.samples, mc_samples=args.mc_samples)
    for i, name in enumerate(table["checker"]):
        print(f"{name:15s} mean bound {table['mean_bound'][i]:.4g}  mean MC {table['mean_mc'][i]:.4g}  "
              f"median ratio {table['median_ratio'][i]:.3g}  unsound {table['unsound'][i]}  "
              f"{table['us_per_check'][i]:.3g} us/check")

    floor = 0.5 / args.mc_samples  # where an estimate of 0 is drawn on log axes
    fig, ax = plt.subplots(figsize=(6.5, 6))
    for name in table["checker"]:
        sel = rows["checker"] == name
        mc = np.maximum(rows["mc_estimate"][sel], floor)
        err = np.vstack([mc - np.maximum(rows["mc_lower"][sel], floor),
                         np.maximum(rows["mc_upper"][sel], floor) - mc])
        ax.errorbar(mc, np.maximum(rows["bound"][sel], floor), xerr=err, fmt="o", ms=3, alpha=0.6,
                    elinewidth=0.5, label=name)
    ax.plot([floor, 1], [floor, 1], "k--", lw=1, label="bound = Monte Carlo")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Monte Carlo P(collision) (99.9 % family-wise intervals)")
    ax.set_ylabel("checker bound")
    ax.set_title(f"{scene.name}: {args.samples} beliefs")
    ax.legend()
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
