# A hovering UAV (3D single integrator) leaving a trap: meshes/trap.obj (scripts/generate_corpus.py)
# is an open, double-sided chamber (28 x 28 x 14 m, walls of zero thickness tessellated in 2 m
# squares, every face twice: 3 244 triangles, 1 622 after the duplicates are dropped) whose only
# exit is a 6 x 6 m hole in its +x wall, continued by a 6 m tunnel. Placed at (5, 10, 0): the
# chamber spans x in [5, 33], y in [10, 38], z in [0, 14]; the exit y in [22, 28], z in [4, 10],
# x from 33 to 39. The UAV starts in a corner of the chamber, away from the exit (the straight line
# to the goal meets the +x wall), and must fly out through the tunnel. A motion-capture system
# measures its position everywhere. Not from the paper; every number is gbt's choice.
# The mesh stays open after repair, so its walls get the default cover of open surfaces: thin slabs
# (`fallback: slabs`, 0.1 m thick, one prism per coplanar patch) that keep the chamber free space;
# `fallback: hull` would fill the whole trap.
name: uav3d_trap
workspace: {bounds: [[0, 60], [0, 50], [0, 20]]}
robot: {radius: 0.5}
system:
  model: single_integrator
  dt: 0.1
  process_noise: 0.01
  feedback_gain: 7.0
  control_bounds: [-5, 5]
  steps: [1, 20]
measurement_regions:
  - {box: {min: [-1000, -1000, -1000], max: [1000, 1000, 1000]}, noise: 0.01}
obstacles:
  - {mesh: {file: ../../meshes/trap.obj, translation: [5, 10, 0]}}
start: {mean: [10, 15, 4], covariance: 0.05}
goal: {ball: {center: [52, 25, 7], radius: 4}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}
planner:
  name: sst
  metric: wasserstein
  time: 30
  seed: 1
  goal_bias: 0.05
  sampling_bias: 0.2
  lambda_low: 0.05
  lambda_max: auto
  selection_radius: 3.0
  pruning_radius: 0.5
