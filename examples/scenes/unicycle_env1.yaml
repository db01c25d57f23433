# Environment 1 of the paper (open workspace, no obstacles, no measurement region; geometry as in
# env1_open.yaml) with a second-order unicycle robot instead of the single integrator: the
# unicycle x' = v cos(phi), y' = v sin(phi), phi' = omega, v' = a under dynamic feedback
# linearization (De Luca, Oriolo, Vendittelli 2000) is planned as the 2D double integrator in
# (x, y, vx, vy); the plan's accelerations map back to (a, omega) (model/LinearizedUnicycle.h).
# The authors' later code had this model (branch TRO of their public code, GitHub
# qhho/GaussianBeliefTrees, "the reference" below) but records no noise values for it: those are gbt's choice, made so that
# the goal chance constraint is feasible without measurements (computation at the goal below).
name: unicycle_env1

# Reference: workspace [0,100]^2.
workspace: {bounds: [[0, 100], [0, 100]]}

# The paper's robot is a point.
robot: {radius: 0.0}

system:
  model: linearized_unicycle
  # Reference: dt = 0.1.
  dt: 0.1
  # Per-step process noise, positions then velocities: 5 cm position (as the double-integrator
  # example uav3d_double_integrator.yaml) and 0.5 cm/s velocity standard deviation per step. The
  # reference's 0.04 per step on the position was for a velocity-controlled robot; on a double
  # integrator velocity noise integrates into the position, and 0.04 would make the goal below
  # infeasible without measurements.
  process_noise:
    - [0.0025, 0, 0, 0]
    - [0, 0.0025, 0, 0]
    - [0, 0, 0.000025, 0]
    - [0, 0, 0, 0.000025]
  # Discrete LQR weights (state I, control 0.1 I): at dt = 0.1 the gain per axis is
  # K = [2.5857 3.4434] (position, velocity), one of the gains seen in the reference, with
  # closed-loop spectral radius 0.90. (The reference's other gain, [0.0316 0.3054], contracts
  # Lambda with a time constant of about 6.5 s and lets it grow over the whole path.)
  feedback_gain: {state_weight: 1.0, control_weight: 0.1}
  # Accelerations (the linearized input, m/s^2) of +-2 per axis: gbt's choice, a gentle ground
  # robot that turns at full speed v = 5 m/s with radius v^2 / |u| >= 8.8 m.
  control_bounds: [-2, 2]
  # Reference: surge speed v clamped to [0.05, 5]; the box +-5 per axis bounds each velocity
  # component by 5 m/s (the speed by 5 sqrt(2)).
  velocity_bounds: [-5, 5]
  # Minimum nominal speed at every step, away from the singularity v = 0. The reference's 0.05
  # m/s is below |u_max| dt / 2 = 0.141 m/s, which would let the speed reach 0 between steps;
  # the default |u_max| dt = 0.283 m/s keeps it at least 0.141 m/s everywhere, so the mapped-back
  # turn rate stays below |u| / v <= 20 rad/s.
  min_speed: 0.283
  # Reference: 1-20 propagation steps per control.
  steps: [1, 20]

# Environment 1 has neither measurement regions nor obstacles.
measurement_regions: []
obstacles: []

# Reference: start position (10, 10) with Sigma_0 = 5 I on the position. The unicycle starts moving
# towards the goal at 1 m/s per axis (speed 1.41 m/s, heading 45 degrees): a start at rest is the
# linearization's singularity. Velocity standard deviation 5 cm/s (gbt's choice).
start:
  mean: [10, 10, 1, 1]
  covariance:
    - [5, 0, 0, 0]
    - [0, 5, 0, 0]
    - [0, 0, 0.0025, 0]
    - [0, 0, 0, 0.0025]

# Goal: the ball of env1_open.yaml (centre (90, 90), radius 10; its inscribed 16-gon admits a
# position sigma <= 3.587 with the mean at the centre, see there). Without measurements Sigma
# follows the open-loop double integrator: per axis, after N steps
# Sigma_pp = 5 + 0.0025 N + dt^2 N^2 0.0025 + dt^2 0.000025 N^3 / 3 (leading terms). The straight
# line of 113.1 m takes about 180 steps (2 s to accelerate from 1.41 m/s to 7.07 m/s at 2.83 m/s^2,
# then 5 sqrt(2) m/s): sigma = 2.6 m; sigma reaches 3.59 m after about 358 steps, so the goal is
# feasible with margin for detours.
goal: {ball: {center: [90, 90], radius: 10}}

# Reference: P_safe = 0.95 in the paper's benchmarks; sum_of_bounds is gbt's default checker.
# measurement_margin as in the other scenes (there are no regions here).
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}

# Reference: SST with selection radius 5, pruning radius 1, goal bias 0.05, sampling bias 0.2.
# lambda_low 0.1 (as uav3d_double_integrator.yaml: the velocity variances stay far below the
# reference's 0.5). lambda_max: 20 m^2 on the positions as in env1_open.yaml, 1 m^2/s^2 on the
# velocities (the start's 0.0025 grows by 0.000025 per step, feedback keeps Lambda smaller).
planner:
  name: sst
  metric: wasserstein
  time: 10
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.1
  lambda_max: [20, 20, 1, 1]
  selection_radius: 5.0
  pruning_radius: 1.0
