#!/usr/bin/env python3
"""Runs a small Table-I-style study with the gbt command line and prints a Markdown table.

Each run is one `gbt plan` process (single-threaded planner), several in parallel. Reported per
planner configuration and scene: solved runs, time to first solution, cost of the first solution
and cost at the time limit, as mean +- standard error of the mean over the solved runs.
Usage: scripts/study.py [--gbt build/gbt] [--seeds 10] [--time 10] [--jobs 2] [--out DIR]
"""
import argparse
import concurrent.futures as cf
import json
import math
import os
import subprocess

SCENES = ["env1_open", "env2_narrow_passage", "env3_block"]
CONFIGS = [
    ("B-RRT (l2)", "rrt", "euclidean", 0.0),
    ("B-RRT (W2)", "rrt", "wasserstein", 0.0),
    ("B-RRT (W2, 0.2 p_bias)", "rrt", "wasserstein", 0.2),
    ("B-SST (l2)", "sst", "euclidean", 0.0),
    ("B-SST (W2)", "sst", "wasserstein", 0.0),
    ("B-SST (W2, 0.2 p_bias)", "sst", "wasserstein", 0.2),
]


def run(gbt, root, out, scene, cfg, seed, time):
    label, planner, metric, bias = cfg
    path = os.path.join(out, f"{scene}-{planner}-{metric}-{bias}-{seed}.json")
    cmd = [gbt, "plan", os.path.join(root, "examples", "scenes", scene + ".yaml"), "--planner", planner,
           "--metric", metric, "--sampling-bias", str(bias), "--seed", str(seed), "--time", str(time),
           "--out", path, "--svg", "", "-q"]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    with open(path) as f:
        plan = json.load(f)
    hist = plan.get("cost_history") or []
    return scene, label, {
        "solved": bool(plan["exact"]),
        "t_first": plan["time_to_first_solution"],
        "c_first": hist[0][1] if hist else None,
        "c_end": plan["cost"] if plan["exact"] else None,
        "iterations": plan["iterations"],
        "planning_time": plan["planning_time"],
    }


def stat(values):
    values = [v for v in values if v is not None]
    if not values:
        return "—"
    m = sum(values) / len(values)
    if len(values) < 2:
        return f"{m:.3g}"
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))
    return f"{m:.4g} ± {sd / math.sqrt(len(values)):.2g}"


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument("--gbt", default=os.path.join(root, "build", "gbt"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--time", type=float, default=10.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/gbt-study")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = {}
    with cf.ThreadPoolExecutor(args.jobs) as pool:
        futs = [pool.submit(run, args.gbt, root, args.out, s, c, seed, args.time)
                for s in SCENES for c in CONFIGS for seed in range(1, args.seeds + 1)]
        for f in cf.as_completed(futs):
            scene, label, r = f.result()
            results.setdefault((scene, label), []).append(r)
    print(f"{args.seeds} seeds, {args.time:g} s limit, {args.jobs} runs in parallel; mean ± s.e.m. over solved runs\n")
    for scene in SCENES:
        print(f"### {scene}\n")
        print("| planner | solved | time to 1st (s) | cost 1st | cost at limit | iterations/s |")
        print("|---|---|---|---|---|---|")
        for cfg in CONFIGS:
            rs = results.get((scene, cfg[0]), [])
            ok = [r for r in rs if r["solved"]]
            rate = [r["iterations"] / r["planning_time"] for r in rs if r["planning_time"] > 0]
            print(f"| {cfg[0]} | {len(ok)}/{len(rs)} | {stat([r['t_first'] for r in ok])} | "
                  f"{stat([r['c_first'] for r in ok])} | {stat([r['c_end'] for r in ok])} | {stat(rate)} |")
        print()


if __name__ == "__main__":
    main()
