"""What the migration leaves to the user, said in its message: the firmware, the names, the
gains, and the modules that read the old names."""

from __future__ import annotations

import re
from pathlib import Path

from airlint.fixers.presets import equal_preset
from airlint.fixers.style import factor_text
from airlint.fixers.supervision.laws import mixer_loaded
from airlint.fixers.supervision.legacy import MIXER_ERA
from airlint.fixers.supervision.motors import motor_count
from airlint.fixers.supervision.state import UNREPORTED, Migration, number_text
from airlint.model.airframe import Airframe, Servo
from airlint.model.positions import from_signs, name_position

DRIVER_UNIT_DEFINES = ("MIN_MOTOR_STARTUP", "MAX_NEGATIVE_MOTOR_STEP", "MAX_POSITIVE_MOTOR_STEP")

V5_ACTUATORS = {
    "mkk": '<subsystem name="actuators" type="mkk"/>',
    "asctec_v2": '<subsystem name="actuators" type="asctec_v2"/>',
}

_C_NAMES_RE = re.compile(rb"\bSUPERVISION_[A-Z][A-Z0-9_]*|\bsupervision(?:\s*\.\s*\w+|_run\w*)")

_MODULE_NAME_RE = re.compile(r"[A-Za-z0-9_]+(?:/[A-Za-z0-9_]+)*")


def firmware_note(migration: Migration) -> None:
    """What v5 loads for the driver (actuators_mkk.makefile, actuators_asctec_v2.makefile)."""
    form = V5_ACTUATORS.get(migration.driver.name)
    if form is None or migration.driver.era == MIXER_ERA:
        return
    if not migration.driver.era.startswith("booz2"):  # the booz2 note names the form
        migration.done.append(f"the firmware keeps {form}, v5's form of the driver")
    if migration.driver.name == "mkk":
        mkk = migration.airframe.sections_with_prefix("ACTUATORS_MKK_")
        if not mkk or any(mkk[0].lookup(name) is None for name in ("NB", "ADDR")):
            migration.undone.append(
                "v5's actuators_mkk.makefile needs a section ACTUATORS_MKK_ with NB and ADDR "
                f"(the bus address of each servo no) {UNREPORTED}"
            )


def name_notes(migration: Migration, motors: list[Servo]) -> None:
    """Names the old build never compared with the table, and that check now compares."""
    columns = migration.table.columns()
    if columns is None:
        return
    roll, pitch = columns[0], columns[1]
    where = [from_signs(roll[i], pitch[i]) if i < len(roll) else None for i in range(len(motors))]
    wrong = []
    for index, servo in enumerate(motors):
        named, placed = name_position(servo.name), where[index]
        if named is not None and placed is not None and named.contradicts(placed):
            wrong.append(f"{servo.name} (motor {index}, {placed.label} by the table)")
    if wrong and migration.driver.name == "asctec_v2":
        migration.undone.append(
            "AscTec v2 sent supervision.commands[SERVO_<NAME>] to the board's slot of that "
            f"name, and these names contradict the table: {', '.join(wrong)}; each slot "
            "keeps its output, so the motors turn as before: check the table against the "
            "frame [AL304]"
        )
    elif wrong:
        migration.undone.append(
            "the old driver never read the servo names, and these contradict the table: "
            f"{', '.join(wrong)}; the wiring by channel is kept, rename the servos or fix "
            "the table [AL304]"
        )
    import html  # noqa: PLC0415 (its entity table costs 9 ms; only this step reads entities)

    names = None
    for section in migration.airframe.sections_with_prefix("NPS_"):
        define = section.lookup("ACTUATOR_NAMES")
        if define is not None and define.value:
            text = html.unescape(define.value).strip().strip("{}")
            names = [n.strip().strip('"').strip() for n in text.split(",")]
    if names is None:
        return
    clash = [
        f"{name} (output {index})"
        for index, name in enumerate(names[: len(motors)])
        if (pos := name_position(name)) is not None
        and where[index] is not None
        and pos.contradicts(where[index])  # type: ignore[arg-type]
    ]
    if len(names) != len(motors) or clash:
        detail = ", ".join(clash) if clash else f"{len(names)} names for {len(motors)} motors"
        migration.undone.append(
            f"NPS ACTUATOR_NAMES now follow the mixer's outputs and do not match: {detail} [AL501]"
        )


def notes(migration: Migration, wired: bool, loaded: bool) -> None:
    form = V5_ACTUATORS.get(migration.driver.name)
    driver_form = f", here {form} for the driver" if form else ""
    if migration.driver.era.startswith("booz2"):
        migration.undone.append(
            f"the build is a raw booz2 <makefile> ({migration.driver.evidence}, 2008-2010): "
            'rewrite it as <firmware name="rotorcraft"> with <subsystem> entries, which the '
            f"target needs{driver_form} {UNREPORTED}"
        )
    elif migration.driver.name == "pwm_supervision":
        migration.undone.append(
            'replace <subsystem name="actuators" type="pwm_supervision"/> by type="pwm" '
            f"{UNREPORTED}"
        )
    mixer = mixer_loaded(migration)
    if not loaded and not mixer:
        # AL301 looks at laws that read the mixer, in a <firmware> file with no includes
        airframe = migration.airframe
        seen = wired and airframe.firmware_elements and not airframe.includes
        code = "[AL301]" if seen else UNREPORTED
        unless = ", unless a file it includes loads it" if mixer is None else ""
        migration.undone.append(f'load the mixer: <subsystem name="motor_mixing"/>{unless} {code}')
    for law in migration.airframe.laws:
        fun = (law.fun or "").replace(" ", "")
        flag = migration.call.partition("(")[2].partition(",")[0]
        if law.kind == "call" and fun.startswith("supervision_run(") and flag not in fun:
            migration.undone.append(
                f"the call keeps its arguments ({law.fun}); the target's first one is "
                f"{flag} {UNREPORTED}"
            )
    for name in DRIVER_UNIT_DEFINES:
        define = migration.section.lookup(name)
        if define is not None:
            migration.undone.append(
                f"{name} {define.value} was kept, but its unit changes from driver units to "
                f"pprz [0, 9600] {UNREPORTED}"
            )
    if motor_count(migration.table) is None and not migration.table.explicit_arrays():
        migration.undone.append(
            "the section has no coefficient table: set TYPE or the table [AL102]"
        )
    preset = equal_preset(migration.table)
    if preset is not None:
        reverse = " with REVERSE" if preset[1] else ""
        migration.undone.append(
            f"the table equals the {preset[0]} preset{reverse}: TYPE says the same in one "
            "line [AL601]"
        )
    if wired and migration.driver.era != MIXER_ERA:
        migration.undone.append(gain_note(migration))
    migration.undone.append(module_note(migration))
    if not migration.modern:
        migration.undone.append(
            "for Paparazzi from 2017-02 on, the call's first argument is "
            f"autopilot_get_motors_on() and <subsystem> entries become <module> {UNREPORTED}"
        )


def gain_note(migration: Migration) -> str:
    """The per-axis factor the gains absorb (mixing-math §5): supervision wrote driver units,
    motor_mixing writes 0..9600 mapped onto neutral..max."""
    if migration.eras == ("2012",):
        return (
            "the loop gains stay x1 on every axis: the STOP_MOTOR define shows the "
            "supervision.c of 2012-03-22 on, which took the commands in +-9600 and scaled "
            "them onto MIN..MAX_MOTOR as the servo laws now do"
        )
    if migration.limits is None:
        return (
            "the loop gains change (supervision wrote driver units, motor_mixing writes "
            "0..9600 over the servo's neutral..max), by a factor the file cannot give "
            f"without MIN/MAX_MOTOR moved {UNREPORTED}"
        )
    low, high = migration.limits
    span = high - low
    prescale = 2 if migration.driver.name == "pwm_supervision" else 1
    axis = prescale * 9600 / span
    if migration.driver.name == "pwm_supervision":
        thrust = 9600 * ((high - low) // 200) / span
        how = (
            "actuators_pwm_supervision.c doubled roll, pitch and yaw and mapped the thrust "
            "through (MAX_MOTOR - MIN_MOTOR) / 200 + MIN_MOTOR"
        )
        thrust_text = f"thrust x{factor_text(thrust)}"
    else:
        how = "supervision.c wrote coef x command / SCALE straight to the driver"
        thrust_text = f"thrust x{factor_text(9600 / span)} above MIN_MOTOR"
    era = (
        "as in every booz2 <makefile> airframe"
        if migration.driver.era.startswith("booz2")
        else "if the file predates 2012-03-22, when the commands moved to +-9600 (the file "
        "does not show its date)"
    )
    later = "" if migration.driver.era.startswith("booz2") else "; from 2012-03-22 on, x1"
    return (
        f"the loop gains change: {how}; motor_mixing maps 0..9600 onto neutral..max "
        f"({number_text(low)}..{number_text(high)}), so with commands in driver units, {era}, multiply "
        f"the stabilization gains by roll x{factor_text(axis)}, pitch x{factor_text(axis)}, "
        f"yaw x{factor_text(axis)} and the {thrust_text}{later}"
        f"{pwm_gain_caveats(migration, low)} {UNREPORTED}"
    )


def pwm_gain_caveats(migration: Migration, low: float) -> str:
    """What the factors of the 2010 pwm_supervision wrappers cannot carry."""
    if migration.driver.name != "pwm_supervision":
        return ""
    text = ""
    columns, scale = migration.table.columns(), migration.table.usable_scale
    if columns and scale:
        off = sorted({c for c in columns[3] if c != scale})
        if off:
            residuals = ", ".join(
                f"{number_text(round(low * (c - scale) / scale, 1))} µs where THRUST_COEF is {c}"
                for c in off
            )
            text += (
                "; the wrapper's + MIN_MOTOR went through THRUST_COEF / SCALE, so those "
                f"motors idled off MIN_MOTOR by {residuals}, which motor_mixing does not add"
            )
    motors = {servo.name for servo in migration.motors}
    surfaces = sorted(
        {law.servo or "" for law in migration.airframe.laws if law.kind == "set"} - motors
    )
    if surfaces:
        text += (
            f"; the surfaces ({', '.join(surfaces)}) are driven from the same commands, "
            "which the 2010 wrapper of actuators_pwm_supervision.c@101c4113 fed to their "
            "laws x96 (MAX_PPRZ / 100) while the motors got x2: no single factor keeps both"
        )
    return text


def module_note(migration: Migration) -> str:
    if migration.home is None:
        return (
            "modules that read SUPERVISION_* or supervision.* were not searched: no "
            f"Paparazzi tree given (--paparazzi-home) {UNREPORTED}"
        )
    airborne = migration.home / "sw" / "airborne"
    if not airborne.is_dir():
        return (
            f"modules that read SUPERVISION_* or supervision.* were not searched: "
            f"{migration.home} has no sw/airborne {UNREPORTED}"
        )
    readers, unread = modules_reading_supervision(migration.airframe, migration.home)
    if unread and not readers:
        return (
            f"modules that read SUPERVISION_* or supervision.* were searched in {airborne}, "
            f"but not all: {', '.join(unread)} (description or sources not found); none of "
            f"the others reads them {UNREPORTED}"
        )
    if not readers:
        return f"no loaded module's C reads SUPERVISION_* or supervision.* (searched {airborne})"
    listed = "; ".join(
        f"{module} ({', '.join(names)} in {path})" for module, path, names in readers
    )
    rest = f"; not searched: {', '.join(unread)}" if unread else ""
    return f"loaded modules read the old names and stop compiling: {listed}{rest} {UNREPORTED}"


def modules_reading_supervision(
    airframe: Airframe, home: Path
) -> tuple[list[tuple[str, str, list[str]]], list[str]]:
    """(module, file, names) for each loaded module whose C sources use SUPERVISION_* or
    supervision.* names, found through conf/modules/<name>.xml under ``home`` (subfolders
    too: ``ATMOS/hoverPropsOff.xml``); and the modules whose description or sources were not
    read, so that nobody is told no module reads the old names when some were not looked at."""
    found = []
    unread = []
    airborne = home / "sw" / "airborne"
    for module in airframe.modules:
        name = module.name.strip().removesuffix(".xml")
        if module.name == "actuators" or module.element.name == "subsystem":
            continue
        if not _MODULE_NAME_RE.fullmatch(name):
            unread.append(module.name)
            continue
        spec = home / "conf" / "modules" / f"{name}.xml"
        try:
            text = spec.read_bytes()
        except OSError:
            unread.append(module.name)
            continue
        folders = [m.decode() for m in re.findall(rb'\bdir="([^"]+)"', text)]
        files = [m.decode() for m in re.findall(rb'<(?:file|header)[^>]*\bname="([^"]+)"', text)]
        missing = False
        for folder in folders or [name.rpartition("/")[2]]:
            for file in files:
                path = airborne / "modules" / folder / file
                try:
                    source = path.read_bytes()
                except OSError:
                    missing = True
                    continue
                names = sorted({m.decode() for m in _C_NAMES_RE.findall(source)})
                if names:
                    found.append((name, str(path.relative_to(home)), names))
        if missing:
            unread.append(module.name)
    return found, unread
