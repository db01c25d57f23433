# A hovering UAV (3D single integrator) crossing a city at street level: meshes/city_small.obj
# (scripts/generate_corpus.py) holds 8 x 8 buildings on 16 m lots (boxes and L-shapes 8..40 m
# tall with tessellated facades, every seventh without a floor as city models often are; 1 688
# triangles). Every lot corner (16 i, 16 j) is at least 2.5 m from every building, so the streets
# are at least 5 m wide. The UAV starts west of the city and its goal is east of it, both below
# the lowest roofs; GPS with 0.1 m^2 noise everywhere. Not from the paper; every number is gbt's
# choice. The full-size corpus city (32 x 32 buildings, 136 272 triangles) is generated with
# `scripts/generate_corpus.py --out DIR city`; point `file` at it to plan across it.
name: uav3d_city
workspace: {bounds: [[-10, 140], [-10, 140], [0, 50]]}
robot: {radius: 0.5}
system:
  model: single_integrator
  dt: 0.1
  process_noise: 0.01
  feedback_gain: 7.0
  control_bounds: [-10, 10]
  steps: [1, 20]
measurement_regions:
  - {box: {min: [-1000, -1000, -1000], max: [1000, 1000, 1000]}, noise: 0.1}
obstacles:
  - {mesh: {file: ../../meshes/city_small.obj}}
start: {mean: [-5, 48, 5], covariance: 0.1}
goal: {ball: {center: [135, 80, 5], radius: 4}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}
planner:
  name: sst
  metric: wasserstein
  time: 30
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.1
  lambda_max: auto
  selection_radius: 5.0
  pruning_radius: 1.0
