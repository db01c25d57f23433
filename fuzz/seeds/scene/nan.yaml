name: extreme
workspace: {bounds: [[0, .nan], [0, 100]]}
robot: {radius: .nan}
system: {model: single_integrator, dt: 0.1, process_noise: 0.04, feedback_gain: 7.0, control_bounds: [-.inf, 10], steps: [1, 20]}
measurement_regions: []
obstacles: []
start: {mean: [10, 10], covariance: 5.0}
goal: {ball: {center: [90, 90], radius: .NaN}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}
planner: {name: sst, time: 10, seed: 1, lambda_max: 20}
