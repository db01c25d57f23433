# The online re-planning scenario of the paper's Fig. 5 (section V-C), with the obstacles of the
# authors' replanning demo (their public code, GitHub qhho/GaussianBeliefTrees, "the reference"):
# the robot first knows only the obstacle [50,100]x[40,80]; while it executes its plan it detects
# a second one, [0,43]x[40,80] (fig5_world.yaml holds both), which leaves a 7 m gap at
# x in [43, 50] that is 40 m long. Without the second obstacle the direct route needs no
# measurement; with it, the chance constraint in the gap can only be met after localizing in the
# measurement region. Everything else is Environment 2's (env2_narrow_passage.yaml, where every
# value is sourced).
name: fig5_known

# Reference: workspace [0,100]^2.
workspace: {bounds: [[0, 100], [0, 100]]}

# The paper's robot is a point.
robot: {radius: 0.0}

system:
  # Reference: x+ = x + dt u, dt = 0.1, Q = 0.04 I per step, C = I.
  model: single_integrator
  dt: 0.1
  process_noise: 0.04
  # Reference: K = 0.7 per step without dt, i.e. k = 7 1/s in gbt's units (A - BK = 0.3 I).
  feedback_gain: 7.0
  # Reference: velocity bounds +-10 in the later narrow-passage config.
  control_bounds: [-10, 10]
  # Reference: 1-20 propagation steps per control.
  steps: [1, 20]

# Reference: measurement region [50,100]x[0,30] in the narrow-passage config; R = 0.01 I from the
# paper's figure caption.
measurement_regions:
  - {box: {min: [50, 0], max: [100, 30]}, noise: 0.01}

# Reference: the obstacle known at first.
obstacles:
  - {box: {min: [50, 40], max: [100, 80]}}

# Reference: start mean (10, 10), Sigma_0 = 5 I, Lambda_0 = 0.
start: {mean: [10, 10], covariance: 5.0}

# Goal: Environment 2's ball. The gap here is 40 m long instead of 30: leaving the region and
# crossing it takes >= 60 steps, so sigma <= sqrt(0.0083 + 0.04 * 60) = 1.55 at the gap's exit and
# the two walls at 3.5 m cost 2 Phi(-3.5 / 1.55) = 0.024 <= 0.05: still feasible.
goal: {ball: {center: [90, 90], radius: 10}}

# Reference: P_safe = 0.95 in the paper's benchmarks; sum_of_bounds is gbt's default checker.
# measurement_margin: planning counts on a measurement only where the 3-sigma box of the predicted
# position belief lies inside the region (the paper used the nominal mean alone; in closed-loop
# simulation such plans graze regions and collide more often than Delta allows).
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}

# Reference: SST with selection radius 5, pruning radius 1, goal bias 0.05, sampling bias 0.2,
# lambda_low giving Sigma = 0.5 I; lambda_max grew with the tree (gbt: a fixed value, see below).
planner:
  name: sst
  metric: wasserstein
  time: 10
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.5
  # lambda_max: the paper's definition ("auto": the smallest variance that violates the chance
  # constraint at every mean) gives about 650 m^2 here, far above any covariance this system
  # reaches: without measurements Sigma grows by 0.04 m^2 per step, so 20 m^2 is the start's 5
  # plus 375 unmeasured steps (three times the straight line). Samples with larger covariances
  # are far (in W2) from every tree node, so they slow nearest-neighbour search and bias the
  # selection towards uncertain nodes; 20 keeps the sampled covariances in the reachable range.
  lambda_max: 20
  selection_radius: 5.0
  pruning_radius: 1.0
