"""Helpers shared by the report tests: importable stand-in section modules and a folder snapshot."""

import linveh.report as rep


def install_sections(tmp_path, monkeypatch, package, sources):
    """Write ``sources`` ({module: source text}) as the package ``package`` under ``tmp_path/mods``, make it
    importable (also in spawned workers, through ``sys.path``) and append its modules to the report's
    ``SECTIONS``; returns their dotted names in order."""
    pkg = tmp_path / "mods" / package
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    for name, text in sources.items():
        (pkg / f"{name}.py").write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path / "mods"))
    names = [f"{package}.{name}" for name in sources]
    monkeypatch.setattr(rep, "SECTIONS", list(rep.SECTIONS) + names)
    return names


def snapshot(root, skip=(rep.RUN_LOG,)):
    """Every file below ``root`` (but the names in ``skip``): relative path -> bytes."""
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and p.name not in skip}
