"""gbt.Problem and gbt.Plan: arrays, round trips, parameters, simulate and check."""

import json

import numpy as np
import pytest

import gbt
from conftest import ITERATIONS, SCENES


def test_plan_arrays(env1, env1_plan):
    plan = env1_plan
    T = len(plan)
    assert T >= 2
    assert plan.means.shape == (T, 2)
    assert plan.sigma.shape == (T, 2, 2) and plan.lambda_.shape == (T, 2, 2)
    assert plan.collision_bounds.shape == (T,)
    K = len(plan.control_steps)
    assert plan.controls.shape == (K, 2)
    assert sum(plan.control_steps) == T - 1
    assert plan.dt == pytest.approx(env1.system.dt) and plan.workspace_dim == 2
    np.testing.assert_array_equal(plan.means[0], env1.start_mean)
    np.testing.assert_array_equal(plan.sigma[0], env1.start_covariance)
    np.testing.assert_array_equal(plan.lambda_[0], np.zeros((2, 2)))
    # Without measurements Sigma grows by Q per step (env1_open: Q = 0.04 I).
    np.testing.assert_allclose(plan.sigma[-1], (5 + 0.04 * (T - 1)) * np.eye(2), rtol=1e-9)
    # The cost is the nominal path length.
    assert plan.cost == pytest.approx(np.linalg.norm(np.diff(plan.means, axis=0), axis=1).sum(), rel=1e-9)
    assert plan.solved and plan.exact and plan.verified
    assert plan.iterations == ITERATIONS
    assert plan.tree.shape[1:] == (2, 2) and plan.tree.shape[0] > 0
    assert plan.cost_history.shape[1] == 2
    assert plan.goal_miss_bound <= 1 - env1.p_safe


def test_json_round_trip(env1, env1_plan, tmp_path):
    text = env1_plan.to_json()
    again = gbt.plan_from_json(text, env1)
    assert again.to_json() == text
    path = tmp_path / "plan.json"
    env1_plan.save(str(path))
    loaded = gbt.load_plan(str(path), env1)
    assert loaded.to_json() == text
    np.testing.assert_array_equal(loaded.means, env1_plan.means)
    np.testing.assert_array_equal(loaded.sigma, env1_plan.sigma)
    np.testing.assert_array_equal(loaded.controls, env1_plan.controls)
    assert loaded.dt == env1_plan.dt
    assert json.loads(text)["iterations"] == ITERATIONS


def test_plan_without_scene_has_no_trajectory(env1_plan, tmp_path):
    path = tmp_path / "plan.json"
    env1_plan.save(str(path))
    plan = gbt.load_plan(str(path))
    assert plan.dt is None
    with pytest.raises(ValueError, match="gbt.load_plan\\(path, scene\\)"):
        plan.to_trajectory()


def test_bad_plan_file(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text("{")
    with pytest.raises(RuntimeError, match="broken.json"):
        gbt.load_plan(str(path))


def test_overrides_and_params(env1):
    problem = gbt.Problem(env1, planner="sst", metric="euclidean", params={"certain_selection": 0.25})
    assert problem.metric == "euclidean"
    assert float(problem.params["certain_selection"]) == pytest.approx(0.25)
    with pytest.raises(ValueError, match="no parameter 'nonsense'"):
        problem.set_params({"nonsense": 1})
    # Values are checked against the range the parameter declares (as the CLI's --param).
    with pytest.raises(ValueError, match=r"bad value '5' for parameter 'goal_bias' of planner BeliefSST \(range 0.:.05:1.\)"):
        problem.set_params({"goal_bias": 5})
    problem.set_params({"goal_bias": 1, "sigma_dominance": True})
    assert float(problem.params["goal_bias"]) == 1.0
    with pytest.raises(ValueError, match="unknown planner 'nope'"):
        gbt.Problem(env1, planner="nope")


@pytest.mark.parametrize("seconds", [1e10, 1e300, float("inf")])
def test_huge_and_infinite_times_run_the_iteration_limit(env1, seconds):
    """Times beyond the clock's int64 nanoseconds (about 9.2e9 s) and inf plan up to max_iterations."""
    plan = gbt.Problem(env1).solve(seconds, max_iterations=50)
    assert plan.iterations == 50


def test_infinite_time_needs_an_iteration_limit(env1):
    problem = gbt.Problem(env1)
    with pytest.raises(ValueError, match="max_iterations"):
        problem.solve(float("inf"))
    with pytest.raises(ValueError, match="seconds"):
        problem.solve(float("nan"), max_iterations=50)


def test_progress_callback_exception_stops_planning(env1):
    lines = []

    def progress(line):
        lines.append(line)
        raise RuntimeError("stop here")

    problem = gbt.Problem(env1)
    with pytest.raises(RuntimeError, match="stop here"):
        problem.solve(30.0, progress=progress)
    assert len(lines) == 1 and "iterations" in lines[0]
    assert problem.last_plan is not None


def test_simulate(env1, env1_plan):
    result = gbt.simulate(env1, env1_plan, rollouts=400, seed=3)
    steps = result["steps"]
    assert steps["frequency"].shape == (len(env1_plan),)
    assert np.all(steps["frequency"] == 0)  # no obstacles
    assert np.all(steps["lower"] <= steps["upper"])
    miss = result["goal_miss"]
    assert miss["lower"] <= miss["estimate"] <= miss["upper"]
    # The planned bound holds: the interval's lower limit is not above it.
    assert miss["lower"] <= env1_plan.goal_miss_bound
    assert result["final_covariance"].shape == (2, 2)
    again = gbt.simulate(env1, env1_plan, rollouts=400, seed=3, threads=1)
    assert again["goal_miss"]["hits"] == miss["hits"]  # independent of the thread count


def test_check_table():
    scene = gbt.load_scene(str(SCENES / "env3_block.yaml"))
    table = gbt.check(scene, samples=8, mc_samples=2000, seed=2, checkers=["sum_of_bounds", "blackmore"])
    assert list(table["checker"]) == ["sum_of_bounds", "blackmore"]
    for column in ("beliefs", "mean_bound", "mean_mc", "mean_ratio", "median_ratio", "unsound", "us_per_check"):
        assert len(table[column]) == 2, column
    assert np.all(table["beliefs"] == 8)
    rows = gbt.check(scene, samples=8, mc_samples=2000, seed=2, checkers=["sum_of_bounds"], per_belief=True)
    assert rows["mean"].shape == (8, 2) and rows["covariance"].shape == (8, 2, 2)
    assert rows["bound"].shape == (8,) and rows["unsound"].dtype == bool
    assert np.all(rows["mc_lower"] <= rows["mc_upper"])
    np.testing.assert_allclose(rows["bound"].mean(), table["mean_bound"][0], rtol=1e-12)
    with pytest.raises(ValueError, match="unknown checker"):
        gbt.check(scene, samples=2, mc_samples=10, checkers=["nope"])
