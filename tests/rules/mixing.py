"""Airframes around one mixing table, for the geometry rules' tests."""

from __future__ import annotations

from collections.abc import Sequence

from airlint.findings import Finding
from airlint.math.layout import Geometry
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes


def array(values: Sequence[int]) -> str:
    return "{ " + ", ".join(str(v) for v in values) + " }"


def airframe(
    columns: Sequence[Sequence[int]], scale: int = 256, laws: str = "", extra: str = ""
) -> bytes:
    """An airframe whose only section is a MOTOR_MIXING_ table of these four columns."""
    roll, pitch, yaw, thrust = columns
    return (
        '<airframe name="t">\n'
        + (f"  <command_laws>\n{laws}  </command_laws>\n" if laws else "")
        + '  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
        + extra
        + f'    <define name="NB_MOTOR" value="{len(roll)}"/>\n'
        f'    <define name="SCALE" value="{scale}"/>\n'
        f'    <define name="ROLL_COEF" value="{array(roll)}"/>\n'
        f'    <define name="PITCH_COEF" value="{array(pitch)}"/>\n'
        f'    <define name="YAW_COEF" value="{array(yaw)}"/>\n'
        f'    <define name="THRUST_COEF" value="{array(thrust)}"/>\n'
        "  </section>\n</airframe>\n"
    ).encode()


def findings(
    columns: Sequence[Sequence[int]],
    scale: int = 256,
    geometry: Geometry | None = None,
    laws: str = "",
) -> list[Finding]:
    return lint_bytes(
        airframe(columns, scale, laws), "t.xml", LintOptions(geometry=geometry)
    ).findings


def codes(found: Sequence[Finding], prefix: str = "AL2") -> list[str]:
    return sorted(f.code for f in found if f.code.startswith(prefix))


QUAD_X = [
    [181, -181, -181, 181],
    [181, 181, -181, -181],
    [-128, 128, -128, 128],
    [256, 256, 256, 256],
]
