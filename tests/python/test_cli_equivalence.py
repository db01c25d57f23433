"""The Python module plans exactly what `gbt plan` plans, and the CLI's --trajectory file is the
module's to_trajectory() text.

Both sides plan with an iteration limit (`gbt plan --iterations`; a time limit alone gives
machine-dependent plans) and the same seed.
"""

import json

import numpy as np

import gbt
from conftest import SCENES, run, tool

# Keys of the plan file that measure the run's time, or say who wrote it, not its result.
TIMING_KEYS = ("planning_time", "time_to_first_solution", "cost_history", "provenance")
# env2_narrow_passage after 2000 iterations: approximate plans of about 200 steps (0.2 s each).
ITERATIONS = 2000


def without_timing(text):
    plan = json.loads(text)
    for key in TIMING_KEYS:
        plan.pop(key)
    return plan


def test_same_plan_as_the_cli(tmp_path):
    scene_path = SCENES / "env2_narrow_passage.yaml"
    for seed in (1, 2):
        out = tmp_path / f"cli{seed}.json"
        cli = run([tool("GBT_CLI"), "plan", scene_path, "-q", "--time", 600, "--iterations", ITERATIONS,
                   "--seed", seed, "--svg", "", "--out", out])
        assert cli.returncode in (0, 3), cli.stderr
        scene = gbt.load_scene(str(scene_path))
        plan = gbt.Problem(scene, seed=seed).solve(600.0, max_iterations=ITERATIONS)
        assert plan.iterations == ITERATIONS
        assert without_timing(plan.to_json()) == without_timing(out.read_text())
        reference = gbt.load_plan(str(out), scene)
        np.testing.assert_array_equal(plan.means, reference.means)
        np.testing.assert_array_equal(plan.collision_bounds, reference.collision_bounds)


def test_cli_trajectory_is_the_modules(tmp_path):
    scene_path = SCENES / "env1_open.yaml"
    scene = gbt.load_scene(str(scene_path))
    plan_file, csv, yaml_file = tmp_path / "p.json", tmp_path / "t.csv", tmp_path / "t.yaml"
    for trajectory, extra in ((csv, []), (yaml_file, ["--frame-id", "odom"])):
        cli = run([tool("GBT_CLI"), "plan", scene_path, "--time", "0.3", "-q", "--svg", "", "--out", plan_file,
                   "--trajectory", trajectory] + extra)
        assert cli.returncode in (0, 3), cli.stderr
        assert f"wrote the trajectory to {trajectory}" in cli.stderr
        plan = gbt.load_plan(str(plan_file), scene)
        fmt = "csv" if trajectory.suffix == ".csv" else "yaml"
        frame = "odom" if extra else "map"
        assert trajectory.read_text() == plan.to_trajectory(fmt, frame_id=frame)


def test_cli_refuses_a_bad_trajectory_name_before_planning(tmp_path):
    cli = run([tool("GBT_CLI"), "plan", SCENES / "env1_open.yaml", "--out", "", "--svg", "",
               "--trajectory", tmp_path / "t.txt"])
    assert cli.returncode == 2
    assert "unknown extension '.txt' (use .csv, .yaml or .yml)" in cli.stderr
    assert "planning" not in cli.stderr


def test_check_table_is_the_clis(tmp_path):
    """gbt.check and `gbt check --csv` compute the same table (sim::compareCheckers and the CLI's
    own copy of that algorithm); only the time per check differs."""
    scene_path = SCENES / "env3_block.yaml"
    csv = tmp_path / "check.csv"
    cli = run([tool("GBT_CLI"), "check", scene_path, "--samples", 8, "--mc-samples", 2000, "--seed", 2, "--csv", csv])
    assert cli.returncode == 0, cli.stderr
    expected = np.genfromtxt(csv, delimiter=",", names=True, dtype=None, encoding="utf-8")
    table = gbt.check(gbt.load_scene(str(scene_path)), samples=8, mc_samples=2000, seed=2)
    assert list(table["checker"]) == list(expected["checker"])
    for column in ("beliefs", "ratio_beliefs", "unsound"):
        np.testing.assert_array_equal(table[column], expected[column], err_msg=column)
    for column in ("mean_bound", "mean_mc", "mean_ratio", "median_ratio"):  # the CSV has 10 digits
        np.testing.assert_allclose(table[column], expected[column], rtol=1e-9, err_msg=column)
