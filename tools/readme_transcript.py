"""The README's shell transcript (``linveh simulate --with`` -> ``compare`` -> ``diagnose`` -> ``compare --model``).

The transcript is the ``console`` block after :data:`MARK` in README.md: lines starting with ``$ `` are
commands, the lines after one are lines it prints (``...`` marks lines left out). ``tests/test_cli_loop.py``
runs the commands in a temporary folder and requires every quoted line among the printed ones.

``python3 tools/readme_transcript.py`` re-runs the commands (in a temporary folder, with this tree's
linveh) and rewrites each quoted line with the printed line of the same shape (its text with every number
replaced by ``#``, its signs in words by ``~``), for when a change of linveh legitimately changes the numbers; lines whose shape no
longer appears are named and left as they are. The prose after the block quotes some numbers too:
read it again after an update.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
MARK = "<!-- transcript: tests/test_cli_loop.py -->"
_BLOCK = re.compile(r"```console\n(.*?)```", re.S)
_NUMBER = re.compile(r"(?<![\w.-])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")   # not inside a name (hard-6mph)


def transcript(text=None):
    """``[(command, [quoted lines])]`` of the README's transcript."""
    text = README.read_text(encoding="utf-8") if text is None else text
    if MARK not in text:
        raise ValueError(f"{README}: no transcript marker {MARK}")
    block = _BLOCK.search(text[text.index(MARK):]).group(1)
    steps = []
    for line in block.splitlines():
        if line.startswith("$ "):
            steps.append((line[2:], []))
        elif steps and line.strip() != "...":
            steps[-1][1].append(line.rstrip())
    return steps


def run(cmd, cwd, timeout_s=900):
    """Run one ``linveh ...`` command of the transcript in ``cwd`` with this tree's linveh."""
    argv = shlex.split(cmd)
    if argv[0] != "linveh":
        raise ValueError(f"transcript command {cmd!r}: expected 'linveh ...'")
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "linveh", *argv[1:]], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout_s)


_SIGN_WORDS = re.compile(r"\b(?:above|below|high|low|rises|falls)\b")


def shape(line):
    """A line with every number replaced by ``#`` and every sign in words (above/below, too high/low,
    rises/falls) by ``~``."""
    return _SIGN_WORDS.sub("~", _NUMBER.sub("#", line))


def update():
    """Re-run the transcript and rewrite its quoted lines from the real output (module docstring)."""
    text = README.read_text(encoding="utf-8")
    start = text.index(MARK)
    m = _BLOCK.search(text, start)
    old_lines = m.group(1).splitlines()
    new_lines, unmatched = [], []
    with tempfile.TemporaryDirectory() as tmp:
        printed = []
        for line in old_lines:
            if line.startswith("$ "):
                r = run(line[2:], tmp)
                if r.returncode != 0:
                    raise SystemExit(f"{line[2:]}: exit {r.returncode}: {r.stderr.strip()[-500:]}")
                printed = [ln.rstrip() for ln in r.stdout.splitlines()]
                new_lines.append(line)
                continue
            if line.strip() == "...":
                new_lines.append(line)
                continue
            if line in printed:                # printed in order: what is left follows this line
                new_lines.append(line)
                del printed[:printed.index(line) + 1]
                continue
            same = [p for p in printed if shape(p) == shape(line)]
            if same:
                new_lines.append(same[0])
                del printed[:printed.index(same[0]) + 1]
            else:
                unmatched.append(line)
                new_lines.append(line)
    body = "\n".join(new_lines) + "\n"
    README.write_text(text[:m.start(1)] + body + text[m.end(1):], encoding="utf-8")
    for line in unmatched:
        print(f"not printed any more (left as it was): {line}", file=sys.stderr)
    return not unmatched


if __name__ == "__main__":
    sys.exit(0 if update() else 1)
