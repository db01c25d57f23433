"""The scripts of examples/python/ run against the build tree (skipped without matplotlib, which
only the examples need)."""

import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

pytest.importorskip("matplotlib")

EXAMPLES = SOURCE_DIR / "examples" / "python"


@pytest.mark.parametrize("script, args", [
    ("plan_and_plot.py", ["--time", "0.5"]),
    ("compare_checkers.py", [str(SOURCE_DIR / "examples" / "scenes" / "env3_block.yaml"), "--samples", "6",
                             "--mc-samples", "1000"]),
    ("cost_vs_time.py", ["--time", "0.3", "--seeds", "1", "--planners", "sst"]),
])
def test_example_runs(script, args, tmp_path):
    out = tmp_path / "figure.png"
    result = subprocess.run([sys.executable, str(EXAMPLES / script), *args, "--out", str(out)], capture_output=True,
                            text=True, env=os.environ, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert out.stat().st_size > 0
