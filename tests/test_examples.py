"""The runnable scripts in examples/ run to completion (they are documentation that must not rot)."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize("name", [
    "custom_effect.py",
    "add_degree_of_freedom.py",
    pytest.param("quickstart.py", marks=pytest.mark.slow),
    pytest.param("shake_friction.py", marks=pytest.mark.slow),
    pytest.param("actual_profile.py", marks=pytest.mark.slow),
])
def test_example_runs(name, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(EXAMPLES / name)], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip(), f"{name} printed nothing"
