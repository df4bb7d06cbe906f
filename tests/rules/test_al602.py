"""AL602 other-normalization: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.conftest import FIXTURES, run_cli
from tests.test_rules import findings_of

CODE = "AL602"


def test_failing_fixture() -> None:
    found = findings_of("AL602_other_normalization_fail.xml", CODE)
    assert found and "follows the wiki normalization, not paparazzi" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL602_other_normalization_pass.xml", CODE) == []


def test_a_weighted_coaxial_table_is_renormalized_with_its_factors(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # the sidecar's lower rotors give 0.8 of the thrust: the wiki table is `airlint mix`'s
    for suffix in (".xml", ".geometry.toml"):
        shutil.copy(FIXTURES / f"AL204_coaxial_weighted_pass{suffix}", tmp_path / f"x8{suffix}")
    airframe = tmp_path / "x8.xml"
    run_cli(capsys, "fix", "--unsafe-fixes", "--normalization", "wiki", str(airframe))
    status, mixed, _ = run_cli(
        capsys, "mix", str(tmp_path / "x8.geometry.toml"), "--normalization", "wiki"
    )
    assert status == 0

    def arrays(text: str) -> list[str]:
        return [line.split()[-1] for line in text.splitlines() if "_COEF" in line]

    assert arrays(airframe.read_text()) == arrays(mixed)
    assert 'YAW_COEF"    value="{ -256,  256, -256,  256,  205, -205,  205, -205 }' in mixed
    status, out, _ = run_cli(capsys, "check", "--no-cache", "--format", "concise", str(airframe))
    assert (status, out) == (0, "")
