# The 3D study in short: the UAV scenes of uav3d.yaml with RRBT and belief-SST (W2, 0.2 p_bias)
# only, 10 runs of 10 s per cell (4 scenes x 2 configurations x 10 runs x 10 s = 13 CPU minutes;
# under 7 minutes on 2 cores):
#   build/gbt bench examples/bench/uav3d_rrbt.yaml --out-dir bench-uav3d-rrbt
name: uav3d_rrbt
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
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
# RRBT over belief-SST on every scene (table.md: Speed-up).
ratios:
  - {baseline: RRBT, config: "B-SST (W2, 0.2 p_bias)"}
