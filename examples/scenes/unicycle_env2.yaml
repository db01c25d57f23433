# Environment 2 of the paper (the narrow passage; geometry as in env2_narrow_passage.yaml) with the
# linearized second-order unicycle of unicycle_env1.yaml instead of the single integrator
# (model/LinearizedUnicycle.h). Reference: the authors' public code, GitHub
# qhho/GaussianBeliefTrees (branch TRO for the unicycle).
name: unicycle_env2

# Reference: workspace [0,100]^2.
workspace: {bounds: [[0, 100], [0, 100]]}

# The paper's robot is a point.
robot: {radius: 0.0}

# The system of unicycle_env1.yaml.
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

# Reference: measurement region [50,100]x[0,30] in the narrow-passage config; R = 0.01 I from the
# paper's figure caption (the position is measured: C = [I 0]).
measurement_regions:
  - {box: {min: [50, 0], max: [100, 30]}, noise: 0.01}

# Reference: obstacles [0,43]x[50,80] and [50,100]x[50,80], leaving a 7 m gap at x in [43, 50].
obstacles:
  - {box: {min: [0, 50], max: [43, 80]}}
  - {box: {min: [50, 50], max: [100, 80]}}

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

# Goal: the ball of env1_open.yaml (centre (90, 90), radius 10). The route through the gap
# (10,10) -> (46.5, 40) -> (46.5, 80) -> (90, 90) is about 47 + 40 + 45 = 132 m, 190 to 270 steps
# at 5 to 7 m/s. Without measurement Sigma would reach sigma = 2.6 to 3.0 m at the goal (see
# unicycle_env1.yaml), close to the limit 3.587; the measurement region [50,100]x[0,30] resets the
# position variance to about 0.01, after which about 130 steps remain to the goal (sigma < 1 m).
# The gap is 7 m wide: passing it in the middle with sum_of_bounds at Delta = 0.05 needs
# Phi(-3.5 / sigma) <= 0.025 per wall, i.e. sigma <= 3.5 / 1.96 = 1.79 m, which again needs the
# measurement region first.
goal: {ball: {center: [90, 90], radius: 10}}

# Reference: P_safe = 0.95 in the paper's benchmarks; sum_of_bounds is gbt's default checker.
# measurement_margin: planning counts on a measurement only where the 3-sigma box of the predicted
# position belief lies inside the region (as in the other scenes).
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}

# Reference: SST with selection radius 5, pruning radius 1, goal bias 0.05, sampling bias 0.2.
# lambda_low 0.1 (as uav3d_double_integrator.yaml: the velocity variances stay far below the
# reference's 0.5). lambda_max: 20 m^2 on the positions as in env1_open.yaml, 1 m^2/s^2 on the
# velocities (the start's 0.0025 grows by 0.000025 per step, feedback keeps Lambda smaller).
# time: 30 s instead of 10 (gbt's choice, as the 6D uav3d_double_integrator.yaml takes 20): the
# 4D state with +-2 m/s^2 makes the way through the measurement region and the passages slower to
# find than for the single integrator (seed 1 on this 2-core machine: first solution after about
# 21 s).
planner:
  name: sst
  metric: wasserstein
  time: 30
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.1
  lambda_max: [20, 20, 1, 1]
  selection_radius: 5.0
  pruning_radius: 1.0
