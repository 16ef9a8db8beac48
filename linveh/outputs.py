"""Output paths that linveh writes: checked before any long work, never losing a user's file.

Three tools, used by ``linveh report`` and ``linveh diagnose --json/--report``:

* :func:`check_dir` and :func:`check_file` validate an output path *before* a command
  starts its long work (the parent exists and is a folder, the path is not a file used
  as a folder, the folder is writable, an existing file is overwritten only with
  ``force``, a file name is not a folder), raising :class:`OutputPathError` (a
  ``ValueError``: a usage problem) or :class:`OwnershipError` (a ``FileExistsError``).
* :func:`write_file` writes one file atomically (a temporary file in the same folder,
  then ``os.replace``), so an interrupted write leaves the previous file whole.
* :class:`OwnedFolder` is a folder that a linveh command writes as a whole. The command
  builds its files in a staging folder inside the target (same file system) and
  :meth:`OwnedFolder.commit` moves them into place. A marker file (JSON) lists every
  file the command wrote with its SHA-256; a later run deletes or overwrites only files
  listed there whose content is unchanged. A file not listed (the user's), or listed but
  changed since, is left alone and reported; overwriting one needs ``force``.

Marker format (``MARKER`` of the command, e.g. ``.linveh-report.json``)::

    {"written_by": "linveh report", "linveh": "0.1.0", "files": {"index.md": "<sha256>", ...},
     ...the command's own reproducible fields...}

Nothing in the marker depends on the time or the machine's speed: timings and dates go to
a run log (``.linveh-run.json``, not listed, recognized by its ``written_by`` key), so that a
re-run that produces the same files leaves a version-controlled folder unchanged.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from pathlib import Path
from linveh import __version__
import sys

__all__ = ["OutputPathError", "OwnershipError", "check_dir", "check_file", "write_file", "OwnedFolder",
           "RUN_LOG", "PNG_METADATA", "sha256_file"]

#: PNG metadata of every figure linveh saves in an output folder: no software version, no date,
#: so that a re-run writes byte-identical files (``fig.savefig(..., metadata=PNG_METADATA)``).
PNG_METADATA = {"Software": None}
#: Name of the run log (timings, date, machine) beside a marker; not listed in the marker.
RUN_LOG = ".linveh-run.json"
#: Prefix of the staging folders that :class:`OwnedFolder` creates inside its target.
STAGING_PREFIX = ".linveh-tmp-"
_STAMP = ".linveh-staging"


class OutputPathError(ValueError):
    """An output path that cannot be written (a usage problem: named, before any work)."""


class OwnershipError(FileExistsError):
    """Writing would overwrite or delete a file that linveh did not write (or that changed since)."""


def sha256_file(path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _nearest_existing(path: Path) -> Path:
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def _check_parent(path: Path, option: str, what: str):
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        anc = _nearest_existing(parent)
        if anc.exists() and not anc.is_dir():
            raise OutputPathError(f"{option} {path}: {anc} is a file, not a folder")
        raise OutputPathError(f"{option} {path}: folder {parent} does not exist (create it first)")
    if not parent.is_dir():
        raise OutputPathError(f"{option} {path}: {parent} is a file, not a folder")
    if not path.exists() and not os.access(parent, os.W_OK | os.X_OK):
        raise OutputPathError(f"{option} {path}: folder {parent} is not writable, cannot create the {what}")


def check_dir(path, option="--out") -> Path:
    """Check that ``path`` can be an output folder: an existing writable folder, or creatable.

    Parameters
    ----------
    path : str or Path
        The folder.
    option : str
        Name used in messages (``"--out"``, ``"--report"``).

    Returns
    -------
    Path

    Raises
    ------
    OutputPathError
        The path is a file, lies under a file (``--out file/sub``), its parent does not
        exist, or the folder (or its parent) is not writable.
    """
    if not isinstance(path, (str, os.PathLike)) or str(path) == "":
        raise OutputPathError(f"{option}: expected a folder path, got {path!r}")
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise OutputPathError(f"{option} {path}: exists and is a file, not a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise OutputPathError(f"{option} {path}: folder is not writable (read-only)")
        return path
    _check_parent(path, option, "folder")
    return path


def check_file(path, option="--json", force=False) -> Path:
    """Check that ``path`` can be written as a file before any long work.

    Parameters
    ----------
    path : str or Path
        The file.
    option : str
        Name used in messages.
    force : bool
        Allow overwriting an existing file.

    Returns
    -------
    Path

    Raises
    ------
    OutputPathError
        The path is a folder (even with ``force``), its folder does not exist or is a
        file, or it cannot be written.
    OwnershipError
        The file exists and ``force`` is false.
    """
    if not isinstance(path, (str, os.PathLike)) or str(path) == "":
        raise OutputPathError(f"{option}: expected a file path, got {path!r}")
    path = Path(path)
    if path.is_dir():
        raise OutputPathError(f"{option} {path}: is a folder; give a file name")
    _check_parent(path, option, "file")
    if path.exists() or path.is_symlink():
        if not force:
            raise OwnershipError(f"{option} {path}: file exists; pass --force to overwrite it")
        if not os.access(path.parent, os.W_OK | os.X_OK):
            raise OutputPathError(f"{option} {path}: folder {path.parent} is not writable (read-only)")
    return path


def write_file(path, data) -> Path:
    """Write ``data`` (str as UTF-8, or bytes) to ``path`` atomically; returns the path."""
    path = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
        os.replace(tmp, path)
    except BaseException:
        if os.path.lexists(tmp):
            os.unlink(tmp)
        raise
    return path


def _files_under(root: Path, skip_staging=True) -> list:
    """Relative POSIX paths of the regular files and links under ``root`` (sorted)."""
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        if skip_staging:
            dirnames[:] = [d for d in dirnames if not d.startswith(STAGING_PREFIX)]
        for f in filenames:
            out.append((Path(dirpath) / f).relative_to(root).as_posix())
    return sorted(out)


def _short_list(items, n=5) -> str:
    items = list(items)
    more = f" and {len(items) - n} more" if len(items) > n else ""
    return ", ".join(items[:n]) + more


class OwnedFolder:
    """An output folder written as a whole by one linveh command (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The target folder (created if absent; its parent must exist).
    marker : str
        Marker file name, e.g. ``".linveh-report.json"``.
    tool : str
        The command, e.g. ``"linveh report"`` (stored as ``written_by``, used in messages).
    force : bool
        Write into a non-empty folder that this tool did not write, and overwrite files that
        it did not write (or that changed since) where the new output has a file of the same
        name. Files not in the new output are never deleted unless this tool wrote them and
        they are unchanged, with or without ``force``.
    option : str
        Option name used in messages (``"--out"``).
    say : callable, optional
        Where notes go (one str per call; default: stderr).

    Use :meth:`check` before the long work, :meth:`stage` to get the staging folder, then
    :meth:`commit` (or :meth:`abort`).
    """

    def __init__(self, path, marker, tool, force=False, option="--out", say=None):
        self.path = Path(path)
        self.marker = marker
        self.tool = tool
        self.force = bool(force)
        self.option = option
        self._say = say
        self._created = False
        self._staging = None
        self._old = None          # {rel: sha} listed in the old marker (verified files only)
        self._changed = []        # listed in the old marker but changed since
        self._foreign = []        # present but not listed

    # ------------------------------------------------------------------ helpers
    def say(self, msg):
        if self._say is not None:
            self._say(msg)
        else:
            print(f"{self.tool}: {msg}", file=sys.stderr, flush=True)

    def _read_json_of_tool(self, p: Path):
        """The JSON dict in ``p`` if this tool wrote it (``written_by``), else None."""
        try:
            if p.is_symlink() or not p.is_file() or p.stat().st_size > 50_000_000:
                return None
            d = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, ValueError, RecursionError):
            return None
        if isinstance(d, dict) and d.get("written_by") == self.tool:
            return d
        return None

    def _legacy_marker(self, p: Path) -> bool:
        """A marker of an older linveh version (no ``written_by``, no file list)."""
        try:
            d = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, ValueError, RecursionError):
            return False
        return isinstance(d, dict) and "linveh" in d and "written_by" not in d

    # ------------------------------------------------------------------ steps
    def check(self):
        """Validate the target before any work; classify what is in it.

        Raises
        ------
        OutputPathError
            See :func:`check_dir`.
        OwnershipError
            The folder is not empty and this tool did not write it (without ``force``), or
            files this tool wrote were changed since (without ``force``: they would be
            overwritten).
        """
        check_dir(self.path, self.option)
        self._old, self._changed, self._foreign = {}, [], []
        if not self.path.exists():
            return self
        present = [r for r in _files_under(self.path) if r not in (self.marker, RUN_LOG)]
        mk = self.path / self.marker
        info = self._read_json_of_tool(mk) if os.path.lexists(mk) else None
        if info is None and os.path.lexists(mk) and not self._legacy_marker(mk):
            present.append(self.marker)   # a file of that name that this tool did not write
        if os.path.lexists(self.path / RUN_LOG) and self._read_json_of_tool(self.path / RUN_LOG) is None:
            present.append(RUN_LOG)
        listed = {}
        if info is not None and isinstance(info.get("files"), dict):
            listed = {k: {v} for k, v in info["files"].items() if isinstance(v, str)}
            for k, v in (info.get("pending") or {}).items():
                if isinstance(v, str):
                    listed.setdefault(k, set()).add(v)
        for rel in sorted(present):
            p = self.path / rel
            if rel in listed and not p.is_symlink() and p.is_file():
                h = sha256_file(p)
                if h in listed[rel]:
                    self._old[rel] = h
                else:
                    self._changed.append(rel)
            else:
                self._foreign.append(rel)
        if info is None and present and not self.force:
            what = ("was written by an older linveh that did not list its files"
                    if self._legacy_marker(mk) else f"was not written by '{self.tool}'")
            raise OwnershipError(
                f"{self.option} {self.path}: folder is not empty and {what}; refusing to overwrite it "
                f"(pass --force to write anyway: files it did not write are left alone unless the new "
                f"output has a file of the same name)")
        if self._changed and not self.force:
            raise OwnershipError(
                f"{self.option} {self.path}: {len(self._changed)} file(s) that '{self.tool}' wrote were changed "
                f"since ({_short_list(self._changed)}); refusing to overwrite them (move them away, or pass "
                f"--force)")
        return self

    def stage(self) -> Path:
        """Create the target (if absent) and a fresh staging folder inside it; returns the staging folder."""
        if self._old is None:
            self.check()
        if not self.path.exists():
            self.path.mkdir()
            self._created = True
        self._remove_stale_staging()
        self._staging = Path(tempfile.mkdtemp(prefix=STAGING_PREFIX, dir=self.path))
        (self._staging / _STAMP).write_text(self.tool + "\n")
        return self._staging

    def _remove_stale_staging(self):
        """Remove staging folders of interrupted runs of this tool (they hold only what it wrote)."""
        for d in self.path.glob(STAGING_PREFIX + "*"):
            try:
                if d.is_dir() and not d.is_symlink() and (d / _STAMP).read_text().strip() == self.tool:
                    shutil.rmtree(d)
            except OSError:
                pass

    def abort(self):
        """Remove the staging folder (and the target if this run created it and it is empty)."""
        if self._staging is not None and self._staging.exists():
            shutil.rmtree(self._staging, ignore_errors=True)
        self._staging = None
        if self._created:
            try:
                self.path.rmdir()
            except OSError:
                pass

    def commit(self, info=None, run_log=None) -> list:
        """Move the staged files into place, delete this tool's stale files, write the marker.

        Parameters
        ----------
        info : dict, optional
            Reproducible fields stored in the marker (no timings, no dates).
        run_log : dict, optional
            Timings, date, machine: written to :data:`RUN_LOG` (not listed in the marker).

        Returns
        -------
        list of str
            Relative paths written.

        Raises
        ------
        OwnershipError
            A staged file would overwrite a file this tool did not write, or one that changed or
            appeared after :meth:`check` (without ``force``); nothing is changed then. A stale file of
            this tool's that the user changed after :meth:`check` is kept (its SHA-256 is checked again
            before it is deleted) and named in the note.
        """
        st = self._staging
        if st is None:
            raise RuntimeError("OwnedFolder.commit: stage() was not called")
        new = [r for r in _files_under(st, skip_staging=False) if r != _STAMP]
        blocked = [r for r in new if self._blocked(r)]
        if blocked:
            self.abort()
            raise OwnershipError(
                f"{self.option} {self.path}: the new output needs {_short_list(blocked)}, but a file or folder "
                f"that '{self.tool}' did not write stands in the way; nothing was changed (move it away)")
        foreign = set(self._foreign) | set(self._changed)
        ours = [self.marker] + ([RUN_LOG] if run_log is not None else [])
        # files that appeared or changed since check() (the long work ran in between): not ours either
        foreign |= {r for r in new if r not in foreign and not self._still_ours(r)}
        clash = [r for r in new + ours if r in foreign]
        if clash and not self.force:
            self.abort()
            raise OwnershipError(
                f"{self.option} {self.path}: the new output would overwrite {len(clash)} file(s) that "
                f"'{self.tool}' did not write ({_short_list(clash)}); nothing was changed (move them away, "
                f"or pass --force)")
        hashes = {r: sha256_file(st / r) for r in new}
        base = {"written_by": self.tool}
        base["linveh"] = __version__
        # interim marker: old and new hashes both count as this tool's, so an interruption
        # while the files move leaves every file recognizable
        interim = dict(base, files=dict(self._old), pending=hashes)
        write_file(self.path / self.marker, json.dumps(interim, indent=1, sort_keys=True) + "\n")
        for r in new:
            dst = self.path / r
            dst.parent.mkdir(parents=True, exist_ok=True)
            os.replace(st / r, dst)
        stale_kept = []
        for r, h in self._old.items():
            if r in hashes:
                continue
            p = self.path / r
            if p.is_file() and not p.is_symlink() and sha256_file(p) == h:
                p.unlink()
                self._prune_empty(p.parent)
            else:
                stale_kept.append(r)
        final = dict(base, **(info or {}), files=hashes)
        write_file(self.path / self.marker, json.dumps(final, indent=1, sort_keys=True) + "\n")
        if run_log is not None:
            write_file(self.path / RUN_LOG, json.dumps(dict(run_log, written_by=self.tool), indent=1) + "\n")
        shutil.rmtree(st, ignore_errors=True)
        self._staging = None
        if clash:
            self.say(f"overwrote {len(clash)} file(s) it did not write or that changed since (--force): "
                     f"{_short_list(clash)}")
        kept = sorted((set(self._foreign) | set(self._changed) | set(stale_kept)) - set(new) - set(ours))
        if kept:
            self.say(f"left alone {len(kept)} file(s) in {self.path} that it did not write or that changed "
                     f"since: {_short_list(kept)}")
        return new

    def _still_ours(self, rel: str) -> bool:
        """True when ``rel`` is absent from the target, or is the file this tool wrote, unchanged since."""
        p = self.path / rel
        if not os.path.lexists(p):
            return True
        return rel in self._old and p.is_file() and not p.is_symlink() and sha256_file(p) == self._old[rel]

    def _blocked(self, rel: str) -> bool:
        """True when a parent of ``rel`` in the target exists as a non-folder (a user's file)."""
        p = self.path
        for part in Path(rel).parts[:-1]:
            p = p / part
            if os.path.lexists(p) and (p.is_symlink() or not p.is_dir()):
                return True
        dst = self.path / rel
        return dst.is_dir() and not dst.is_symlink()

    def _prune_empty(self, d: Path):
        """Remove ``d`` and its parents up to the target while they are empty."""
        root = self.path.resolve()
        d = d.resolve()
        while d != root and root in d.parents:
            try:
                d.rmdir()
            except OSError:
                return
            d = d.parent
