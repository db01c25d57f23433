"""gbt: chance-constrained motion planning in Gaussian belief space.

The compiled extension ``gbt._gbt`` holds everything; this package re-exports it (see
docs/python.md for the API and examples/python/ for scripts)::

    import gbt
    scene = gbt.load_scene("examples/scenes/env1_open.yaml")
    plan = gbt.Problem(scene).solve(2.0)
    print(plan.exact, plan.cost, plan.means.shape)
"""

from ._gbt import *  # noqa: F401,F403
from ._gbt import __version__  # noqa: F401
from ._gbt import (  # noqa: F401  (names listed for readers and linters)
    MeshError,
    Plan,
    Problem,
    Scene,
    SceneError,
    check,
    load_plan,
    load_scene,
    parse_scene,
    plan_from_json,
    simulate,
)
