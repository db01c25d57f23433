"""gbt.Scene: loading, editing in code, errors with the CLI's message and key."""

import numpy as np
import pytest

import gbt
from conftest import SCENES, run, tool


def test_load_scene_fields(env1):
    assert env1.name == "env1_open"
    assert env1.workspace_dim == 2
    np.testing.assert_array_equal(env1.workspace_lower, [0, 0])
    np.testing.assert_array_equal(env1.workspace_upper, [100, 100])
    np.testing.assert_array_equal(env1.start_mean, [10, 10])
    np.testing.assert_array_equal(env1.start_covariance, 5 * np.eye(2))
    assert env1.system.model == "single_integrator"
    assert env1.system.dt == pytest.approx(0.1)
    assert env1.system.state_dim == 2 and env1.system.control_dim == 2
    assert env1.goal.kind == gbt.Region.Kind.BALL
    assert env1.p_safe == pytest.approx(0.95)
    assert env1.checker == "sum_of_bounds"
    assert env1.risk == "per_step"
    assert env1.planner.name == "sst" and env1.planner.seed == 1
    np.testing.assert_array_equal(env1.planner.lambda_max, [20, 20])
    assert len(env1.obstacles) == 0


def test_edit_in_code(env1):
    scene = env1.copy()
    scene.obstacles.append(gbt.Obstacle.box([40, 40], [60, 60]))
    scene.obstacles.append(gbt.Obstacle.polygon([[20, 70], [30, 70], [25, 80]]))
    scene.measurement_regions.append(gbt.MeasurementRegion(gbt.Region.box([0, 0], [30, 30]), 0.1 * np.eye(2)))
    scene.planner.seed = 7
    scene.planner.name = "rrt"
    scene.start_mean = [12.0, 11.0]
    scene.risk = "path"
    assert len(scene.obstacles) == 2 and len(env1.obstacles) == 0  # copy() is deep
    assert scene.obstacles[0].region.contains([50, 50])
    assert not scene.obstacles[0].region.contains([30, 50])
    assert scene.measurement_regions[0].region.describe().startswith("box")
    assert scene.planner.seed == 7 and scene.planner.name == "rrt"
    np.testing.assert_array_equal(scene.start_mean, [12, 11])
    assert scene.risk == "path"
    with pytest.raises(ValueError, match="unknown risk allocation 'x'"):
        scene.risk = "x"


def test_scene_built_in_code_plans(env1):
    """A scene edited in code (an obstacle on the straight line) plans around the obstacle."""
    scene = env1.copy()
    scene.obstacles.append(gbt.Obstacle.box([45, 45], [55, 55]))
    plan = gbt.Problem(scene).solve(600.0, max_iterations=3000)
    assert plan.solved
    inside = np.all((plan.means >= 45) & (plan.means <= 55), axis=1)
    assert not inside.any()


BAD = """
name: bad
workspace: {bounds: [[0, 10], [0, 10]]}
system: {model: single_integrator, dt: 0.1, process_noise: 0.01, feedback_gain: 5, control_bounds: [-1, 1]}
start: {mean: [1, 1], covariance: 0.1}
goal: {box: {min: [8, 8], max: [9, 9]}}
planner: {nme: sst}
"""


def test_bad_key_raises_scene_error_like_the_cli(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD)
    with pytest.raises(gbt.SceneError) as error:
        gbt.load_scene(str(path))
    assert isinstance(error.value, ValueError)
    assert error.value.key == "planner.nme"
    assert error.value.reason == "unknown key"
    assert str(error.value) == f"{path}: planner.nme: unknown key"
    cli = run([tool("GBT_CLI"), "plan", path, "--out", "", "--svg", ""])
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"gbt: error: {error.value}"


def test_parse_scene_names_origin():
    with pytest.raises(gbt.SceneError) as error:
        gbt.parse_scene(BAD, "inline.yaml")
    assert str(error.value).startswith("inline.yaml: planner.nme")


def test_missing_file():
    with pytest.raises(gbt.SceneError, match="no_such.yaml"):
        gbt.load_scene(str(SCENES / "no_such.yaml"))


def test_start_violating_the_constraint_names_start(env1):
    scene = env1.copy()
    scene.obstacles.append(gbt.Obstacle.box([5, 5], [15, 15]))  # the start mean is inside
    with pytest.raises(gbt.SceneError) as error:
        gbt.Problem(scene)
    assert error.value.key == "start"


@pytest.mark.parametrize("edit, key", [
    (lambda s: setattr(s, "start_mean", [10.0, 10.0, 1.0]), "start.mean"),
    (lambda s: setattr(s, "start_covariance", np.eye(3)), "start.covariance"),
    (lambda s: setattr(s.system, "A", np.eye(3)), "system"),
    (lambda s: setattr(s, "control_upper", [1.0]), "system.control_bounds"),
    (lambda s: setattr(s, "goal", gbt.Region.ball([90, 90, 0], 10)), "goal"),
    (lambda s: s.obstacles.append(gbt.Obstacle.box([1, 2, 3], [4, 5, 6])), "obstacles[0]"),
    (lambda s: s.measurement_regions.append(gbt.MeasurementRegion(gbt.Region.box([0, 0], [5, 5]), np.eye(3))),
     "measurement_regions[0].noise"),
])
def test_wrong_sizes_in_code_name_the_key(env1, edit, key):
    """A scene edited in code with a wrong size is refused with the key, never planned."""
    scene = env1.copy()
    edit(scene)
    with pytest.raises(gbt.SceneError) as error:
        gbt.Problem(scene)
    assert error.value.key == key


NAN = float("nan")


@pytest.mark.parametrize("make, reason", [
    (lambda: gbt.Region.box([NAN, 0], [1, 1]), "box: min[0] = nan is not a finite number"),
    (lambda: gbt.Region.box([0, 0], [1, float("inf")]), "box: max[1] = inf is not a finite number"),
    (lambda: gbt.Region.box([0, 2], [1, 1]), "box: min[1] = 2 is above max[1] = 1"),
    (lambda: gbt.Region.box([0, 0], [1, 1, 1]), "box: min has 2 entries, max 3"),
    (lambda: gbt.Region.ball([0, 0], -1), "ball: the radius must be a positive finite number (got -1)"),
    (lambda: gbt.Region.ball([0, 0], 0), "ball: the radius must be a positive finite number (got 0)"),
    (lambda: gbt.Region.ball([NAN, 0], 1), "ball: center[0] = nan is not a finite number"),
    (lambda: gbt.Region.polygon([[0, 0], [1, NAN], [0, 1]]), "polygon: vertices[1] = [1, nan] is not a finite point"),
    (lambda: gbt.Region.polygon([[0, 0], [1, 0]]), "polygon: needs at least 3 vertices (got 2)"),
    (lambda: gbt.Obstacle.ball([50, 50], -2), "ball: the radius must be a positive finite number (got -2)"),
    (lambda: gbt.Obstacle.box([NAN, 0], [1, 1]), "box: min[0] = nan is not a finite number"),
])
def test_malformed_regions_are_refused_with_the_reason(make, reason):
    with pytest.raises(ValueError) as error:
        make()
    assert str(error.value) == reason


def test_nan_box_contains_nothing_because_it_cannot_be_made():
    with pytest.raises(ValueError):
        gbt.Region.box([NAN, 0], [1, 1]).contains([0.5, 0.5])


@pytest.mark.parametrize("R, reason", [
    (-0.1 * np.eye(2), "noise R: not symmetric positive definite"),
    (np.zeros((2, 2)), "noise R: not symmetric positive definite"),
    (np.array([[1.0, 0.5], [0.0, 1.0]]), "noise R: not symmetric positive definite"),
    (np.array([[1.0, 0.0], [0.0, NAN]]), "noise R: has a non-finite entry"),
    (np.array([[-0.1]]), "noise R: a scalar noise must be positive (got -0.1)"),
])
def test_measurement_noise_must_be_positive_definite(R, reason):
    box = gbt.Region.box([0, 0], [30, 30])
    with pytest.raises(ValueError) as error:
        gbt.MeasurementRegion(box, R)
    assert str(error.value) == reason
    region = gbt.MeasurementRegion(box, 0.1 * np.eye(2))
    with pytest.raises(ValueError) as error:
        region.R = R
    assert str(error.value) == reason
    np.testing.assert_array_equal(region.R, 0.1 * np.eye(2))  # unchanged


def test_negative_noise_is_never_planned_with(env1):
    """A negative noise would make the filter count on measurements better than perfect."""
    scene = env1.copy()
    with pytest.raises(ValueError, match="positive definite"):
        scene.measurement_regions.append(gbt.MeasurementRegion(gbt.Region.box([0, 0], [100, 100]), -np.eye(2)))
    assert len(scene.measurement_regions) == 0


def _edited_goal(scene):
    goal = gbt.Region.ball([90, 90], 5)
    goal.radius = -5
    scene.goal = goal


def _edited_obstacle(scene):
    obstacle = gbt.Obstacle.box([40, 40], [60, 60])
    obstacle.region.min = [NAN, 40]
    scene.obstacles.append(obstacle)


def _edited_measurement_region(scene):
    region = gbt.MeasurementRegion(gbt.Region.ball([30, 30], 10), 0.1 * np.eye(2))
    region.region.radius = -10
    scene.measurement_regions.append(region)


@pytest.mark.parametrize("edit, key, reason", [
    (_edited_goal, "goal.ball.radius", "must be a positive finite number (got -5)"),
    (_edited_obstacle, "obstacles[0]", "box: min[0] = nan is not a finite number"),
    (_edited_measurement_region, "measurement_regions[0]", "ball: the radius must be a positive finite number (got -10)"),
])
def test_regions_edited_field_by_field_are_refused_at_their_key(env1, edit, key, reason):
    scene = env1.copy()
    edit(scene)
    with pytest.raises(gbt.SceneError) as error:
        gbt.Problem(scene)
    assert error.value.key == key
    assert error.value.reason == reason


def test_simulate_refuses_an_obstacle_edited_into_nan(env1, env1_plan):
    """The simulator counts collisions against the regions themselves: a NaN corner would hit nothing."""
    scene = env1.copy()
    obstacle = gbt.Obstacle.box([40, 0], [45, 5])
    obstacle.region.max = [NAN, 5]
    scene.obstacles.append(obstacle)
    with pytest.raises(ValueError, match=r"simulate: obstacles\[0\]: box: max\[0\] = nan is not a finite number"):
        gbt.simulate(scene, env1_plan, rollouts=10)


@pytest.mark.parametrize("edit, key", [
    (lambda s: setattr(s, "control_lower", [NAN, -10.0]), "system.control_bounds"),
    (lambda s: setattr(s, "control_upper", [10.0, float("inf")]), "system.control_bounds"),
    (lambda s: setattr(s, "control_lower", [11.0, -10.0]), "system.control_bounds"),
    (lambda s: setattr(s, "control_lower", [-1e308, -1e308]), "system.control_bounds"),
    (lambda s: setattr(s, "workspace_lower", [NAN, 0.0]), "workspace.bounds"),
    (lambda s: setattr(s, "workspace_upper", [-5.0, 100.0]), "workspace.bounds"),
    (lambda s: (setattr(s, "workspace_lower", [-1e308, -1e308]), setattr(s, "workspace_upper", [1e308, 1e308])),
     "workspace.bounds"),
    (lambda s: setattr(s, "start_mean", [NAN, 10.0]), "start.mean"),
    (lambda s: setattr(s, "start_covariance", -np.eye(2)), "start.covariance"),
    (lambda s: setattr(s, "start_covariance", [[5.0, NAN], [NAN, 5.0]]), "start.covariance"),
    (lambda s: setattr(s.system, "dt", 0.0), "system.dt"),
    (lambda s: setattr(s, "min_steps", 0), "system.steps"),
    (lambda s: setattr(s, "min_steps", 30), "system.steps"),
    (lambda s: setattr(s, "goal", gbt.Region.ball([90, 90], 1e-300)), "goal.ball.radius"),
    (lambda s: setattr(s, "robot_radius", NAN), "robot.radius"),
    (lambda s: setattr(s, "p_safe", 1.5), "chance.p_safe"),
])
def test_bad_numbers_in_code_name_the_key(env1, edit, key):
    """A number set in code that planning cannot use raises gbt.SceneError at its key (no abort)."""
    scene = env1.copy()
    edit(scene)
    with pytest.raises(gbt.SceneError) as error:
        gbt.Problem(scene)
    assert error.value.key == key, str(error.value)
