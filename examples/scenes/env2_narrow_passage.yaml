# Environment 2 of the paper (Ho, Sunberg, Lahijanian, ICRA 2022), taken here to be the "narrow
# passage" scene of the authors' public code (GitHub qhho/GaussianBeliefTrees, "the reference"
# below; the sources of the figures are listed in env1_open.yaml). The reference does
# not record which of its scene files is which of the paper's environments; this assignment
# (open = 1, narrow passage = 2, block = 3) is gbt's choice.
name: env2_narrow_passage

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

# Reference: obstacles [0,43]x[50,80] and [50,100]x[50,80], leaving a 7 m gap at x in [43, 50].
obstacles:
  - {box: {min: [0, 50], max: [43, 80]}}
  - {box: {min: [50, 50], max: [100, 80]}}

# Reference: start mean (10, 10), Sigma_0 = 5 I, Lambda_0 = 0.
start: {mean: [10, 10], covariance: 5.0}

# Goal: the same ball as env1_open.yaml (centre (90, 90) from the reference, radius 10; the
# computation is written there). The path here is longer than env1's straight line, but it can
# use the measurement region: inside it Sigma settles at s = 0.0083 (s^2 + 0.04 s - 0.0004 = 0
# for Q = 0.04, R = 0.01) and Lambda decays by (1 - k dt)^2 = 0.09 per step once it is left.
# The shortest route from the region's corner (50, 30) through the gap to (90, 90) takes about
# 20 + 30 + 44 = 94 steps at 10 m/s per axis, so Sigma at the goal is about
# (0.0083 + 0.04 * 94) I = 3.77 I (sigma = 1.94): well below the sigma <= 3.59 that radius 10
# admits with the mean at the centre (up to about 320 steps after the last measurement), and the
# mean may be up to 5.9 m off the centre. Radius 10 is therefore feasible with margin here too.
# The gap itself: leaving the region and crossing the 30 m long gap takes >= 50 steps, so
# sigma <= sqrt(0.0083 + 0.04 * 50) = 1.42 at the gap's exit and the two walls at 3.5 m from the
# gap's centre line cost 2 Phi(-3.5 / 1.42) = 0.014 <= 0.05.
# The ball touches the top face of the right obstacle (y = 80) at the single point (90, 80);
# means near that point fail the collision constraint, which only shrinks the usable goal.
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
