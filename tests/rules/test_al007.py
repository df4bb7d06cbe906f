"""AL007 doctype-not-found: only in a whole Paparazzi tree; elsewhere the run says it once."""

from __future__ import annotations

from pathlib import Path

from airlint.rules.base import LintOptions
from airlint.rules.file.facts import DTD_UNCHECKED
from airlint.rules.linting import lint_bytes
from airlint.run.cache import Cache
from tests.test_rules import findings_of

CODE = "AL007"
DATA = b'<!DOCTYPE airframe SYSTEM "../airframe.dtd">\n<airframe name="a"/>\n'


def test_failing_fixture() -> None:
    found = findings_of("AL007_doctype_not_found_fail.xml", CODE)
    assert len(found) == 1 and "File not found" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL007_doctype_not_found_pass.xml", CODE) == []


def test_a_partial_tree_gives_no_finding_but_a_note(tmp_path: Path) -> None:
    folder = tmp_path / "conf" / "airframes" / "mine" / "old"
    folder.mkdir(parents=True)
    path = folder / "a.xml"
    path.write_bytes(DATA)
    report = lint_bytes(DATA, str(path), LintOptions())
    assert [f for f in report.findings if f.code in ("AL006", "AL007")] == []
    assert report.notes == {DTD_UNCHECKED}
    (tmp_path / "conf" / "modules").mkdir()
    (tmp_path / "sw").mkdir()
    report = lint_bytes(DATA, str(path), LintOptions())
    assert [f.code for f in report.findings if f.code == CODE] == [CODE]
    assert DTD_UNCHECKED not in report.notes


def test_the_note_survives_the_result_cache(tmp_path: Path) -> None:
    folder = tmp_path / "conf" / "airframes" / "mine" / "old"
    folder.mkdir(parents=True)
    path = folder / "a.xml"
    path.write_bytes(DATA)
    options = LintOptions()
    cache = Cache(tmp_path / "cache")
    key = cache.key(DATA, str(path), options)
    assert key is not None
    cache.put(key, lint_bytes(DATA, str(path), options))
    cached = cache.get(key, DATA, str(path))
    assert cached is not None and cached.notes == {DTD_UNCHECKED}


def test_the_cache_key_follows_the_dtd(tmp_path: Path) -> None:
    """A DTD that appears, changes or goes away changes what AL006/AL007 say: a new key."""

    folder = tmp_path / "conf" / "airframes" / "mine"
    folder.mkdir(parents=True)
    path = folder / "a.xml"
    path.write_bytes(DATA)
    cache = Cache(tmp_path / "cache")
    keys = [cache.key(DATA, str(path), LintOptions())]
    dtd = tmp_path / "conf" / "airframes" / "airframe.dtd"
    dtd.write_text("<!ELEMENT airframe EMPTY>\n")
    keys.append(cache.key(DATA, str(path), LintOptions()))
    dtd.write_text("<!ELEMENT airframe EMPTY>\n<!ATTLIST airframe name CDATA #REQUIRED>\n")
    keys.append(cache.key(DATA, str(path), LintOptions()))
    dtd.unlink()
    keys.append(cache.key(DATA, str(path), LintOptions()))
    assert None not in keys and len(set(keys)) == 3 and keys[0] == keys[3]
