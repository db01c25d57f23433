# The worked example of `system.model: linear` (docs/scene-format.md, "Model linear"): a ground
# robot whose velocity follows the commanded velocity with a first-order lag, in Environment 3's
# world (env3_block.yaml). Not from the paper; every number is gbt's choice.
#
# Continuous dynamics per axis (position p, velocity v, commanded velocity u, lag tau = 0.5 s):
#     p' = v,   v' = (u - v) / tau.
# Exact zero-order hold over dt = 0.1 s, with a = exp(-dt / tau) = exp(-0.2) = 0.818731:
#     p+ = p + tau (1 - a) v + (dt - tau (1 - a)) u = p + 0.0906346 v + 0.0093654 u
#     v+ = a v + (1 - a) u                           = 0.818731 v + 0.181269 u
# State order: the positions first (x, y), then the velocities (vx, vy), as every model requires.
# Open loop, A has the eigenvalues 1 (position) and 0.818731 (velocity): not stable, so the
# feedback gain must move the eigenvalue 1. K = [2 0 0 0; 0 2 0 0] feeds the position error back
# into the velocity command (u = u_nominal - 2 (x_hat - x_nominal)); per axis the closed loop
# A - B K = [0.98127 0.0906346; -0.362538 0.818731] has trace 1.8 and determinant 0.83626, so its
# eigenvalues are complex with modulus sqrt(0.83626) = 0.9145 < 1 (the parser checks this).
name: linear_lag

workspace: {bounds: [[0, 100], [0, 100]]}

robot: {radius: 0.0}

system:
  model: linear
  dt: 0.1
  A:
    - [1, 0, 0.0906346, 0]
    - [0, 1, 0, 0.0906346]
    - [0, 0, 0.818731, 0]
    - [0, 0, 0, 0.818731]
  B:
    - [0.0093654, 0]
    - [0, 0.0093654]
    - [0.181269, 0]
    - [0, 0.181269]
  # The position is measured (C is p x n = 2 x 4); measurement_regions[*].noise is then 2 x 2.
  C:
    - [1, 0, 0, 0]
    - [0, 1, 0, 0]
  # Per-step process noise: 5 cm position and 5 cm/s velocity standard deviation.
  Q:
    - [0.0025, 0, 0, 0]
    - [0, 0.0025, 0, 0]
    - [0, 0, 0.0025, 0]
    - [0, 0, 0, 0.0025]
  K:
    - [2, 0, 0, 0]
    - [0, 2, 0, 0]
  # Commanded velocities of +-10 m/s per axis (the input u).
  control_bounds: [-10, 10]
  # Bounds of the state entries beyond the position (vx, vy): the velocity never exceeds the
  # largest command, so +-10 m/s per axis.
  velocity_bounds: [-10, 10]
  steps: [1, 20]

# As env3_block.yaml: a measurement region around the start (R = 0.01 I on the measured position).
measurement_regions:
  - {box: {min: [0, 0], max: [50, 30]}, noise: 0.01}

obstacles:
  - {box: {min: [30, 50], max: [93, 80]}}

# The full state (4 numbers: x, y, vx, vy) and a 4 x 4 covariance: the robot stands still,
# position sigma 1 m, velocity sigma 0.1 m/s.
start:
  mean: [10, 10, 0, 0]
  covariance:
    - [1, 0, 0, 0]
    - [0, 1, 0, 0]
    - [0, 0, 0.01, 0]
    - [0, 0, 0, 0.01]

goal: {ball: {center: [90, 90], radius: 10}}

chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}

# lambda_max: one value per state entry (positions in m^2, velocities in m^2/s^2).
planner:
  name: sst
  metric: wasserstein
  time: 20
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.1
  lambda_max: [20, 20, 1, 1]
  selection_radius: 5.0
  pruning_radius: 1.0
