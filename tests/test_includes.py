"""Include resolution: the Paparazzi root, $AC_ID, escapes through .. and symlinks, cycles."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from airlint.model.includes import find_home, resolve
from airlint.rules.base import Context, LintOptions
from airlint.rules.file import gate
from airlint.source.scanner import scan
from tests.conftest import run_cli


def airframe_with(href: str) -> bytes:
    return f'<airframe name="a">\n  <include href="{href}"/>\n</airframe>\n'.encode()


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """A Paparazzi root with conf/airframes, one airframe folder and one included file."""
    root = tmp_path / "paparazzi"
    (root / "conf" / "airframes" / "lab").mkdir(parents=True)
    (root / "conf" / "modules").mkdir()  # a whole tree: a missing include stops the build
    (root / "sw").mkdir()
    (root / "conf" / "mag").mkdir()
    (root / "conf" / "mag" / "site.xml").write_bytes(
        b'<airframe><include href="conf/mag/deeper.xml"/></airframe>'
    )
    (root / "conf" / "mag" / "deeper.xml").write_bytes(
        b'<airframe><servos><servo name="M1" no="0" min="0" neutral="1" max="2"/></servos></airframe>'
    )
    (tmp_path / "secret.xml").write_bytes(b"<airframe/>")
    return root


def included_codes(tree: Path, href: str, **options: str) -> tuple[list[tuple[str, str]], Context]:
    path = tree / "conf" / "airframes" / "lab" / "quad.xml"
    path.write_bytes(airframe_with(href))
    context = Context(str(path), scan(path.read_bytes()), LintOptions(**options))  # type: ignore[arg-type]
    gate.check(context)
    return [(f.code, f.message) for f in context.findings], context


def test_home_is_found_by_walking_up(tree: Path) -> None:
    airframe = tree / "conf" / "airframes" / "lab" / "quad.xml"
    assert find_home(str(airframe), None) == str(tree.resolve())


def test_home_from_environment_and_option(
    tree: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    elsewhere = tmp_path / "elsewhere.xml"
    assert find_home(str(elsewhere), None) is None
    monkeypatch.setenv("PAPARAZZI_HOME", str(tree))
    assert find_home(str(elsewhere), None) == str(tree.resolve())
    assert find_home(str(elsewhere), str(tmp_path)) == str(tmp_path.resolve())


def test_nested_includes_are_followed(tree: Path) -> None:
    findings, context = included_codes(tree, "conf/mag/site.xml")
    assert findings == []
    assert [servo.name for a in context.included for servo in a.servos] == ["M1"]


def test_missing_and_ac_id(tree: Path) -> None:
    assert [c for c, _ in included_codes(tree, "conf/mag/none.xml")[0]] == ["AL003"]
    assert [c for c, _ in included_codes(tree, "conf/mag/$AC_ID.xml")[0]] == ["AL005"]


def test_dot_dot_escape_is_refused(tree: Path) -> None:
    findings, context = included_codes(tree, "../secret.xml")
    assert [c for c, _ in findings] == ["AL004"] and context.included == []


def test_symlink_escape_is_refused(tree: Path, tmp_path: Path) -> None:
    os.symlink(tmp_path / "secret.xml", tree / "conf" / "mag" / "link.xml")
    findings, context = included_codes(tree, "conf/mag/link.xml")
    assert [c for c, _ in findings] == ["AL004"] and context.included == []


def test_cycle_is_reported_once_and_not_followed(tree: Path) -> None:
    (tree / "conf" / "mag" / "deeper.xml").write_bytes(
        b'<airframe><include href="conf/mag/site.xml"/></airframe>'
    )
    findings, _ = included_codes(tree, "conf/mag/site.xml")
    assert [c for c, _ in findings] == ["AL004"]
    assert "cycle" in findings[0][1] and "site.xml -> deeper.xml" in findings[0][1]


def test_resolve_refuses_paths_outside(tree: Path) -> None:
    assert resolve("/etc/passwd", str(tree)).kind == "escapes"
    assert resolve("conf/../../x.xml", str(tree)).kind == "escapes"
    assert resolve("conf/mag/site.xml", str(tree)).kind == "ok"


def test_paparazzi_home_option_beats_the_tree(
    tree: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--paparazzi-home`` resolves includes against another tree than the one around the file."""

    other = tmp_path / "other"
    (other / "conf" / "mag").mkdir(parents=True)
    (other / "conf" / "modules").mkdir()
    (other / "sw").mkdir()
    (other / "conf" / "mag" / "only_here.xml").write_bytes(b"<airframe/>")
    path = tree / "conf" / "airframes" / "lab" / "quad.xml"
    path.write_bytes(airframe_with("conf/mag/only_here.xml"))
    status, out, _ = run_cli(capsys, "check", "--isolated", "--format", "concise", str(path))
    assert "AL003 [error]" in out and status == 1
    status, out, _ = run_cli(
        capsys,
        "check",
        "--isolated",
        "--format",
        "concise",
        "--paparazzi-home",
        str(other),
        str(path),
    )
    assert "AL003" not in out and status == 0


def test_a_partial_tree_reports_no_missing_include_and_says_so_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A copy of conf/airframes alone: its includes may well exist in Paparazzi."""

    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    folder = tmp_path / "copy" / "conf" / "airframes"
    folder.mkdir(parents=True)
    for name in ("a.xml", "b.xml"):
        (folder / name).write_bytes(airframe_with("conf/simulator/gazebo/airframes/bebop.xml"))
    status, out, err = run_cli(capsys, "check", "--isolated", "--format", "concise", str(folder))
    assert out == "" and status == 0
    notes = [line for line in err.splitlines() if line.startswith("airlint: note:")]
    assert len(notes) == 1
    root = os.path.join(str((tmp_path / "copy").resolve()), "")
    assert f"resolved against {root} (found as the nearest folder" in notes[0]
    assert "partial Paparazzi tree" in notes[0] and "--paparazzi-home" in notes[0]


def test_no_note_without_includes_or_in_a_whole_tree(
    tree: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:

    path = tree / "conf" / "airframes" / "lab" / "quad.xml"
    path.write_bytes(airframe_with("conf/mag/site.xml"))
    _, _, err = run_cli(capsys, "check", "--isolated", str(path))
    assert "note" not in err
    plain = tmp_path / "copy" / "conf" / "airframes"
    plain.mkdir(parents=True)
    (plain / "a.xml").write_bytes(b'<airframe name="a"/>\n')
    _, _, err = run_cli(capsys, "check", "--isolated", str(plain))
    assert "note" not in err
