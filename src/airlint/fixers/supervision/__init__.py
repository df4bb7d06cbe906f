"""The SUPERVISION_ -> MOTOR_MIXING_ migration (AL109).

What the legacy code did, read in the Paparazzi sources of each era (docs/migration-review.md):

- ``supervision.c`` (``booz_supervision.c`` in the booz2 tree) ran the table only where the
  actuators driver built it: MKK, AscTec v2 (``ACTUATORS_ASCTEC_V2_PROTOCOL``) and
  ``pwm_supervision``. AscTec v1 (``actuators_asctec.c`` without that define) sends the attitude
  commands to the AscTec board, which mixes; there ``SUPERVISION_TRIM_*`` were trims on the
  attitude commands and the table was never read.
- ``supervision.commands[i] = (coef * command + trim) / SCALE`` was bounded to
  ``MIN_MOTOR..MAX_MOTOR`` and written straight to the driver: the limits and the trims are in
  driver units (µs for PWM, 0..255 for MKK and AscTec). ``motor_mixing`` writes 0..9600 and the
  ``<set>`` laws map that onto the servo's neutral..max.
- ``actuators_pwm_supervision.c`` multiplied roll, pitch and yaw by 2 and mapped the thrust as
  ``thrust * ((MAX_MOTOR - MIN_MOTOR) / 200) + MIN_MOTOR`` before mixing.
- ``FRONT_ROTOR_CW`` chose the hard-coded plus mixer of ``booz2_supervision.h`` (2008-2009).

The result targets the first Paparazzi releases with MOTOR_MIXING_: v5.0 (2013-06) until the
autopilot refactor of 2017-02, the releases that still build ``<subsystem>`` firmware. The call
written is the one of that era, ``motor_mixing_run(autopilot_motors_on,FALSE,values)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from airlint.findings import Fix
from airlint.fixers.supervision.laws import add_laws, load_mixer, rewrite_laws
from airlint.fixers.supervision.legacy import Refused, read_legacy
from airlint.fixers.supervision.motors import motor_servos, set_driver
from airlint.fixers.supervision.notes import firmware_note, name_notes, notes
from airlint.fixers.supervision.proof import prove
from airlint.fixers.supervision.section import (
    MOVED,
    convert_trims,
    move_limits,
    rename_section,
    rewrite_references,
)
from airlint.fixers.supervision.state import Migration
from airlint.model.airframe import MIXING_PREFIX, SUPERVISION_PREFIX, Airframe
from airlint.model.mixing import MixingTable
from airlint.source.scanner import Document

TARGET = (
    "Paparazzi v5.0 (2013-06) to the 2017-02 autopilot refactor, the releases with MOTOR_MIXING_ "
    "that still build <subsystem> firmware"
)

TARGET_NOW = "today's Paparazzi (the firmware already loads motor_mixing as a <module>)"


def _migrate(
    document: Document,
    airframe: Airframe,
    table: MixingTable,
    home: Path | None,
    included: Sequence[Airframe] | None,
) -> Fix:
    """Read the legacy build, make the edits step by step, prove the result and say it all."""
    try:
        legacy = read_legacy(document, airframe, table.section)
    except Refused as refusal:
        return Fix("unsafe", f"no migration: {refusal}", ())
    migration = Migration(
        document, airframe, table, home, legacy.driver, legacy.modern, legacy.eras, legacy.call
    )
    migration.included = included
    rename_section(migration)
    referenced = rewrite_laws(migration)
    motors, why = motor_servos(migration, referenced)
    migration.motors = motors
    if why and (not referenced or any(migration.section.all(name) for name, _ in MOVED)):
        laws = "" if referenced else ", so no command laws were added"
        migration.undone.append(f"the motor servos are unknown ({why}){laws}")
    move_limits(migration, motors)
    convert_trims(migration)
    wired = referenced
    if not referenced and motors:
        wired = add_laws(migration, motors)
    loaded = False
    if wired and motors:
        set_driver(migration, motors)
        loaded = load_mixer(migration)
        name_notes(migration, motors)
    rewrite_references(migration)
    firmware_note(migration)
    notes(migration, wired, loaded)
    if wired and motors:
        failed = prove(migration)
        if failed is not None:
            return Fix("unsafe", f"no migration: {failed}", ())
    target = TARGET_NOW if migration.modern else TARGET
    message = f"migrate SUPERVISION_ to MOTOR_MIXING_ for {target}; did: " + "; ".join(
        migration.done
    )
    if migration.refused:
        message += "; refused: " + "; ".join(migration.refused)
    if migration.undone:
        message += "; left undone: " + "; ".join(migration.undone)
    return Fix("unsafe", message, tuple(sorted(migration.edits, key=lambda edit: edit.start)))


def _prefix_counts(airframe: Airframe) -> dict[str, int]:
    """How many sections have each prefix, counted once per airframe (not once per section,
    which made a file of thousands of SUPERVISION_ sections quadratic)."""
    cached: tuple[int, dict[str, int]] | None = airframe.__dict__.get("_prefix_counts")
    if cached is None or cached[0] != len(airframe.sections):
        counts: dict[str, int] = {}
        for section in airframe.sections:
            counts[section.prefix] = counts.get(section.prefix, 0) + 1
        cached = (len(airframe.sections), counts)
        airframe.__dict__["_prefix_counts"] = cached
    return cached[1]


def supervision_fix(
    document: Document,
    airframe: Airframe,
    table: MixingTable,
    paparazzi_home: str | Path | None = None,
    included: Sequence[Airframe] | None = None,
) -> Fix | None:
    """Migrate a SUPERVISION_ section per docs/design/airframe-format.md §3.2 (None if MOTOR_MIXING_
    exists). Where the legacy build did not run the table, the fix has no edits and its message
    says why. ``paparazzi_home`` lets it search the loaded modules for the old names;
    ``included`` is what the airframe's includes bring (None: not known, or not all of them
    could be read)."""
    counts = _prefix_counts(airframe)
    if counts.get(MIXING_PREFIX) or counts.get(SUPERVISION_PREFIX, 0) > 1:
        return None  # which section the build would keep is a decision for the user
    home = Path(paparazzi_home) if paparazzi_home else None
    return _migrate(document, airframe, table, home, included)
