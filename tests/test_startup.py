"""What a one-file ``check`` loads: only the rule families the file can use, and none of the
standard library modules that only a configuration, a geometry file or type checking needs.

These assert which modules are imported, not how long anything takes.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import FIXTURES

PLAIN = FIXTURES / "AL001_xml_not_well_formed_pass.xml"
TABLE = FIXTURES / "AL101_coef_count_pass.xml"
NEVER = (
    "typing", "tomllib", "dataclasses", "inspect", "shutil", "json", "tempfile", "lxml", "pathlib"
)  # fmt: skip
"""Standard library modules a check of one airframe, with no configuration, does not import."""

SCRIPT = """
import sys
from airlint.cli import main
main(['check', '--no-cache', sys.argv[1]])
rules = {m.split('.')[2] for m in sys.modules
         if m.startswith('airlint.rules.') and m.count('.') == 3 and m.split('.')[3][:2] == 'al'}
print(sorted(rules))
print(sorted(m for m in sys.modules if m in sys.argv[2].split(',')))
"""


def _numpy_loads() -> list[str]:
    """The modules of NEVER that numpy imports itself (loaded to analyse a table)."""
    code = f"import sys, numpy; print(*sorted(m for m in {NEVER!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return out.stdout.split()


def _loaded(airframe: Path) -> tuple[str, str]:
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(airframe), ",".join(NEVER)],
        cwd=airframe.parent,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    return out[-2], out[-1]


@pytest.mark.parametrize(
    ("fixture", "families"),
    [
        (PLAIN, "['file', 'suppression', 'wiring']"),
        (TABLE, "['file', 'geometry', 'presets', 'structure', 'suppression', 'wiring']"),
    ],
)
def test_one_file_loads_only_what_it_uses(tmp_path: Path, fixture: Path, families: str) -> None:
    airframe = tmp_path / fixture.name  # run outside any project: no pyproject.toml to read
    airframe.write_bytes(fixture.read_bytes())
    allowed = _numpy_loads() if fixture == TABLE else []
    assert _loaded(airframe) == (families, str(allowed))


def test_a_paparazzi_dtd_is_read_without_lxml(tmp_path: Path) -> None:
    """In a Paparazzi tree the DOCTYPE's DTD is read and proved, in pure Python (lxml alone
    is some 20 ms): the plain grammar of Paparazzi's DTDs does not need libxml2."""
    airframes = tmp_path / "conf" / "airframes"
    airframes.mkdir(parents=True)
    (tmp_path / "conf" / "modules").mkdir()
    (tmp_path / "sw").mkdir()
    (airframes / "airframe.dtd").write_bytes(
        (FIXTURES / "dtd" / "v6" / "airframe.dtd").read_bytes()
    )
    text = (FIXTURES / "AL006_dtd_rejects_v6_pass.xml").read_text()
    airframe = airframes / "a.xml"
    airframe.write_text(text.replace("dtd/v6/airframe.dtd", "airframe.dtd"))
    _, unwanted = _loaded(airframe)
    assert unwanted == "[]"
    broken = airframes / "b.xml"  # and the DTD is really proved: an unknown element is found
    broken.write_text(text.replace("dtd/v6/airframe.dtd", "airframe.dtd").replace(
        "</airframe>", "<nowhere/></airframe>"))  # fmt: skip
    found = subprocess.run(
        [sys.executable, "-m", "airlint", "check", "--no-cache", str(broken)],
        cwd=tmp_path, capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert "AL006" in found.stdout


def test_a_configuration_is_still_read(tmp_path: Path) -> None:
    """The lazy TOML import is not a skipped configuration: an ignored code stays ignored."""
    airframe = tmp_path / "a.xml"
    airframe.write_bytes((FIXTURES / "AL101_coef_count_fail.xml").read_bytes())
    command = [sys.executable, "-m", "airlint", "check", "--no-cache", str(airframe)]
    found = subprocess.run(command, capture_output=True, text=True, check=False)
    assert "AL101" in found.stdout
    (tmp_path / "airlint.toml").write_text('ignore = ["AL101"]\n')
    quiet = subprocess.run(command, capture_output=True, text=True, check=False)
    assert "AL101" not in quiet.stdout
