# A 3D example that is not from the paper: a multirotor UAV modelled as a double integrator
# (state: position x, y, z, then velocity) flying between buildings over a 100 m x 100 m block.
# GPS works only above z = 5 m; close to the ground (multipath between the walls) there is no
# fix. (A floor of 12 m, above the hall's roof, made the scene hard to solve once planning counts
# on a fix only 3 sigma inside the region: see chance.measurement_margin.) All numbers are gbt's choice, made so that
# the scene is plannable within the default time; the LQR weights reproduce the gain of the
# authors' later code (see system.feedback_gain).
name: uav3d_double_integrator

# 100 m x 100 m, ceiling 30 m.
workspace: {bounds: [[0, 100], [0, 100], [0, 30]]}

# A small multirotor: obstacles are inflated by 0.5 m.
robot: {radius: 0.5}

system:
  model: double_integrator
  dt: 0.1
  # Per-step process noise, positions first then velocities: 5 cm position and 10 cm/s velocity
  # standard deviation per step (written as a matrix to show the matrix form).
  process_noise:
    - [0.0025, 0, 0, 0, 0, 0]
    - [0, 0.0025, 0, 0, 0, 0]
    - [0, 0, 0.0025, 0, 0, 0]
    - [0, 0, 0, 0.01, 0, 0]
    - [0, 0, 0, 0, 0.01, 0]
    - [0, 0, 0, 0, 0, 0.01]
  # Discrete LQR weights (state I, control 0.1 I). At dt = 0.1 this gives per axis
  # K = [2.5857 3.4434] (position, velocity), the gain seen in the authors' later code (branch
  # TRO of GitHub qhho/GaussianBeliefTrees), with closed-loop spectral radius 0.90.
  feedback_gain: {state_weight: 1.0, control_weight: 0.1}
  # Accelerations of +-3 m/s^2 per axis and speeds of +-5 m/s per axis: a gentle multirotor.
  control_bounds: [-3, 3]
  velocity_bounds: [-5, 5]
  steps: [1, 20]

# GPS fix with 0.5 m standard deviation (R = 0.25 I on the measured position) above z = 5 m.
measurement_regions:
  # The region extends beyond the workspace: GPS does not stop at the workspace's walls or
  # ceiling, and the 3-sigma measurement margin must not shrink it there.
  - {box: {min: [-1000, -1000, 5], max: [1000, 1000, 1000]}, noise: 0.25}

# Buildings. The two towers reach the ceiling and must be flown around (a slalom: one rises from
# the south edge, the other from the north edge); the low hall (10 m) can be overflown in the
# GPS layer.
obstacles:
  - {box: {min: [25, 0, 0], max: [40, 55, 30]}}
  - {box: {min: [55, 45, 0], max: [70, 100, 30]}}
  - {box: {min: [75, 10, 0], max: [90, 35, 10]}}

# Hovering at 15 m (in the GPS layer) with zero velocity: position and velocity given, velocity
# could also be left out ([10, 10, 15] means zero velocity). 0.5 m and 0.5 m/s standard deviation.
start: {mean: [10, 10, 15, 0, 0, 0], covariance: 0.25}

# A ball of radius 5 m at 15 m altitude behind the second tower. Its inscribed polytope keeps
# 0.65 r = 3.25 m to its nearest faces: about 7 sigma for the position spread that GPS keeps in
# this layer (steady state of the propagation: Sigma 0.050 + Lambda 0.143 per axis, sigma 0.44 m).
goal: {ball: {center: [90, 80, 15], radius: 5}}

# measurement_margin: planning counts on a measurement only where the 3-sigma box of the predicted
# position belief lies inside the region (the paper used the nominal mean alone; in closed-loop
# simulation such plans graze regions and collide more often than Delta allows).
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}

# SST as in the 2D scenes; more time for the 6-dimensional state, and a smaller lambda_low since
# GPS keeps the covariance well below 0.5.
planner:
  name: sst
  metric: wasserstein
  time: 20
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.1
  lambda_max: auto
  selection_radius: 5.0
  pruning_radius: 1.0
