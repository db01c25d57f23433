# Reaching the goal's chance constraint: belief-SST's goal-sample options on the scenes whose first
# solution is slow (the linearized unicycle, the 3D window, the 6D forest), 10 runs of 10 s per
# cell (5 scenes x 4 configurations x 10 runs x 10 s = 33 CPU minutes; 17 minutes on 2 cores):
#   build/gbt bench examples/bench/goal.yaml --out-dir bench-goal
# "B-SST (W2, 0.2 p_bias)" is belief-SST with its defaults (certain_goal and goal_stop on); the
# other rows switch certain_goal off (goal samples choose between the selections like any other
# sample), goal_stop off (an extension ends only where its random duration ends, not at the first
# step whose belief satisfies the goal), or both (the previous defaults).
name: goal
time: 10
runs: 10
first_seed: 1
cost_times: [1, 2, 5, 10]
scenes:
  - {name: unicycle_env1, file: ../scenes/unicycle_env1.yaml, group: Linearized unicycle}
  - {name: unicycle_env2, file: ../scenes/unicycle_env2.yaml, group: Linearized unicycle}
  - {name: unicycle_env3, file: ../scenes/unicycle_env3.yaml, group: Linearized unicycle}
  - {file: ../scenes/uav3d_window.yaml, group: 3D single integrator}
  - {file: ../scenes/uav3d_forest.yaml, group: 6D double integrator}
configs:
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
  - label: "B-SST (W2, 0.2 p_bias), certain_goal off"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {certain_goal: 0}
  - label: "B-SST (W2, 0.2 p_bias), goal_stop off"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {goal_stop: 0}
  - label: "B-SST (W2, 0.2 p_bias), certain_goal and goal_stop off"
    planner: sst
    metric: wasserstein
    p_bias: 0.2
    params: {certain_goal: 0, goal_stop: 0}
