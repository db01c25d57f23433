# A 3D localize-then-pass problem (not from the paper; every number is gbt's choice): a UAV
# modelled as a 3D single integrator (velocity control) starts with a poor position fix
# (Sigma_0 = 4 I, sigma 2 m) and must pass an 8 m x 8 m window in a wall. Flying straight to
# the window fails the chance constraint: Sigma grows by 0.04 m^2 per step to about 6 I at the
# wall (sigma 2.45 m), and each of the window's four faces at 4 m then costs Phi(-4 / 2.45),
# about 0.05, four times over Delta = 0.05. GPS is available only in a box beside the corridor
# (x in [30, 58], y in [0, 30]): inside it Sigma settles at 0.0083 I (as in
# env2_narrow_passage.yaml, Q = 0.04, R = 0.01). From its corner (58, 30) to the window centre
# (61, 50, 12) is about 20 steps at 10 m/s per axis, so Sigma is about 0.8 I there (sigma
# 0.9 m, 4.4 sigma to each face: 4 Phi(-4.4) = 2e-5). A pillar between the start and the wall
# blocks the straight line.
name: uav3d_window
workspace: {bounds: [[0, 100], [0, 100], [0, 30]]}
robot: {radius: 0.5}
system:
  model: single_integrator
  dt: 0.1
  process_noise: 0.04
  feedback_gain: 7.0
  control_bounds: [-10, 10]
  steps: [1, 20]
# GPS beside the corridor, at every height (the region extends above and below the workspace so
# that the 3-sigma margin does not shrink it vertically).
measurement_regions:
  - {box: {min: [30, 0, -1000], max: [58, 30, 1000]}, noise: 0.01}
obstacles:
  # The pillar.
  - {box: {min: [22, 40, 0], max: [27, 60, 30]}}
  # The wall at x in [60, 62] with the window y in [46, 54], z in [8, 16].
  - {box: {min: [60, 0, 0], max: [62, 46, 30]}}
  - {box: {min: [60, 54, 0], max: [62, 100, 30]}}
  - {box: {min: [60, 46, 0], max: [62, 54, 8]}}
  - {box: {min: [60, 46, 16], max: [62, 54, 30]}}
start: {mean: [10, 50, 12], covariance: 4.0}
goal: {ball: {center: [85, 50, 12], radius: 8}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}
planner:
  name: sst
  metric: wasserstein
  time: 10
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.5
  lambda_max: 20
  selection_radius: 5.0
  pruning_radius: 1.0
