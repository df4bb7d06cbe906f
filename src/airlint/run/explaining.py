"""What ``airlint show`` explains: a preset, or each mixing table of an airframe file, read
and linted as ``check`` would (with its sidecar geometry, if it has one)."""

from __future__ import annotations

from pathlib import Path

from airlint.analysis import explain
from airlint.analysis.explain import Explanation, explain_table
from airlint.errors import UsageError
from airlint.math.layout import Geometry
from airlint.model.mixing import mixing_tables
from airlint.rules.base import LintOptions
from airlint.rules.engine import lint_bytes
from airlint.run.runner import Target, load_geometry_spec, read_target, sidecar_for


def geometry_of(spec: str | None) -> Geometry | None:
    """The geometry a ``--geometry`` names (a preset or a TOML file), or None."""
    return None if spec is None else load_geometry_spec(spec)


def preset_name(spec: str) -> str:
    """The name of the preset (or coaxial layout) ``spec`` names."""
    from airlint.math.geometry import (  # noqa: PLC0415 (the mixing math, only for a table)
        COAXIAL_LAYOUTS,
        PRESETS,
        find_preset,
    )

    preset = find_preset(spec)
    if preset is not None:
        return preset.name
    if spec.strip().upper() in COAXIAL_LAYOUTS:
        return spec.strip().upper()
    names = ", ".join([*PRESETS, *COAXIAL_LAYOUTS])
    raise UsageError(f"unknown preset {spec!r} (one of {names} or 1-6)")


def explain_preset(spec: str, declared: Geometry | None = None) -> Explanation:
    """A preset's own table (by name or TYPE number) or a coaxial layout's (X8, Y6), compared
    with ``declared`` if given."""
    return explain.explain_preset(preset_name(spec), declared)


def explain_file(
    path: str, geometry_spec: str | None, only: int | None = None
) -> tuple[str, list[Explanation]]:
    """The airframe's name and an explanation of each of its mixing tables (or the ``only``-th)."""

    try:
        shown, data = read_target(Target(path, True), None)
    except OSError as error:
        raise UsageError(f"{path}: {error.strerror or error}") from None
    spec = geometry_spec or sidecar_for(path)
    geometry = geometry_of(spec)
    report = lint_bytes(data, shown, LintOptions(geometry=geometry))
    airframe = report.airframe
    assert airframe is not None
    name = (airframe.root.get("name") if airframe.root is not None else None) or Path(shown).name
    tables = mixing_tables(airframe) if airframe.is_airframe else []
    if only is not None:
        if not 1 <= only <= len(tables):
            raise UsageError(f"--table {only}: {shown} has {len(tables)} mixing table(s)")
        tables = [tables[only - 1]]
    if not tables:
        why = "not an airframe"
        if airframe.is_airframe:
            why = "no MOTOR_MIXING_ or SUPERVISION_ section"
        return name, [Explanation("", problem=why)]
    return name, [explain_table(t, airframe, geometry, report.findings) for t in tables]
