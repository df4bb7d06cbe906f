"""AL309 output-path-unused."""

from __future__ import annotations

import pytest

from airlint.findings import Finding, Severity
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import codes_and_lines, line_of, lint


def _al309(data: bytes) -> list[Finding]:
    return [f for f in lint_bytes(data, "variant.xml").findings if f.code == "AL309"]


def _variant(name: str, old: bytes, new: bytes) -> bytes:
    data = (FIXTURES / name).read_bytes()
    assert data.count(old) == 1
    return data.replace(old, new)


@pytest.mark.parametrize(
    ("name", "anchor", "severity"),
    [
        ("AL309_mixer_feeds_nothing_fail.xml", "motor_mixing_run", Severity.INFO),
        ("AL309_mixer_only_simulated_fail.xml", "motor_mixing_run", Severity.WARNING),
        ("AL309_indi_feeds_nothing_fail.xml", "MOTOR_FRONT_LEFT", Severity.ERROR),
        ("AL309_simulator_fed_nothing_fail.xml", '<target name="nps"', Severity.WARNING),
    ],
)
def test_each_path_that_feeds_nothing_is_one_finding(
    name: str, anchor: str, severity: Severity
) -> None:
    found = lint(name)
    assert codes_and_lines(found) == [("AL309", line_of(name, anchor))]
    assert found[0].severity == severity


@pytest.mark.parametrize("name", ["AL309_indi_quad_pass.xml", "AL309_indi_simple_era_pass.xml"])
def test_paths_that_feed_what_reads_them_pass(name: str) -> None:
    assert lint(name) == []


def test_a_mixer_the_simulator_does_not_read_either_is_harmless() -> None:
    data = _variant(
        "AL309_mixer_only_simulated_fail.xml",
        b'<define name="ACTUATOR_NAMES"',
        b'<define name="NO_MOTOR_MIXING" value="TRUE"/><define name="ACTUATOR_NAMES"',
    )
    (found,) = _al309(data)
    assert found.severity == Severity.INFO
    assert "driven by INDI's outputs, actuators_pprz" in found.message
    assert "the mixer runs for nothing" in found.message


def test_the_mixer_that_runs_for_nothing_is_not_also_unused_indices() -> None:
    """One cause: no index of the mixer is read, so AL308 (some indices unread) stays silent."""
    codes = [f.code for f in lint("AL309_mixer_only_simulated_fail.xml")]
    assert codes == ["AL309"]


def test_full_indi_beside_another_stabilization_is_not_judged() -> None:
    """Another target's stabilization (indi_simple goes through the mixer): the file cannot
    tell which one flies."""
    data = _variant(
        "AL309_indi_feeds_nothing_fail.xml",
        b'<module name="motor_mixing"/>',
        b'<module name="motor_mixing"/>\n    <target name="nps" board="pc">'
        b'<module name="stabilization" type="indi_simple"/></target>',
    )
    assert _al309(data) == []


def test_full_indi_with_sets_that_read_it_passes() -> None:
    data = (FIXTURES / "AL309_indi_feeds_nothing_fail.xml").read_bytes()
    for k, macro in enumerate((b"FRONT_LEFT", b"FRONT_RIGHT", b"BACK_RIGHT", b"BACK_LEFT")):
        data = data.replace(
            b"motor_mixing.commands[MOTOR_" + macro + b"]", b"actuators_pprz[%d]" % k
        )
    (left,) = _al309(data)  # the call is left: the mixer runs for nothing
    assert left.severity == Severity.INFO
    without_call = data.replace(
        b'<call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>', b""
    )
    assert _al309(without_call) == []


def test_the_simulator_without_the_mixer_module_does_not_link() -> None:
    data = _variant(
        "AL309_simulator_fed_nothing_fail.xml", b'    <module name="motor_mixing"/>\n', b""
    )
    (found,) = _al309(data)
    assert "the motor_mixing module is not loaded either, so the simulator does not link" in (
        found.message
    )


@pytest.mark.parametrize(
    "define",
    [
        b'<define name="NO_MOTOR_MIXING" value="TRUE"/>',
        b'<define name="NO_MOTOR_MIXING" value="FALSE"/>',  # #ifdef and #if disagree: not judged
    ],
)
def test_the_simulator_fed_actuators_pprz_or_an_unclear_switch_is_not_reported(
    define: bytes,
) -> None:
    data = _variant(
        "AL309_simulator_fed_nothing_fail.xml",
        b'<define name="ACTUATOR_NAMES"',
        define + b'<define name="ACTUATOR_NAMES"',
    )
    assert _al309(data) == []


def test_an_include_that_is_not_read_may_set_the_switch() -> None:
    data = _variant(
        "AL309_simulator_fed_nothing_fail.xml",
        b"  <servos",
        b'  <include href="conf/airframes/missing/nps_common.xml"/>\n  <servos',
    )
    assert _al309(data) == []


def test_a_call_that_hands_the_mixer_s_commands_to_a_module_reads_them() -> None:
    data = _variant(
        "AL309_mixer_feeds_nothing_fail.xml",
        b'    <set servo="DIHEDRAL"',
        b'    <call fun="my_driver_send(motor_mixing.commands)"/>\n    <set servo="DIHEDRAL"',
    )
    assert _al309(data) == []


def test_servos_on_the_mixer_under_full_indi_are_one_finding_with_or_without_the_call() -> None:
    """Calling the mixer would not mend sets that read it under full INDI: AL301 leaves the
    missing call to AL309."""
    data = _variant(
        "AL309_indi_feeds_nothing_fail.xml",
        b'    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>\n',
        b"",
    )
    found = [f for f in lint_bytes(data, "variant.xml").findings if f.code in ("AL301", "AL309")]
    assert [(f.code, f.severity) for f in found] == [("AL309", Severity.ERROR)]
