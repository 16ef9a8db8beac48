"""The runnable scripts in examples/ run to completion (they are documentation that must not rot),
and write only into an output folder of their own (default ``out/<example>/``, which git ignores):
never into the repository, nor elsewhere in the folder they are run from."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
REPO = EXAMPLES.parent
#: Every script in examples/ and whether it is slow (more than a few seconds).
SCRIPTS = {"custom_effect.py": False, "add_degree_of_freedom.py": False, "quickstart.py": True,
           "shake_friction.py": True, "actual_profile.py": True, "damping_study.py": True, "any_vehicle.py": True,
           "import_recording.py": True, "crg_road.py": True}
#: Caches and bytecode that running Python creates anywhere; not an example's output.
_NOT_OUTPUT = ("__pycache__", ".pytest_cache", ".git", ".hypothesis")


def _tree(root: Path) -> set:
    """Relative paths of every file under ``root`` (caches and .git skipped)."""
    out = set()
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if d not in _NOT_OUTPUT and not d.endswith(".egg-info")]
        out.update((Path(dirpath) / f).relative_to(root).as_posix() for f in filenames)
    return out


def test_every_example_is_run():
    assert set(SCRIPTS) == {p.name for p in EXAMPLES.glob("*.py")}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if slow else n
                                  for n, slow in SCRIPTS.items()])
def test_example_runs_and_writes_only_into_its_output_folder(name, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    repo_before = _tree(REPO)
    r = subprocess.run([sys.executable, str(EXAMPLES / name)], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip(), f"{name} printed nothing"
    # files that appeared or vanished (an edit of a tracked file while the suite runs is not the example's)
    changed = sorted(_tree(REPO) ^ repo_before)
    assert not changed, f"{name} wrote into the repository: {changed[:10]}"
    outside = sorted(k for k in _tree(tmp_path) if not k.startswith("out/"))
    assert not outside, f"{name} wrote outside its output folder out/: {outside[:10]}"


def test_out_is_ignored_by_git():
    text = (REPO / ".gitignore").read_text(encoding="utf-8").split("\n")
    assert "out/" in text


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
