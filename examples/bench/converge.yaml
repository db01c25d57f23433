# Belief-SST's solution cost over time against RRBT, on the narrow passage and the two 3D single
# integrator scenes: belief-SST as before this study (SST's pruning alone), with branch and bound,
# with shortcuts of the best path, and with sampling near the best path too (the default),
# 10 runs of 10 s per cell (3 scenes x 5 configurations x 10 runs x 10 s = 25 CPU minutes):
#   build/gbt bench examples/bench/converge.yaml --out-dir bench-converge --threads 1
name: converge
time: 10
runs: 10
first_seed: 1
cost_times: [1, 2, 5, 10]
scenes:
  - {file: ../scenes/env2_narrow_passage.yaml, group: 2D system}
  - {file: ../scenes/uav3d_window.yaml, group: 3D single integrator}
  - {file: ../scenes/uav3d_mesh_single.yaml, group: 3D single integrator}
configs:
  - {label: RRBT, planner: rrbt, metric: wasserstein}
  - label: "B-SST (W2, 0.2 p_bias), before"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {branch_bound: 0, shortcut_bias: 0, improvement_bias: 0}
  - label: "B-SST (W2, 0.2 p_bias), branch_bound only"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {shortcut_bias: 0, improvement_bias: 0}
  - label: "B-SST (W2, 0.2 p_bias), improvement_bias 0"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {improvement_bias: 0}
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
