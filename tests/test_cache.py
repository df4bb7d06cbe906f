"""The result cache: warm runs report exactly what cold ones do, and nothing stale is reused."""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import airlint
from airlint.cli import main
from airlint.rules.base import LintOptions
from airlint.rules.geometry import al202_thrust_coupling
from airlint.rules.linting import FileReport
from airlint.run import runner
from airlint.run.cache import code_modules
from tests.conftest import FIXTURES, run_cli


@pytest.fixture
def counted(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The paths actually linted (cache misses) during a test."""
    linted: list[str] = []
    real = runner.lint_data

    def counting(data: bytes, path: str, options: LintOptions) -> FileReport:
        linted.append(Path(path).name)
        return real(data, path, options)

    monkeypatch.setattr(runner, "lint_data", counting)
    return linted


@pytest.fixture
def tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    for name in (
        "AL202_thrust_coupling_fail.xml",
        "AL101_coef_count_pass.xml",
        "eco_suppressed.xml",
    ):
        shutil.copy(FIXTURES / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def check(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    status, out, err = run_cli(capsys, "check", "--isolated", "--format", "json", "-j", "1", *argv)
    assert status in (0, 1), err
    return out


def test_a_warm_run_reports_the_same_without_linting(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str], private_cache: Path
) -> None:
    cold = check(capsys, ".")
    assert sorted(counted) == sorted(p.name for p in tree.glob("*.xml"))
    counted.clear()
    warm = check(capsys, ".")
    assert warm == cold and counted == []
    assert (private_cache / "CACHEDIR.TAG").is_file()


def test_changed_bytes_options_or_geometry_are_linted_again(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    check(capsys, ".")
    target = tree / "AL101_coef_count_pass.xml"
    target.write_bytes(target.read_bytes().replace(b'value="4"', b'value="6"'))
    counted.clear()
    assert "AL101" in check(capsys, ".") and counted == ["AL101_coef_count_pass.xml"]
    counted.clear()
    check(capsys, "--select", "AL2", ".")
    assert len(counted) == 3
    counted.clear()
    check(capsys, "--geometry", "QUAD_X", "AL202_thrust_coupling_fail.xml")
    assert counted == ["AL202_thrust_coupling_fail.xml"]


def test_no_cache_reads_and_writes_nothing(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str], private_cache: Path
) -> None:
    check(capsys, "--no-cache", ".")
    check(capsys, "--no-cache", ".")
    assert len(counted) == 6 and not any(private_cache.iterdir())


INCLUDING = b"""<airframe name="quad">
  <include href="conf/mag/site.xml"/>
  <include href="conf/mag/other.xml"/>
  <servos><servo name="M1" no="0" min="0" neutral="1" max="2"/></servos>
  <section name="SIMULATOR" prefix="NPS_">
    <define name="ACTUATOR_NAMES" value="m1"/>
  </section>
</airframe>
"""
SITE = b'<airframe><include href="conf/mag/deeper.xml"/></airframe>\n'
DEEPER = (
    b'<airframe><section name="SIMULATOR" prefix="NPS_">'
    b'<define name="ACTUATOR_NAMES" value="m1"/></section></airframe>\n'
)


def _write_tree(root: Path) -> Path:
    (root / "conf" / "airframes" / "lab").mkdir(parents=True)
    (root / "conf" / "mag").mkdir()
    (root / "conf" / "modules").mkdir()  # a whole tree: a missing include is reported
    (root / "sw").mkdir()
    (root / "conf" / "mag" / "site.xml").write_bytes(SITE)
    (root / "conf" / "mag" / "deeper.xml").write_bytes(DEEPER)
    airframe = root / "conf" / "airframes" / "lab" / "quad.xml"
    airframe.write_bytes(INCLUDING)
    return airframe


def _put(path: Path, data: bytes | None) -> None:
    """Make ``path`` a file holding ``data``, or nothing (None), whatever it was."""
    if path.is_dir() and not path.is_symlink():
        path.rmdir()
    path.unlink(missing_ok=True)
    if data is not None:
        path.write_bytes(data)


def _change(root: Path, step: str) -> None:
    """One change to what the airframe's includes see, none to the airframe's own bytes."""
    mag = root / "conf" / "mag"
    if step == "edit-deeper":
        _put(
            mag / "deeper.xml",
            DEEPER.replace(b"</airframe>", b'<include href="conf/mag/gone.xml"/></airframe>'),
        )
    elif step == "remove-deeper":
        _put(mag / "deeper.xml", None)
    elif step == "restore-deeper":
        _put(mag / "deeper.xml", DEEPER)
    elif step == "add-other":
        _put(mag / "other.xml", b"<airframe/>\n")
    elif step == "other-to-symlink-out":
        _put(mag / "other.xml", None)
        (mag / "other.xml").symlink_to(root.parent / "outside.xml")
    elif step == "site-to-nested-self":
        _put(mag / "site.xml", b'<airframe><include href="conf/mag/site.xml"/></airframe>\n')
    elif step == "restore-site":
        _put(mag / "site.xml", SITE)
    elif step == "whole-tree":
        (root / "conf" / "modules").mkdir(exist_ok=True)
        (root / "sw").mkdir(exist_ok=True)
    elif step == "partial-tree":
        shutil.rmtree(root / "sw", ignore_errors=True)
    elif step == "deeper-to-folder":
        _put(mag / "deeper.xml", None)
        (mag / "deeper.xml").mkdir()


STEPS = [
    "edit-deeper", "remove-deeper", "restore-deeper", "add-other", "other-to-symlink-out",
    "site-to-nested-self", "restore-site", "whole-tree", "partial-tree", "deeper-to-folder",
]  # fmt: skip


@settings(max_examples=15, deadline=None)
@given(st.lists(st.sampled_from(STEPS), min_size=1, max_size=5))
def test_an_airframe_with_includes_is_linted_again_when_they_change(steps: list[str]) -> None:
    """After any change to what the includes see (an edit, a removal, a symlink out, a cycle,
    a folder instead of a file, the tree becoming whole or partial), the warm run reports what
    a cold run does, and it reuses the entry while nothing changed."""
    with tempfile.TemporaryDirectory() as folder:
        base = Path(folder)
        (base / "outside.xml").write_bytes(b"<airframe/>\n")
        saved = os.environ.get("AIRLINT_CACHE_DIR")
        os.environ["AIRLINT_CACHE_DIR"] = str(base / "cache")
        airframe = _write_tree(base / "paparazzi")
        argv = ["check", "--isolated", "--format", "json", "-j", "1", str(airframe)]
        linted: list[str] = []
        real = runner.lint_data

        def counting(data: bytes, path: str, options: LintOptions) -> FileReport:
            linted.append(path)
            return real(data, path, options)

        runner.lint_data = counting
        try:
            for step in ["none", *steps]:
                _change(base / "paparazzi", step)
                cold = _output([*argv, "--no-cache"])
                linted.clear()
                assert _output(argv) == cold, step
                linted.clear()
                assert _output(argv) == cold and linted == [], step  # the entry is reused
        finally:
            runner.lint_data = real
            if saved is None:
                del os.environ["AIRLINT_CACHE_DIR"]
            else:
                os.environ["AIRLINT_CACHE_DIR"] = saved


def _output(argv: list[str]) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        main(argv)
    return out.getvalue()


def test_a_damaged_entry_is_ignored(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str], private_cache: Path
) -> None:
    cold = check(capsys, ".")
    for entry in private_cache.rglob("*.json"):
        entry.write_text("{not json")
    counted.clear()
    assert check(capsys, ".") == cold and len(counted) == 3


def test_the_code_fingerprint_covers_every_module_of_airlint() -> None:
    """A rule changed in a checkout (an editable install) invalidates its cached findings."""
    package, modules = code_modules()
    assert package == Path(airlint.__file__).resolve().parent
    assert Path(al202_thrust_coupling.__file__).resolve() in modules
    assert Path(airlint.__file__).resolve() in modules
