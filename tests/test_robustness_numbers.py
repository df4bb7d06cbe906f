"""Odd numbers in an airframe or its sidecar (issue 18, points 15 and 16): each gives a clear
finding or a one-line usage error, never silence or an internal error.

docs/safety.md lists these guarantees with the tests that show them.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.conftest import run_cli


def airframe(scale: str = "256", roll: str = "0, 0, 0, 0", nb_motor: str = "4") -> str:
    return (
        '<airframe name="a">\n<section name="MIXING" prefix="MOTOR_MIXING_">\n'
        f'<define name="NB_MOTOR" value="{nb_motor}"/>\n<define name="SCALE" value="{scale}"/>\n'
        f'<define name="ROLL_COEF" value="{{ {roll} }}"/>\n'
        '<define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>\n'
        '<define name="YAW_COEF" value="{ -256, 256, -256, 256 }"/>\n'
        '<define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>\n'
        "</section>\n</airframe>\n"
    )


def check(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str
) -> tuple[int, list[dict[str, object]], str]:
    path = tmp_path / "a.xml"
    path.write_text(text)
    status, out, err = run_cli(
        capsys, "check", "--isolated", "--no-cache", "--format", "json-lines", str(path)
    )
    return status, [json.loads(line) for line in out.splitlines()], err


@pytest.mark.parametrize("scale", ["0", "-0", "-256", "abc", "256.5", ""])
def test_p15_a_bad_scale_is_a_finding_and_the_shape_is_still_judged(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], scale: str
) -> None:
    status, findings, err = check(tmp_path, capsys, airframe(scale))
    codes = {str(f["code"]) for f in findings}
    assert status == 1 and err == ""
    assert {"AL110", "AL201"} <= codes  # the bad SCALE, and the all-zero ROLL_COEF


def test_p16_an_overflowing_entry_is_reported_not_computed_with(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status, findings, _ = check(tmp_path, capsys, airframe(roll="1e308, -256, -256, 256"))
    codes = [str(f["code"]) for f in findings]
    assert status == 1 and "AL111" in codes
    assert "AL201" not in codes  # no "rank 0 < 3" through overflow


def test_p16_hex_literals_evaluate(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = airframe(scale="0x100", roll="0x100, -0x100, -0x100, 0x100", nb_motor="0x4")
    status, findings, _ = check(tmp_path, capsys, text)
    loud = [f for f in findings if f["severity"] != "info"]
    assert status == 0 and loud == []
    assert not [f for f in findings if f["code"] == "AL108"]


def test_p16_a_5000_digit_nb_motor_is_reported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = airframe(roll="256, -256, -256, 256", nb_motor="5" * 5000)
    status, findings, err = check(tmp_path, capsys, text)
    (found,) = [f for f in findings if f["code"] == "AL101"]
    assert status == 1 and err == ""
    assert "beyond any array size" in str(found["message"]) and len(str(found["message"])) < 300


@pytest.mark.parametrize("digits", [4300, 5000])
@pytest.mark.parametrize("command", ["check", "fix", "show"])
def test_p16_a_sidecar_scale_of_thousands_of_digits_is_a_one_line_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str, digits: int
) -> None:
    path = tmp_path / "a.xml"
    path.write_text(airframe(roll="256, -256, -256, 256"))
    sidecar = tmp_path / "a.geometry.toml"
    sidecar.write_text(
        f"scale = {'4' * digits}\n"
        + "".join(
            f'[[rotor]]\nx = {x}\ny = {y}\nspin = "{spin}"\n'
            for x, y, spin in ((1, 1, "CW"), (1, -1, "CCW"), (-1, -1, "CW"), (-1, 1, "CCW"))
        )
    )
    options = {"check": ["--isolated", "--no-cache"], "fix": ["--isolated"], "show": []}[command]
    status, out, err = run_cli(capsys, command, *options, str(path))
    assert status == 2
    lines = [line for line in err.splitlines() if "a.geometry.toml" in line]
    assert lines and all(len(line) < 300 for line in lines)
    assert "Traceback" not in err + out and "internal error" not in err + out
