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
    pytest.param("damping_study.py", marks=pytest.mark.slow),
    pytest.param("import_recording.py", marks=pytest.mark.slow),
    pytest.param("crg_road.py", marks=pytest.mark.slow),
])
def test_example_runs(name, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(EXAMPLES / name)], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip(), f"{name} printed nothing"


@pytest.mark.slow
def test_readme_python_blocks_run(monkeypatch, tmp_path):
    """The README's Python blocks run as written (no placeholder path: the named sets ship with linveh)."""
    import re
    monkeypatch.chdir(tmp_path)
    text = (EXAMPLES.parent / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 2
    assert not any("path/to" in b or "my-measurements" in b for b in blocks), "a README block has a placeholder"
    for i, code in enumerate(blocks):
        exec(compile(code, f"README block {i}", "exec"), {})
    assert (tmp_path / "truck-model.json").is_file()      # the workbench block saved its final model here
