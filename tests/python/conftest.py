"""Shared fixtures of the Python tests (run by ctest as PythonModule, see python/CMakeLists.txt).

ctest sets PYTHONPATH to the build tree's package and GBT_SOURCE_DIR and GBT_CLI to the source
tree and the gbt executable.
"""

import os
import pathlib
import subprocess

import pytest

import gbt

gbt.set_log_level("error")  # no progress lines from loading in the test output

SOURCE_DIR = pathlib.Path(os.environ.get("GBT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENES = SOURCE_DIR / "examples" / "scenes"

# Iteration limit of the planning runs: env1_open has an exact plan after 8000 SST iterations with
# seed 1 (under a second in Release; the first exact solution comes after about 5000).
ITERATIONS = 8000


def tool(name):
    path = os.environ.get(name)
    if not path:
        pytest.skip(f"{name} is not set (run through ctest)")
    return path


def run(args, **kwargs):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)


@pytest.fixture(scope="session")
def env1():
    return gbt.load_scene(str(SCENES / "env1_open.yaml"))


@pytest.fixture(scope="session")
def env1_plan(env1):
    """An exact plan of env1_open (seed 1, ITERATIONS iterations)."""
    plan = gbt.Problem(env1).solve(600.0, max_iterations=ITERATIONS)
    assert plan.exact
    return plan
