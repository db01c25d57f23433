#!/usr/bin/env python3
"""Plans a 2D scene and plots it with matplotlib: obstacles, measurement regions, goal, the
planner's tree, the path and 2-sigma ellipses of Sigma + Lambda.

    PYTHONPATH=build/python python3 examples/python/plan_and_plot.py [SCENE] [--time 3] [--out plan.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Circle, Ellipse, Polygon, Rectangle  # noqa: E402

import gbt  # noqa: E402

SCENES = pathlib.Path(__file__).resolve().parents[1] / "scenes"


def region_patch(region, **style):
    if region.kind == gbt.Region.Kind.BOX:
        lo, hi = region.min, region.max
        return Rectangle(lo, *(hi - lo), **style)
    if region.kind == gbt.Region.Kind.POLYGON:
        return Polygon(np.array(region.vertices), closed=True, **style)
    return Circle(region.center, region.radius, **style)


def ellipse(mean, cov, sigmas=2.0, **style):
    """The sigmas-sigma ellipse of a 2 x 2 covariance."""
    values, vectors = np.linalg.eigh(cov)
    angle = np.degrees(np.arctan2(vectors[1, 1], vectors[0, 1]))
    width, height = 2 * sigmas * np.sqrt(values[::-1])
    return Ellipse(mean, width, height, angle=angle, **style)


def plot(scene, plan, path, every=5):
    fig, ax = plt.subplots(figsize=(7, 7))
    for r in scene.measurement_regions:
        ax.add_patch(region_patch(r.region, color="tab:green", alpha=0.2))
    for o in scene.obstacles:
        if o.is_mesh:
            print(f"note: mesh obstacle {o.mesh_file} is not drawn")
            continue
        ax.add_patch(region_patch(o.region, color="0.3"))
    ax.add_patch(region_patch(scene.goal, color="tab:orange", alpha=0.4))
    if len(plan.tree):
        ax.add_collection(LineCollection(plan.tree, colors="0.75", linewidths=0.4))
    means = plan.means[:, :2]
    ax.plot(means[:, 0], means[:, 1], color="tab:blue", lw=2, label="nominal path")
    cov = (plan.sigma + plan.lambda_)[:, :2, :2]
    for k in range(0, len(plan), every):
        ax.add_patch(ellipse(means[k], cov[k], fill=False, color="tab:red", lw=0.8))
    ax.set_xlim(scene.workspace_lower[0], scene.workspace_upper[0])
    ax.set_ylim(scene.workspace_lower[1], scene.workspace_upper[1])
    ax.set_aspect("equal")
    status = "exact" if plan.exact else "not exact"
    ax.set_title(f"{scene.name}: {status}, cost {plan.cost:.1f}, {plan.iterations} iterations\n"
                 f"2σ ellipses of Σ+Λ every {every} steps")
    ax.legend(loc="lower right")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    print(f"wrote {path}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scene", nargs="?", default=str(SCENES / "env2_narrow_passage.yaml"))
    parser.add_argument("--time", type=float, default=3.0, help="planning time (s)")
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--out", default="plan.png")
    args = parser.parse_args()
    scene = gbt.load_scene(args.scene)
    if scene.workspace_dim != 2:
        raise SystemExit("plan_and_plot.py draws 2D scenes")
    plan = gbt.Problem(scene, seed=args.seed).solve(args.time, progress=print)
    print(plan)
    plot(scene, plan, args.out)


if __name__ == "__main__":
    main()
