"""AL502 nps-model-missing, and the model lookup it shares with AL503."""

from __future__ import annotations

import shutil
from pathlib import Path

from airlint.rules.base import LintOptions
from airlint.rules.nps.shared import model_name, model_path
from airlint.run.runner import lint_data
from tests.conftest import FIXTURES

MODELS = FIXTURES.parent / "conf" / "simulator" / "jsbsim" / "aircraft"
FAIL = FIXTURES / "AL502_nps_model_missing_fail.xml"


def _tree(root: Path, whole: bool) -> Path:
    airframes = root / "conf" / "airframes"
    airframes.mkdir(parents=True)
    if whole:
        (root / "conf" / "modules").mkdir()
        (root / "sw").mkdir()
    shutil.copytree(MODELS, root / "conf" / "simulator" / "jsbsim" / "aircraft")
    return airframes


def _codes(path: Path) -> tuple[set[str], set[str]]:
    report = lint_data(path.read_bytes(), str(path), LintOptions())
    return {finding.code for finding in report.findings}, set(report.notes)


def test_a_missing_model_is_reported_in_a_whole_tree_only(tmp_path: Path) -> None:
    whole = _tree(tmp_path / "whole", whole=True) / "a.xml"
    whole.write_bytes(FAIL.read_bytes())
    assert "AL502" in _codes(whole)[0]
    partial = _tree(tmp_path / "partial", whole=False) / "a.xml"
    partial.write_bytes(FAIL.read_bytes())
    codes, notes = _codes(partial)
    assert "AL502" not in codes and "nps-unchecked" in notes


def test_a_present_model_is_read(tmp_path: Path) -> None:
    airframe = _tree(tmp_path, whole=True) / "a.xml"
    airframe.write_bytes(FAIL.read_bytes().replace(b"example_quad", b"example_octo"))
    codes, _ = _codes(airframe)
    assert "AL502" not in codes and "AL503" in codes  # read: eight rotors for four motors


def test_model_names_as_airframes_write_them() -> None:
    assert model_name_of("simple_x_quad") == "simple_x_quad"
    assert model_name_of("&quot;bebop&quot;") == "bebop"
    assert model_name_of("AGGIEAIR/minion") == "AGGIEAIR/minion"


def test_a_model_name_cannot_leave_the_model_folder(tmp_path: Path) -> None:
    assert model_path(str(tmp_path), "../../../etc/passwd") is None
    inside = model_path(str(tmp_path), "AGGIEAIR/minion")
    assert inside is not None and inside.endswith("aircraft/AGGIEAIR/minion.xml")


def model_name_of(value: str) -> str | None:
    from airlint.model.airframe import build  # noqa: PLC0415 (test helper)
    from airlint.rules.nps.shared import model_define  # noqa: PLC0415
    from airlint.source.scanner import scan  # noqa: PLC0415

    text = (
        '<airframe name="a"><section name="SIMULATOR" prefix="NPS_">'
        f'<define name="JSBSIM_MODEL" value="{value}"/></section></airframe>'
    )
    define = model_define(build(scan(text.encode())))
    assert define is not None
    return model_name(define)
