name: extreme
workspace: {bounds: [[0, 100], [0, 100]]}
robot: {radius: 0.0}
system: {model: single_integrator, dt: 0.1, process_noise: 0.04, feedback_gain: 7.0, control_bounds: [-1e308, 1e308], steps: [1, 20]}
measurement_regions: []
obstacles: []
start: {mean: [10, 10], covariance: 5.0}
goal: {ball: {center: [90, 90], radius: 10}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}
planner: {name: sst, time: 10, seed: 1, lambda_max: 20}
