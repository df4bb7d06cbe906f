"""AL503 nps-model-mismatch: what NPS flies against what the mixer drives."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from airlint.model.jsbsim import rotors
from airlint.rules.base import LintOptions
from airlint.run.runner import lint_data
from airlint.source.jsbsim import read_model
from tests.conftest import FIXTURES, run_cli
from tests.rules.crosscheck import lint

MODELS = FIXTURES.parent / "conf" / "simulator" / "jsbsim" / "aircraft"


@pytest.mark.parametrize(
    ("model", "places"),
    [
        ("example_x_quad", {"nw_motor": (1, -1, -1), "ne_motor": (1, 1, 1)}),
        ("example_quad_numbered", {"m1": (1, -1, -1), "m3": (-1, 1, -1), "m4": (-1, -1, 1)}),
    ],
)
def test_rotors_are_read_in_the_body_frame(
    model: str, places: dict[str, tuple[int, int, int]]
) -> None:
    """Structural x aft becomes body x forward; the yaw reaction's sign is the spin."""
    found = rotors(read_model(str(MODELS / f"{model}.xml")))
    assert found is not None and len(found) == 4
    for effect in found:
        if effect.name in places:
            assert effect.place is not None
            x, y = effect.place
            assert (int(x > 0) - int(x < 0), int(y > 0) - int(y < 0), effect.spin) == places[
                effect.name
            ]


@pytest.mark.parametrize(
    ("fixture", "words"),
    [
        ("AL503_rotor_count_fail.xml", "has 8 rotors"),
        ("AL503_rotated_names_fail.xml", "[0] m2 is the model's front-right CCW rotor"),
        ("AL503_undefined_name_fail.xml", "defines no fcs/ property front_left"),
    ],
)
def test_each_cause_is_one_finding(fixture: str, words: str) -> None:
    found = [finding for finding in lint(fixture) if finding.code == "AL503"]
    assert len(found) == 1 and words in found[0].message


def test_a_model_that_fits_is_quiet() -> None:
    assert [f for f in lint("AL503_nps_model_mismatch_pass.xml") if f.code[:4] == "AL50"] == []


def test_names_whose_spelling_is_wrong_are_left_to_al501() -> None:
    """The same cause, the names rotated by their spelling, is AL501's alone."""
    data = (FIXTURES / "AL503_nps_model_mismatch_pass.xml").read_text()
    rotated = data.replace(
        "nw_motor, ne_motor, se_motor, sw_motor", "ne_motor, se_motor, sw_motor, nw_motor"
    )

    path = FIXTURES / "AL503_nps_model_mismatch_pass.xml"
    codes = [f.code for f in lint_data(rotated.encode(), str(path), LintOptions()).findings]
    assert codes.count("AL501") == 1 and "AL503" not in codes


def test_show_draws_the_model_s_rotors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``show`` draws each output's rotor in the model, red where AL503 says it is against the
    table, and says so in its text."""
    for fixture, against in (
        ("AL503_rotated_names_fail.xml", 4),
        ("AL503_nps_model_mismatch_pass.xml", 0),
    ):
        picture = tmp_path / f"{fixture}.svg"
        status, out, _ = run_cli(capsys, "show", str(FIXTURES / fixture), "--svg", str(picture))
        assert status in (0, 1)
        drawn = picture.read_text()
        squares = re.findall(r'<rect [^>]*fill-opacity="0.85" stroke="(#[0-9A-F]+)"', drawn)
        assert len(squares) == 4
        assert squares.count("#D00000") == against
        assert "NPS's JSBSim model" in drawn
        assert ("against the table" in out) == bool(against)


def test_an_indi_quad_flown_with_a_model_of_twice_the_rotors() -> None:
    """The splash4 case: four INDI rotors simulated with a model of many more (here eight), fed
    names the model has."""
    data = (FIXTURES / "indi_quad_x.xml").read_text()
    octo = data.replace(
        '<define name="ACTUATOR_NAMES" value="nw_motor, ne_motor, se_motor, sw_motor"',
        '<define name="JSBSIM_MODEL" value="example_octo"/>\n'
        '    <define name="ACTUATOR_NAMES" value="m1, m2, m3, m4"',
    )
    assert octo != data
    path = FIXTURES / "indi_quad_x.xml"
    codes = [f.code for f in lint_data(octo.encode(), str(path), LintOptions()).findings]
    found = [
        f for f in lint_data(octo.encode(), str(path), LintOptions()).findings if f.code == "AL503"
    ]
    assert codes.count("AL503") == 1 and "has 8 rotors" in found[0].message
    assert "INDI drives 4" in found[0].message
