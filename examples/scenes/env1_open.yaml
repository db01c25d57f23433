# Environment 1 of the paper (Ho, Sunberg, Lahijanian, ICRA 2022): an open workspace with no
# obstacles and no measurement region. Figures are taken from the authors' public research code
# (GitHub qhho/GaussianBeliefTrees: branch main, close to the paper, and branch TRO, a later
# journal version; "the reference" below); every choice that the reference does not fix is
# recorded next to the key it concerns.
name: env1_open

# Reference: workspace [0,100]^2.
workspace: {bounds: [[0, 100], [0, 100]]}

# The paper's robot is a point.
robot: {radius: 0.0}

system:
  # Reference: x+ = x + dt u, dt = 0.1, Q = 0.04 I per step, C = I.
  model: single_integrator
  dt: 0.1
  process_noise: 0.04
  # Reference: the later configs use K = 0.7 applied once per step without dt, i.e. Lambda
  # contracts by (1 - 0.7)^2 per step; in gbt's units (A - BK = I - dt K) that is k = 7 1/s.
  feedback_gain: 7.0
  # Reference: velocity bounds +-10 (narrow passage) or +-20 (block). Environment 1 has no
  # recorded value; +-10 is the tighter of the two and is the speed the goal radius below assumes.
  control_bounds: [-10, 10]
  # Reference: 1-20 propagation steps per control in the later configs (main branch: 1-5).
  steps: [1, 20]

# Environment 1 has neither measurement regions nor obstacles.
measurement_regions: []
obstacles: []

# Reference: start mean (10, 10), Sigma_0 = 5 I, Lambda_0 = 0.
start: {mean: [10, 10], covariance: 5.0}

# Goal: ball at (90, 90) as in the reference, but with radius 10 instead of 4.
# The reference code only asked the mean to be within 4 of (90, 90); gbt enforces the goal chance
# constraint P(x not in G) <= Delta = 1 - p_safe = 0.05 at the final state, with the ball replaced
# by its inscribed regular 16-gon (apothem r cos(pi/16) = 0.9808 r) and the bound
# sum over the 16 faces of Phi((a_i^T mu - b_i) / sigma_i).
# Without any measurement the Kalman gain is 0, so Lambda stays 0 and Sigma_N = (5 + 0.04 N) I.
# The straight line from (10, 10) to (90, 90) is 80 sqrt(2) = 113.1 m; at 10 m/s with dt = 0.1 it
# takes N = 113 steps (per-axis bounds would allow 80 steps along the diagonal; 113 is the
# conservative count): sigma = sqrt(5 + 0.04 * 113) = sqrt(9.52) = 3.085 m.
# With the mean at the centre, each face needs distance >= z sigma with the tail split over the
# 16 faces: z = Phi^-1(1 - 0.05 / 16) = 2.734, so r >= 2.734 * 3.085 / 0.9808 = 8.60 m
# (radius 4 is infeasible: it allows sigma <= 1.43, i.e. less than Sigma_0 = 5 I itself).
# r = 10 is chosen: it is the largest ball around (90, 90) that fits in the workspace (the goal
# must lie inside it), and it leaves margin: with the mean at the centre it admits
# sigma <= 10 * 0.9808 / 2.734 = 3.587, i.e. up to N = 196 steps without measurement (74 % more
# than the straight line), and after 113 steps the mean may still be up to 2.8 m off the centre.
# Consequence: costs are not directly comparable with Table I of the paper (109.8 = 113.1 - 4);
# the best reachable cost here is about 113.1 - 10 + (the mean's distance to the centre).
# The same goal is used in env2, env3 and default (see there).
goal: {ball: {center: [90, 90], radius: 10}}

# Reference: P_safe = 0.95 in the paper's benchmarks. sum_of_bounds is gbt's default checker
# (sound and never more conservative than Blackmore's).
# measurement_margin: planning counts on a measurement only where the 3-sigma box of the predicted
# position belief lies inside the region (the paper used the nominal mean alone; in closed-loop
# simulation such plans graze regions and collide more often than Delta allows).
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}

# Reference: SST with selection radius 5, pruning radius 1, goal bias 0.05, sampling bias 0.2
# with lambda_low giving Sigma = 0.5 I; lambda_max grew with the tree (gbt: a fixed value, see below). Time and seed
# are gbt's benchmark defaults.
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
