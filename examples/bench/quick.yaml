# A small study that runs in a few minutes on 2 cores: the 2D environments, four of Table I's
# configurations, 8 runs of 3 s each (3 x 4 x 8 = 96 runs, under 3 minutes on 2 cores).
#   build/gbt bench examples/bench/quick.yaml --out-dir bench-quick
# RRBT stays in as the baseline: the env2 ratio is RRBT's median time to first solution over that
# of "B-SST (W2, 0.2 p_bias)" on env2_narrow_passage (both in table.md of the same run).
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
