"""File names inside a measurement-set folder: what the reader (:mod:`linveh.io.manifest`) and the
writer (:mod:`linveh.io.writer`) both refuse."""

from __future__ import annotations

import re
from pathlib import PurePosixPath

from linveh.csvread import _CONTROL

__all__ = ["MAX_PATH_CHARS", "relative_name_problem"]

#: Longest file path of a set (characters).
MAX_PATH_CHARS = 255


def relative_name_problem(name):
    """What is wrong with ``name`` as the path of a file inside a set folder, or None.

    Refused: more than :data:`MAX_PATH_CHARS` characters, a component over 255
    bytes, control characters, backslashes, absolute paths (``/x``, ``C:x``) and
    ``..`` components. (Links are checked where the file is opened.)
    """
    parts = PurePosixPath(name).parts
    if len(name) > MAX_PATH_CHARS:
        return f"{len(name)} characters; expected a file name of at most {MAX_PATH_CHARS}"
    if _CONTROL.search(name):
        return "a file name with a control character; expected a plain relative path"
    if "\\" in name:
        return f"{name!r}: use '/' between folder names (a backslash is not portable)"
    if name.startswith("/") or re.match(r"[A-Za-z]:", name):
        return f"{name!r} is an absolute path; expected a path relative to the set folder"
    if ".." in parts:
        return f"{name!r} leaves the set folder ('..'); expected a file inside it"
    if any(len(part.encode("utf-8", "replace")) > 255 for part in parts):
        return "a path component longer than 255 bytes; expected a file name of at most 255"
    return None
