# Environment 3 of the paper (Ho, Sunberg, Lahijanian, ICRA 2022), taken here to be the "block"
# scene of the authors' public code (GitHub qhho/GaussianBeliefTrees, "the reference" below;
# the sources of the figures are listed in env1_open.yaml). The reference does not
# record which of its scene files is which of the paper's environments; this assignment
# (open = 1, narrow passage = 2, block = 3) is gbt's choice.
name: env3_block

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
  # Reference: velocity bounds +-20 in the later block config.
  control_bounds: [-20, 20]
  # Reference: 1-20 propagation steps per control.
  steps: [1, 20]

# Reference: measurement region [0,50]x[0,30] in the block config (the start lies inside it);
# R = 0.01 I from the paper's figure caption.
measurement_regions:
  - {box: {min: [0, 0], max: [50, 30]}, noise: 0.01}

# Reference: the block [30,93]x[50,80]; the wall beyond x = 100 in that code only closed the
# workspace, which the workspace bounds do here. This leaves a wide passage on the left
# (x in [0, 30]) and a 7 m passage on the right (x in [93, 100]).
obstacles:
  - {box: {min: [30, 50], max: [93, 80]}}

# Reference: start mean (10, 10), Sigma_0 = 5 I, Lambda_0 = 0.
start: {mean: [10, 10], covariance: 5.0}

# Goal: the same ball as env1_open.yaml (centre (90, 90) from the reference, radius 10; the
# computation is written there). The path is longer than env1's straight line but starts inside
# the measurement region, where Sigma settles at s = 0.0083 (s^2 + 0.04 s - 0.0004 = 0 for
# Q = 0.04, R = 0.01). From the region's edge (y = 30) the left route to (90, 90) takes about
# 25 + 30 = 55 steps at 20 m/s per axis (the right one about 43), so Sigma at the goal is about
# (0.0083 + 0.04 * 55) I = 2.21 I (sigma = 1.49): radius 10 admits sigma <= 3.59 with the mean at
# the centre (up to about 320 steps after the last measurement), and with sigma = 1.49 the mean
# may be up to 6.9 m off the centre. Radius 10 is feasible with margin.
# The ball touches the block's top face (y = 80) at the single point (90, 80); means near that
# point fail the collision constraint, which only shrinks the usable goal.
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
