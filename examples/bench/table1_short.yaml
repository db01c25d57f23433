# Table I in short: the paper's baseline RRBT and its best configuration, belief-SST (W2, 0.2
# p_bias), on the 2D system and the linearized unicycle in the three environments, 10 runs of
# 10 s per cell (6 scenes x 2 configurations x 10 runs x 10 s = 20 CPU minutes; 10 minutes on
# 2 cores). table1.yaml is the full table (seven configurations, 100 runs).
#   build/gbt bench examples/bench/table1_short.yaml --out-dir bench-table1-short
name: table1_short
time: 10
runs: 10
first_seed: 1
cost_times: [1, 2, 5, 10]
scenes:
  - {name: env1_open, file: ../scenes/env1_open.yaml, group: 2D system}
  - {name: env2_narrow_passage, file: ../scenes/env2_narrow_passage.yaml, group: 2D system}
  - {name: env3_block, file: ../scenes/env3_block.yaml, group: 2D system}
  - {name: unicycle_env1, file: ../scenes/unicycle_env1.yaml, group: Linearized unicycle}
  - {name: unicycle_env2, file: ../scenes/unicycle_env2.yaml, group: Linearized unicycle}
  - {name: unicycle_env3, file: ../scenes/unicycle_env3.yaml, group: Linearized unicycle}
configs:
  - {label: RRBT, planner: rrbt, metric: wasserstein}
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
# RRBT's median time to the first solution over belief-SST's, on every scene (no scene given).
ratios:
  - {baseline: RRBT, config: "B-SST (W2, 0.2 p_bias)"}
