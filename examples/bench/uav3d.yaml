# The 3D study: UAV scenes (3D single integrator and 6D double integrator) with RRBT as the
# baseline, 10 runs of 10 s per cell (4 scenes x 4 configurations x 10 runs x 10 s = 27 CPU
# minutes; under 15 minutes on 2 cores):
#   build/gbt bench examples/bench/uav3d.yaml --out-dir bench-uav3d
# uav3d_window is the localize-then-pass case (the window can be passed only after a GPS fix).
# A short run: add --runs 3 --time 5.
name: uav3d
time: 10
runs: 10
first_seed: 1
cost_times: [1, 2, 5, 10]
scenes:
  - {file: ../scenes/uav3d_window.yaml, group: 3D single integrator}
  - {file: ../scenes/uav3d_mesh_single.yaml, group: 3D single integrator}
  - {file: ../scenes/uav3d_double_integrator.yaml, group: 6D double integrator}
  - {file: ../scenes/uav3d_forest.yaml, group: 6D double integrator}
configs:
  - {label: RRBT, planner: rrbt, metric: wasserstein}
  - {label: B-SST (l2), planner: sst, metric: euclidean, p_bias: 0.0}
  - {label: B-SST (W2), planner: sst, metric: wasserstein, p_bias: 0.0}
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
