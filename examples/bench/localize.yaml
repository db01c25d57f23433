# Localize-then-pass: the scenes where a path must first gain a measurement fix (deep enough in
# the region for the 3-sigma measurement margin) and then pass a narrow opening, with RRBT as the
# baseline and belief-SST's selection options as an ablation, 10 runs of 10 s per cell
# (2 scenes x 6 configurations x 10 runs x 10 s = 20 CPU minutes; 10 minutes on 2 cores):
#   build/gbt bench examples/bench/localize.yaml --out-dir bench-localize
# "B-SST (W2, 0.2 p_bias)" is belief-SST with its defaults; the other B-SST rows switch one option
# off: certain_point (the certain selection targets the sample's mean as a point belief),
# certain_selection (no certain selection at all: the paper's best-near selection), or switch
# sigma_dominance on (witnesses keep the Pareto front in cost and tr Sigma) or certain_goal off
# (goal samples choose between the selections like any other sample).
name: localize
time: 10
runs: 10
first_seed: 1
cost_times: [0.5, 1, 2, 5, 10]
scenes:
  - {file: ../scenes/env2_narrow_passage.yaml, group: 2D system}
  - {file: ../scenes/uav3d_window.yaml, group: 3D single integrator}
configs:
  - {label: RRBT, planner: rrbt, metric: wasserstein}
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
  - label: "B-SST (W2, 0.2 p_bias), certain_point off"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {certain_point: 0}
  - label: "B-SST (W2, 0.2 p_bias), certain_selection 0"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {certain_selection: 0}
  - label: "B-SST (W2, 0.2 p_bias), sigma_dominance on"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {sigma_dominance: 1}
  - label: "B-SST (W2, 0.2 p_bias), certain_goal off"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {certain_goal: 0}
