"""AL006 dtd-rejects: proved against the DTD the DOCTYPE names, as xml-light's prover does."""

from __future__ import annotations

from pathlib import Path

from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL006"


def test_failing_fixtures_name_the_element_the_attribute_and_the_dtd_line() -> None:
    found = findings_of("AL006_dtd_rejects_v6_fail.xml", CODE)
    messages = [finding.message for finding in found]
    assert "<subsystem> is not allowed in <firmware>" in messages[0]
    assert "dtd/v6/airframe.dtd line 22: <!ELEMENT firmware" in messages[0]
    assert "xml-light: Unexpected tag : 'SUBSYSTEM'" in messages[0]
    assert "no attribute 'unti'" in messages[1] and "line 41: <!ATTLIST define" in messages[1]
    old = [finding.message for finding in findings_of("AL006_dtd_rejects_old_fail.xml", CODE)]
    assert "<description> is not allowed" in old[0]
    assert "lacks the attribute 'board'" in old[1] and "Required attribute" in old[1]


def test_passing_fixtures() -> None:
    assert findings_of("AL006_dtd_rejects_v6_pass.xml", CODE) == []
    assert findings_of("AL006_dtd_rejects_old_pass.xml", CODE) == []


def _lint(tmp_path: Path, dtd: str, body: str) -> list[str]:
    (tmp_path / "a.dtd").write_text(dtd)
    path = tmp_path / "x.xml"
    data = f'<!DOCTYPE airframe SYSTEM "a.dtd">\n{body}\n'.encode()
    path.write_bytes(data)
    report = lint_bytes(data, str(path), LintOptions())
    return [f.message for f in report.findings if f.code == CODE]


def test_greedy_matching_rejects_what_libxml2_accepts(tmp_path: Path) -> None:
    dtd = "<!ELEMENT airframe (x?, x)>\n<!ELEMENT x EMPTY>\n"
    found = _lint(tmp_path, dtd, "<airframe><x/></airframe>")
    assert len(found) == 1 and "Child expected : 'x'" in found[0]
    assert _lint(tmp_path, dtd, "<airframe><x/><x/></airframe>") == []


def test_names_are_compared_without_regard_to_case(tmp_path: Path) -> None:
    dtd = "<!ELEMENT airframe (x)*>\n<!ELEMENT x EMPTY>\n<!ATTLIST x name CDATA #REQUIRED>\n"
    assert _lint(tmp_path, dtd, '<airframe><X NAME="a"/></airframe>') == []


def test_text_and_attributes(tmp_path: Path) -> None:
    dtd = (
        "<!ELEMENT airframe (x|d)*>\n<!ELEMENT x EMPTY>\n<!ELEMENT d (#PCDATA)>\n"
        '<!ATTLIST x kind (a|b) "a" fixed CDATA #FIXED "1">\n'
    )
    assert _lint(tmp_path, dtd, "<airframe>\n  <d>text</d><d/>\n</airframe>") == []
    assert "text is not allowed in <airframe>" in _lint(tmp_path, dtd, "<airframe>t</airframe>")[0]
    found = _lint(tmp_path, dtd, '<airframe><x kind="c" fixed="2"/></airframe>')
    assert len(found) == 2 and all("Invalid attribute value" in m for m in found)


def test_a_dtd_xml_light_cannot_read_is_one_finding(tmp_path: Path) -> None:
    dtd = '<!ELEMENT airframe EMPTY>\n<!ENTITY % e "x">\n'
    found = _lint(tmp_path, dtd, "<airframe/>")
    assert len(found) == 1 and "no <!ENTITY>" in found[0]
    assert found[0].endswith("xml-light: DTD parse error: Invalid DTD tag line 2 character 2")
    dtd = "<!ELEMENT airframe (x)>\n"
    found = _lint(tmp_path, dtd, "<airframe/>")
    assert len(found) == 1 and "'X' referenced by 'AIRFRAME' is not declared" in found[0]


def test_the_doctype_root_must_be_the_root(tmp_path: Path) -> None:
    dtd = "<!ELEMENT airframe EMPTY>\n<!ELEMENT other EMPTY>\n"
    found = _lint(tmp_path, dtd, "<other/>")
    assert found == []  # not an airframe: AL002 speaks, the file is not linted further
    assert "No more children" in _lint(tmp_path, dtd, "<airframe><other/></airframe>")[0]


def test_an_internal_subset_is_proved_as_xml_light_proves_it() -> None:
    data = (
        b"<!DOCTYPE airframe [\n<!ELEMENT airframe (servos)*>\n"
        b"<!ATTLIST airframe name CDATA #IMPLIED>\n<!ELEMENT servos EMPTY>\n]>\n"
        b'<airframe name="a">\n  <servos/>\n  <firmware name="f"/>\n</airframe>\n'
    )
    found = [f for f in lint_bytes(data, "a.xml").findings if f.code == "AL006"]
    assert [(f.line, f.message.rsplit("; xml-light: ", 1)[-1]) for f in found] == [
        (8, "Unexpected tag : 'FIRMWARE'")  # as xml-light's prover says (the oracle agrees)
    ]
    assert "the DOCTYPE's internal subset line 2: <!ELEMENT airframe (servos)*>" in found[0].message


def test_an_internal_subset_xml_light_cannot_read_is_al002_alone() -> None:
    data = b'<!DOCTYPE airframe [\n<!ENTITY x "y">\n]>\n<airframe name="a"/>\n'
    codes = [f.code for f in lint_bytes(data, "a.xml").findings]
    assert "AL002" in codes and "AL006" not in codes


def test_the_build_stops_at_the_dtd_before_a_later_syntax_error(tmp_path: Path) -> None:
    """xml-light reads the DTD as soon as it has read the DOCTYPE: an unusable DTD (or a
    missing one, AL007) comes before the file's own syntax error, which AL002 reports after
    it; a usable DTD proves nothing in a file xml-light cannot read."""
    broken = '<airframe name="a">\n  <section>\n</airframe>'
    found = _lint(tmp_path, '<?xml version="1.0"?>\n<!ELEMENT airframe ANY>\n', broken)
    assert len(found) == 1 and "DTD parse error: DTD item expected line 1" in found[0]
    data = (tmp_path / "x.xml").read_bytes()
    codes = [f.code for f in lint_bytes(data, str(tmp_path / "x.xml"), LintOptions()).findings]
    assert codes[:2] == ["AL006", "AL002"]
    assert _lint(tmp_path, "<!ELEMENT airframe EMPTY>\n", broken) == []
    tree = tmp_path / "pprz"
    (tree / "conf" / "modules").mkdir(parents=True)
    (tree / "sw").mkdir()
    path = tree / "conf" / "airframes" / "x.xml"
    path.parent.mkdir()
    data = f'<!DOCTYPE airframe SYSTEM "none.dtd">\n{broken}\n'.encode()
    codes = [f.code for f in lint_bytes(data, str(path), LintOptions()).findings]
    assert codes[:2] == ["AL007", "AL002"]


def test_the_rejection_xml_light_reports_is_marked_when_it_is_not_first_in_the_file(
    tmp_path: Path,
) -> None:
    """xml-light checks the attributes a tag has before those it lacks: the undeclared one
    is what the build reports, though the missing one is found at the tag's name, before it."""
    dtd = "<!ELEMENT airframe (x)*>\n<!ELEMENT x EMPTY>\n<!ATTLIST x name CDATA #REQUIRED>\n"
    found = _lint(tmp_path, dtd, '<airframe><x nam="a"/></airframe>')
    assert [m.rsplit("; xml-light: ", 1)[1] for m in found] == [
        "Required attribute not found : 'NAME'",
        "Unexpected attribute : 'NAM'",
    ]
    assert "where the build stops first" in found[1] and "stops first" not in found[0]
    assert not any("stops first" in m for m in _lint(tmp_path, dtd, "<airframe><y/></airframe>"))
