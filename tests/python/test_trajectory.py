"""Trajectories (docs/trajectory-format.md): stamps, states, controls, covariances, CSV and YAML."""

import io

import numpy as np
import pytest
import yaml

import gbt


def expanded_controls(plan):
    """The control applied from each step (NaN at the last one)."""
    rows = [u for u, steps in zip(plan.controls, plan.control_steps) for _ in range(steps)]
    return np.vstack(rows + [np.full(plan.controls.shape[1], np.nan)])


def test_arrays(env1_plan):
    t = env1_plan.to_trajectory()
    T = len(env1_plan)
    np.testing.assert_allclose(t["t"], 0.1 * np.arange(T), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(t["states"], env1_plan.means)
    np.testing.assert_array_equal(t["controls"], expanded_controls(env1_plan))
    np.testing.assert_array_equal(t["position_covariance"], (env1_plan.sigma + env1_plan.lambda_)[:, :2, :2])
    assert t["frame_id"] == "map"


def test_csv(env1_plan):
    text = env1_plan.to_trajectory("csv")
    header = text.splitlines()[0].split(",")
    assert header == ["t", "step", "x0", "x1", "u0", "u1", "cov00", "cov01", "cov10", "cov11", "collision_bound"]
    data = np.genfromtxt(io.StringIO(text), delimiter=",", skip_header=1)
    T = len(env1_plan)
    assert data.shape == (T, len(header))
    np.testing.assert_array_equal(data[:, 1], np.arange(T))
    np.testing.assert_array_equal(data[:, 2:4], env1_plan.means)  # 17 digits: exact
    np.testing.assert_array_equal(data[:, 4:6], expanded_controls(env1_plan))  # the last row's cells are empty
    cov = env1_plan.sigma + env1_plan.lambda_
    np.testing.assert_array_equal(data[:, 6:10], cov.reshape(T, 4))
    np.testing.assert_array_equal(data[:, 10], env1_plan.collision_bounds)


def test_yaml_is_a_nav_msgs_path(env1_plan):
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser when there is one
    doc = yaml.load(env1_plan.to_trajectory("yaml", frame_id="odom"), Loader=loader)
    assert doc["header"]["frame_id"] == "odom"
    assert doc["dt"] == pytest.approx(0.1)
    poses = doc["poses"]
    assert len(poses) == len(env1_plan)
    cov = env1_plan.sigma + env1_plan.lambda_
    for k, pose in enumerate(poses):
        assert pose["header"]["frame_id"] == "odom"
        stamp = pose["header"]["stamp"]
        assert stamp["sec"] + 1e-9 * stamp["nanosec"] == pytest.approx(0.1 * k, abs=1e-9)
        assert 0 <= stamp["nanosec"] < 10**9
        p = pose["pose"]["pose"]["position"]
        assert [p["x"], p["y"], p["z"]] == [env1_plan.means[k][0], env1_plan.means[k][1], 0.0]
        assert pose["pose"]["pose"]["orientation"] == {"x": 0, "y": 0, "z": 0, "w": 1}
        c = np.array(pose["pose"]["covariance"]).reshape(6, 6)  # row-major x y z rx ry rz
        np.testing.assert_array_equal(c[:2, :2], cov[k])
        assert c[2, 2] == 0  # 2D: z is exactly 0
        np.testing.assert_array_equal(np.diag(c)[3:], [-1, -1, -1])  # orientation unknown
        assert pose["step"] == k and pose["state"] == list(env1_plan.means[k])
        assert len(pose["control"]) == (2 if k + 1 < len(poses) else 0)


def test_write_trajectory(env1_plan, tmp_path):
    env1_plan.write_trajectory(str(tmp_path / "a.yml"), frame_id="world")
    assert (tmp_path / "a.yml").read_text() == env1_plan.to_trajectory("yaml", frame_id="world")
    env1_plan.write_trajectory(str(tmp_path / "a.CSV"))
    assert (tmp_path / "a.CSV").read_text() == env1_plan.to_trajectory("csv")
    with pytest.raises(ValueError, match="unknown extension '.json'"):
        env1_plan.write_trajectory(str(tmp_path / "a.json"))
    with pytest.raises(ValueError, match="expected None, 'csv' or 'yaml'"):
        env1_plan.to_trajectory("xml")
