"""linveh.outputs: output paths checked before work, and folders that never lose a user's file."""
import json
import os

import pytest

from linveh.outputs import (OutputPathError, OwnedFolder, OwnershipError, RUN_LOG, check_dir, check_file,
                            sha256_file, write_file)

MARK = ".test-marker.json"


def _snapshot(root):
    """{relative path: bytes} of every file under ``root``."""
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def _write(folder, files, force=False, run_log=None):
    """One run of a tool writing ``files`` ({rel: text}) into an OwnedFolder; returns the notes said."""
    notes = []
    of = OwnedFolder(folder, MARK, "linveh test", force=force, say=notes.append).check()
    st = of.stage()
    for rel, text in files.items():
        (st / rel).parent.mkdir(parents=True, exist_ok=True)
        (st / rel).write_text(text)
    of.commit(info={"n": len(files)}, run_log=run_log)
    return notes


def test_check_dir_and_file_name_the_problem(tmp_path):
    f = tmp_path / "file.txt"
    f.write_text("x")
    with pytest.raises(OutputPathError, match="is a file, not a folder"):
        check_dir(f / "sub")
    with pytest.raises(OutputPathError, match="exists and is a file"):
        check_dir(f)
    with pytest.raises(OutputPathError, match="does not exist"):
        check_dir(tmp_path / "nodir" / "out")
    assert check_dir(tmp_path / "new") == tmp_path / "new" and not (tmp_path / "new").exists()
    with pytest.raises(OutputPathError, match="is a folder; give a file name"):
        check_file(tmp_path, "--json", force=True)
    with pytest.raises(OutputPathError, match="nodir does not exist"):
        check_file(tmp_path / "nodir" / "x.json", "--json")
    with pytest.raises(OwnershipError, match="--force"):
        check_file(f, "--json")
    assert check_file(f, "--json", force=True) == f
    with pytest.raises(OutputPathError, match="expected a file path"):
        check_file("", "--json")


def test_check_dir_refuses_a_read_only_folder(tmp_path, monkeypatch):
    ro = tmp_path / "ro"
    ro.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if str(p) == str(ro) else real(p, mode))
    with pytest.raises(OutputPathError, match="not writable"):
        check_dir(ro)
    with pytest.raises(OutputPathError, match="not writable"):
        check_file(ro / "x.json", "--json")


def test_write_file_is_atomic_and_leaves_no_temporary(tmp_path):
    p = write_file(tmp_path / "a.json", "{}\n")
    write_file(p, b"[1]\n")
    assert p.read_bytes() == b"[1]\n" and sorted(x.name for x in tmp_path.iterdir()) == ["a.json"]


def test_rerun_replaces_own_files_and_keeps_the_users(tmp_path):
    out = tmp_path / "out"
    _write(out, {"index.md": "v1", "figures/a.png": "A1", "figures/old.png": "old"})
    marker = json.loads((out / MARK).read_text())
    assert marker["written_by"] == "linveh test"
    assert marker["files"]["figures/a.png"] == sha256_file(out / "figures/a.png")
    (out / "figures" / "mine.png").write_text("user figure")
    (out / "notes.txt").write_text("user notes")
    notes = _write(out, {"index.md": "v2", "figures/a.png": "A2", "tables/t.csv": "x"})
    snap = _snapshot(out)
    assert snap["index.md"] == b"v2" and snap["figures/a.png"] == b"A2" and snap["tables/t.csv"] == b"x"
    assert "figures/old.png" not in snap                            # its own stale file: removed
    assert snap["figures/mine.png"] == b"user figure" and snap["notes.txt"] == b"user notes"
    assert any("left alone 2 file(s)" in n and "notes.txt" in n for n in notes)
    assert not [p for p in out.iterdir() if p.name.startswith(".linveh-tmp-")]


def test_changed_files_are_never_overwritten_without_force(tmp_path):
    out = tmp_path / "out"
    _write(out, {"index.md": "v1", "stale.md": "s1"})
    (out / "index.md").write_text("edited by the user")
    (out / "stale.md").write_text("also edited")
    before = _snapshot(out)
    with pytest.raises(OwnershipError, match="changed since.*index.md"):
        _write(out, {"index.md": "v2"})
    assert _snapshot(out) == before
    notes = _write(out, {"index.md": "v2"}, force=True)
    assert (out / "index.md").read_text() == "v2"                 # same name, --force: overwritten, said so
    assert (out / "stale.md").read_text() == "also edited"          # not in the new output: left alone
    assert any("overwrote 1 file" in n for n in notes) and any("stale.md" in n for n in notes)


def test_a_users_file_in_the_way_is_refused_and_nothing_changes(tmp_path):
    out = tmp_path / "out"
    _write(out, {"index.md": "v1"})
    (out / "figures").mkdir()
    (out / "figures" / "a.png").write_text("the user's a.png")
    (out / "tables").write_text("a file where a folder is needed")
    before = _snapshot(out)
    with pytest.raises(OwnershipError, match="would overwrite 1 file.*figures/a.png"):
        _write(out, {"index.md": "v2", "figures/a.png": "A"})
    with pytest.raises(OwnershipError, match="tables/t.csv.*stands in the way"):
        _write(out, {"tables/t.csv": "x"}, force=True)
    assert _snapshot(out) == before


def test_foreign_and_legacy_folders_need_force(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "data.csv").write_text("1,2")
    with pytest.raises(OwnershipError, match="not written by 'linveh test'"):
        _write(out, {"index.md": "v1"})
    _write(out, {"index.md": "v1"}, force=True)
    assert (out / "data.csv").read_text() == "1,2"
    legacy = tmp_path / "legacy"
    legacy.mkdir()
    (legacy / MARK).write_text(json.dumps({"linveh": "0.0.9", "sections": []}))
    (legacy / "index.md").write_text("old")
    with pytest.raises(OwnershipError, match="older linveh"):
        _write(legacy, {"index.md": "v1"})


def test_failed_or_interrupted_runs_leave_the_previous_output_whole(tmp_path):
    out = tmp_path / "out"
    _write(out, {"index.md": "v1", "figures/a.png": "A1"})
    before = _snapshot(out)
    of = OwnedFolder(out, MARK, "linveh test").check()
    st = of.stage()
    (st / "index.md").write_text("half")
    of.abort()                                   # a failed build
    assert _snapshot(out) == before
    of = OwnedFolder(out, MARK, "linveh test").check()
    (of.stage() / "index.md").write_text("half") # killed: staging left behind
    assert _snapshot(out)["index.md"] == b"v1"
    _write(out, {"index.md": "v2"})              # the next run removes the stale staging folder
    assert not [p for p in out.iterdir() if p.name.startswith(".linveh-tmp-")]


def test_interrupted_move_keeps_every_file_recognizable(tmp_path):
    out = tmp_path / "out"
    _write(out, {"a.md": "a1", "b.md": "b1"})
    # state after an interruption between the moves: interim marker lists old and new hashes
    of = OwnedFolder(out, MARK, "linveh test").check()
    st = of.stage()
    (st / "a.md").write_text("a2")
    (st / "b.md").write_text("b2")
    orig = os.replace
    calls = []

    def replace_then_die(src, dst):
        if str(dst).endswith("b.md"):
            raise KeyboardInterrupt
        calls.append(dst)
        return orig(src, dst)
    os.replace = replace_then_die
    try:
        with pytest.raises(KeyboardInterrupt):
            of.commit()
    finally:
        os.replace = orig
    assert (out / "a.md").read_text() == "a2" and (out / "b.md").read_text() == "b1"
    _write(out, {"a.md": "a3", "b.md": "b3"})    # both recognized as its own, no --force needed
    assert (out / "a.md").read_text() == "a3" and (out / "b.md").read_text() == "b3"


def test_run_log_is_written_beside_and_not_listed(tmp_path):
    out = tmp_path / "out"
    _write(out, {"index.md": "v1"}, run_log={"seconds_total": 1.5})
    _write(out, {"index.md": "v1"}, run_log={"seconds_total": 2.5})
    assert json.loads((out / RUN_LOG).read_text())["seconds_total"] == 2.5
    assert RUN_LOG not in json.loads((out / MARK).read_text())["files"]


def _staged_run(folder, files):
    """Start a run: check, stage ``files``; returns (folder object, notes) before the commit."""
    notes = []
    of = OwnedFolder(folder, MARK, "linveh test", say=notes.append).check()
    st = of.stage()
    for rel, text in files.items():
        (st / rel).parent.mkdir(parents=True, exist_ok=True)
        (st / rel).write_text(text)
    return of, notes


def test_a_file_edited_between_check_and_commit_is_kept_and_named(tmp_path):
    """The long work runs between check() and commit(): a stale file of the tool's that the user
    edits meanwhile is not deleted (its SHA-256 is checked again at commit) and is named."""
    out = tmp_path / "out"
    _write(out, {"index.md": "v1", "figures/old.png": "old", "tables/gone.csv": "g"})
    of, notes = _staged_run(out, {"index.md": "v2"})
    assert of._old.keys() == {"index.md", "figures/old.png", "tables/gone.csv"}   # all unchanged at check
    edited = b"the user's annotations\n"
    (out / "figures" / "old.png").write_bytes(edited)       # during the long work
    of.commit()
    assert (out / "figures" / "old.png").read_bytes() == edited
    assert not (out / "tables" / "gone.csv").exists()          # unchanged stale file: removed
    assert any("left alone 1 file(s)" in n and "figures/old.png" in n for n in notes), notes
    assert "figures/old.png" not in json.loads((out / MARK).read_text())["files"]


def test_a_file_edited_or_created_between_check_and_commit_is_not_overwritten(tmp_path):
    out = tmp_path / "out"
    _write(out, {"index.md": "v1"})
    of, _ = _staged_run(out, {"index.md": "v2", "new.md": "n"})
    (out / "index.md").write_text("edited during the run")
    (out / "new.md").write_text("the user's new.md")
    before = {k: v for k, v in _snapshot(out).items() if not k.startswith(".linveh-tmp-")}
    with pytest.raises(OwnershipError, match=r"would overwrite 2 file\(s\).*index\.md, new\.md"):
        of.commit()
    assert _snapshot(out) == before
    assert not [p for p in out.iterdir() if p.name.startswith(".linveh-tmp-")]


def test_notes_count_what_they_leave_out_and_the_marker_names_the_version(tmp_path):
    from linveh import __version__
    out = tmp_path / "out"
    _write(out, {"index.md": "v1"})
    for i in range(7):
        (out / f"user{i}.txt").write_text("mine")
    notes = _write(out, {"index.md": "v2"})
    assert any("left alone 7 file(s)" in n and n.endswith("user4.txt and 2 more") for n in notes), notes
    marker = json.loads((out / MARK).read_text())
    assert marker["linveh"] == __version__ and marker["n"] == 1


def test_commit_after_abort_is_refused(tmp_path):
    of = OwnedFolder(tmp_path / "out", MARK, "linveh test").check()
    of.stage()
    of.abort()
    with pytest.raises(RuntimeError, match=r"stage\(\) was not called"):
        of.commit()


def test_a_users_run_log_is_not_overwritten_without_force(tmp_path):
    out = tmp_path / "out"
    _write(out, {"index.md": "v1"})
    (out / RUN_LOG).write_text('{"my": "own log"}\n')          # not written by this tool
    with pytest.raises(OwnershipError, match=r"would overwrite 1 file\(s\).*\.linveh-run\.json"):
        _write(out, {"index.md": "v2"}, run_log={"seconds_total": 1.0})
    assert (out / RUN_LOG).read_text() == '{"my": "own log"}\n'
    _write(out, {"index.md": "v2"})                             # no run log this time: the user's stays
    assert (out / RUN_LOG).read_text() == '{"my": "own log"}\n'


def test_write_file_stages_a_hidden_temporary_beside_the_file(tmp_path, monkeypatch):
    seen = []
    real = os.replace
    monkeypatch.setattr(os, "replace", lambda src, dst: seen.append(os.path.basename(src)) or real(src, dst))
    write_file(tmp_path / "a.json", "{}\n")
    assert len(seen) == 1 and seen[0].startswith(".a.json.") and seen[0].endswith(".tmp")


def test_abort_does_not_raise_when_the_staging_folder_cannot_be_removed(tmp_path, monkeypatch):
    of = OwnedFolder(tmp_path / "out", MARK, "linveh test").check()
    (of.stage() / "a.md").write_text("half")

    def deny(*a, **k):
        raise PermissionError("denied")
    monkeypatch.setattr(os, "unlink", deny)
    of.abort()                                    # a failed build's clean-up never hides the build's own error
    monkeypatch.undo()
    with pytest.raises(RuntimeError, match=r"stage\(\) was not called"):
        of.commit()
