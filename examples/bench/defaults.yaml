# Belief-SST's defaults against the previous ones, with RRBT as the baseline, on the six scenes of
# Table I and the four 3D/6D scenes of issue 11 (the 3D localize-then-pass window, the mesh scene,
# the double integrator and the forest): the ablation of what the defaults certain_goal,
# goal_stop, branch_bound, improvement_bias and shortcut_bias bought together.
# "previous defaults" switches all five off, which restores the planner (and its random numbers)
# of the release before them.
# 10 scenes x 3 configurations x 10 runs x 10 s = 50 CPU minutes, e.g. --threads 2.
name: defaults
time: 10
runs: 10
first_seed: 1
cost_times: [0.5, 1, 2, 5, 10]
scenes:
  - {name: env1_open, file: ../scenes/env1_open.yaml, group: 2D system}
  - {name: env2_narrow_passage, file: ../scenes/env2_narrow_passage.yaml, group: 2D system}
  - {name: env3_block, file: ../scenes/env3_block.yaml, group: 2D system}
  - {name: unicycle_env1, file: ../scenes/unicycle_env1.yaml, group: Linearized unicycle}
  - {name: unicycle_env2, file: ../scenes/unicycle_env2.yaml, group: Linearized unicycle}
  - {name: unicycle_env3, file: ../scenes/unicycle_env3.yaml, group: Linearized unicycle}
  - {file: ../scenes/uav3d_window.yaml, group: 3D single integrator}
  - {file: ../scenes/uav3d_mesh_single.yaml, group: 3D single integrator}
  - {file: ../scenes/uav3d_double_integrator.yaml, group: 6D double integrator}
  - {file: ../scenes/uav3d_forest.yaml, group: 6D double integrator}
configs:
  - {label: RRBT, planner: rrbt, metric: wasserstein}
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
  - label: "B-SST (W2, 0.2 p_bias), previous defaults"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {certain_goal: 0, goal_stop: 0, branch_bound: 0, improvement_bias: 0, shortcut_bias: 0}
