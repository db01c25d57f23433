# A UAV (3D double integrator) flying through the forest mesh meshes/forest.obj (six trees:
# box trunks and octahedron canopies, made by scripts/generate_meshes.py). Not from the paper;
# every number is gbt's choice. GPS is available above the canopies (z >= 16 m) only: the UAV
# starts and ends above them and may dive between the trees (no fix there) to shorten the path.
# lambda_max is set small (4 m^2 for positions, 1 for velocities): auto gives hundreds of m^2
# here and the 6x6 W2 distance is expensive, so far-off samples waste most of the time. This
# scene is harder than uav3d_double_integrator.yaml: with 20 s it is not solved for every seed.
name: uav3d_forest
workspace: {bounds: [[0, 100], [0, 100], [0, 30]]}
robot: {radius: 0.5}
system:
  model: double_integrator
  dt: 0.1
  process_noise:
    - [0.0025, 0, 0, 0, 0, 0]
    - [0, 0.0025, 0, 0, 0, 0]
    - [0, 0, 0.0025, 0, 0, 0]
    - [0, 0, 0, 0.01, 0, 0]
    - [0, 0, 0, 0, 0.01, 0]
    - [0, 0, 0, 0, 0, 0.01]
  feedback_gain: {state_weight: 1.0, control_weight: 0.1}
  control_bounds: [-3, 3]
  velocity_bounds: [-5, 5]
  steps: [1, 20]
# GPS above the canopies; the region extends beyond the workspace so that the 3-sigma margin
# does not shrink it at the walls and ceiling.
measurement_regions:
  - {box: {min: [-1000, -1000, 16], max: [1000, 1000, 1000]}, noise: 0.25}
obstacles:
  - {mesh: {file: ../../meshes/forest.obj}}
start: {mean: [5, 5, 20], covariance: 0.25}
goal: {ball: {center: [92, 92, 20], radius: 5}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}
planner:
  name: sst
  metric: wasserstein
  time: 20
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.1
  lambda_max: [4, 4, 4, 1, 1, 1]
  selection_radius: 5.0
  pruning_radius: 1.0
