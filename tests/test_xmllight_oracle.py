"""AL002 agrees with Paparazzi's own parser, xml-light 2.4, on what it rejects.

The oracle is built from ``tests/xmllight_verdict.ml`` when the Debian packages
``libxml-light-ocaml-dev ocaml-nox ocaml-findlib`` are installed (``.ci/run`` installs them
where it can); otherwise these tests are skipped. The verdicts recorded in
``test_recorded_verdicts`` are checked without it.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from airlint.rules.base import LintOptions
from airlint.rules.engine import lint_bytes
from tests.conftest import CORPUS, ROOT

PROBES: list[tuple[bytes, bool]] = [
    # (file, whether xml-light 2.4 accepts it), as the oracle answered
    (b"<airframe><b/>/></airframe>", False),
    (b"<airframe><b/>/</airframe>", True),
    (b"<airframe>x > y</airframe>", False),
    (b"<airframe>x / y</airframe>", True),
    (b"<airframe>&amp; &foo;</airframe>", True),
    (b"<airframe>a & b</airframe>", False),
    (b"junk<airframe/>", False),
    (b"<airframe/>junk", False),
    (b'<?xml version="1.0"?>\n<!-- c -- d -->\n<airframe/>', True),
    (b"<airframe><!-- x <!-- y --> z --></airframe>", False),
    (b'<airframe b="1"c="2"/>', True),
    (b"<airframe b='1'/>", True),
    (b"<airframe b=1/>", False),
    (b"<airframe></AIRFRAME>", False),
    (b"<airframe><![CDATA[x<y]]></airframe>", True),
    (b'<airframe b="x\ny"/>', True),
    (b'<airframe><set value="$r < 0 && 1"/></airframe>', True),
    (b'<airframe><define name="A" value="\\"x\\""/></airframe>', True),
    (b'<airframe><define name="A" value="1" value="2"/></airframe>', True),
    (b"<airframe><a/ ></airframe>", False),
    (b"<firmware/></airframe>", False),
    (b"\xef\xbb\xbf<airframe/>", True),
]


def airlint_accepts(data: bytes) -> bool:
    """Whether AL002 has nothing to say; files that are XML but not airframes are not its
    concern here (xml-light reads them)."""
    report = lint_bytes(data, "probe.xml", LintOptions(named=False))
    return not [f for f in report.findings if f.code == "AL002"]


@pytest.mark.parametrize(("data", "accepted"), PROBES)
def test_recorded_verdicts(data: bytes, accepted: bool) -> None:
    assert airlint_accepts(data) == accepted


@pytest.fixture(scope="module")
def oracle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    if shutil.which("ocamlfind") is None:
        pytest.skip("xml-light is not installed (apt-get install libxml-light-ocaml-dev ...)")
    folder = tmp_path_factory.mktemp("xmllight")
    source = folder / "verdict.ml"
    shutil.copy(ROOT / "tests" / "xmllight_verdict.ml", source)
    built = subprocess.run(
        [
            "ocamlfind",
            "ocamlopt",
            "-package",
            "xml-light",
            "-linkpkg",
            "verdict.ml",
            "-o",
            "verdict",
        ],
        cwd=folder,
        capture_output=True,
        check=False,
    )
    if built.returncode != 0:
        pytest.skip(f"xml-light could not be built against: {built.stderr.decode()[:200]}")
    return folder / "verdict"


def verdicts(oracle: Path, paths: list[Path]) -> list[bool]:
    result = subprocess.run([str(oracle), *map(str, paths)], capture_output=True, check=True)
    lines = result.stdout.decode("utf-8", "replace").splitlines()
    assert len(lines) == len(paths)
    return [line == "OK" for line in lines]


def test_the_recorded_verdicts_are_the_oracle_s(oracle: Path, tmp_path: Path) -> None:
    paths = []
    for index, (data, _) in enumerate(PROBES):
        path = tmp_path / f"probe{index}.xml"
        path.write_bytes(data)
        paths.append(path)
    assert verdicts(oracle, paths) == [accepted for _, accepted in PROBES]


def test_al002_rejects_exactly_what_xml_light_rejects_on_the_corpus(oracle: Path) -> None:
    if not CORPUS.is_dir():
        pytest.skip("the shared Paparazzi corpus is not present")
    paths = sorted(path for path in CORPUS.rglob("*.xml") if path.is_file())
    assert len(paths) > 900
    disagree = [
        (str(path.relative_to(CORPUS)), accepted)
        for path, accepted in zip(paths, verdicts(oracle, paths))
        if airlint_accepts(path.read_bytes()) != accepted
    ]
    assert disagree == []
