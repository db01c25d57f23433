# A small study that runs in a few minutes on 2 cores: the 2D environments, five of Table I's
# configurations, 8 runs of 3 s each (3 x 5 x 8 = 120 runs, about 4 minutes on 2 cores).
#   build/gbt bench examples/bench/quick.yaml --out-dir bench-quick
# RRBT stays in as the baseline: the env2 ratio (ratios below) is RRBT's median time to the first
# solution over that of "B-SST (W2, 0.2 p_bias)" on env2_narrow_passage, measured in the same run;
# table.md reports it in its Speed-up section and gbt bench prints it at the end.
name: quick
time: 3
runs: 8
first_seed: 1
cost_times: [0.5, 1, 2]
scenes:
  - {file: ../scenes/env1_open.yaml, group: 2D system}
  - {file: ../scenes/env2_narrow_passage.yaml, group: 2D system}
  - {file: ../scenes/env3_block.yaml, group: 2D system}
configs:
  - {label: RRBT, planner: rrbt, metric: wasserstein}
  - {label: B-RRT (W2), planner: rrt, metric: wasserstein, p_bias: 0.0}
  - {label: B-SST (l2), planner: sst, metric: euclidean, p_bias: 0.0}
  - {label: B-SST (W2), planner: sst, metric: wasserstein, p_bias: 0.0}
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
ratios:
  - {scene: env2_narrow_passage, baseline: RRBT, config: "B-SST (W2, 0.2 p_bias)"}
