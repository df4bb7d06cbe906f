"""What a one-file ``check`` loads: only the rule families the file can use.

These assert which rule modules are imported, not how long anything takes (``bench/`` times
start-up).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import FIXTURES

PLAIN = FIXTURES / "AL001_xml_not_well_formed_pass.xml"
TABLE = FIXTURES / "AL101_coef_count_pass.xml"
SCRIPT = """
import sys
from airlint.cli import main
main(['check', '--no-cache', sys.argv[1]])
rules = {m.split('.')[2] for m in sys.modules
         if m.startswith('airlint.rules.') and m.count('.') == 3 and m.split('.')[3][:2] == 'al'}
print(sorted(rules))
"""


def _loaded(airframe: Path) -> str:
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(airframe)],
        cwd=airframe.parent,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    return out[-1]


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
    assert _loaded(airframe) == families


def test_a_paparazzi_dtd_is_proved(tmp_path: Path) -> None:
    """In a Paparazzi tree the DOCTYPE's DTD is read and proved: an unknown element is found."""
    airframes = tmp_path / "conf" / "airframes"
    airframes.mkdir(parents=True)
    (tmp_path / "conf" / "modules").mkdir()
    (tmp_path / "sw").mkdir()
    (airframes / "airframe.dtd").write_bytes(
        (FIXTURES / "dtd" / "v6" / "airframe.dtd").read_bytes()
    )
    text = (FIXTURES / "AL006_dtd_rejects_v6_pass.xml").read_text()
    broken = airframes / "b.xml"
    broken.write_text(text.replace("dtd/v6/airframe.dtd", "airframe.dtd").replace(
        "</airframe>", "<nowhere/></airframe>"))  # fmt: skip
    found = subprocess.run(
        [sys.executable, "-m", "airlint", "check", "--no-cache", str(broken)],
        cwd=tmp_path, capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert "AL006" in found.stdout


def test_a_configuration_is_still_read(tmp_path: Path) -> None:
    """A configuration beside the airframe is read: an ignored code stays ignored."""
    airframe = tmp_path / "a.xml"
    airframe.write_bytes((FIXTURES / "AL101_coef_count_fail.xml").read_bytes())
    command = [sys.executable, "-m", "airlint", "check", "--no-cache", str(airframe)]
    found = subprocess.run(command, capture_output=True, text=True, check=False)
    assert "AL101" in found.stdout
    (tmp_path / "airlint.toml").write_text('ignore = ["AL101"]\n')
    quiet = subprocess.run(command, capture_output=True, text=True, check=False)
    assert "AL101" not in quiet.stdout


def test_the_version_loads_no_command() -> None:
    """``airlint -V`` prints one line: it builds no command's parser (the help lists them all)."""
    code = (
        "import sys\nfrom airlint.cli import main\n"
        "try:\n    main(['-V'])\nexcept SystemExit:\n    pass\n"
        "print(sorted(m for m in sys.modules if m.startswith('airlint.commands.')))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.splitlines()
    assert out[0].startswith("airlint ") and out[-1] == "[]"
