"""Mixing-structure rules (AL1xx): the defines of MOTOR_MIXING_ and SUPERVISION_ sections."""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING

from airlint.findings import Fix, Severity
from airlint.migrations.supervision import supervision_fix
from airlint.migrations.table_fixes import prefer_fix, scale_fix
from airlint.model.coefs import CoefArray
from airlint.model.mixing import ARRAY_NAMES, PRESET_NAMES, MixingTable, mixing_tables
from airlint.rules.base import Rule
from airlint.source.edits import remove_element, replace_value

if TYPE_CHECKING:
    from airlint.rules.base import Context


class CoefCountMismatch(Rule):
    """An array's entry count differs from NB_MOTOR, or the arrays disagree in length.

    What it does: counts the entries of ROLL_COEF, PITCH_COEF, YAW_COEF and THRUST_COEF and
    compares them with NB_MOTOR and with one another.

    Why it matters: the arrays are ``static const int32_t x[NB_MOTOR]`` initialisers. Missing
    entries are silently zero-filled, so a motor gets no roll, pitch or thrust; extra entries only
    give a compiler warning.

    Failing example::

        <define name="NB_MOTOR" value="4"/>
        <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>

    Passing example::

        <define name="NB_MOTOR" value="6"/>
        <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>

    Fix safety: when all four arrays agree with one another, setting NB_MOTOR to their length is
    a safe fix. Otherwise there is no automatic fix.
    """

    code = "AL101"
    name = "coef-count-mismatch"
    severity = Severity.ERROR


class MixingDefineMissing(Rule):
    """A section without TYPE lacks NB_MOTOR, SCALE or one of the four coefficient arrays.

    What it does: without a preset TYPE, motor_mixing needs NB_MOTOR, SCALE, ROLL_COEF,
    PITCH_COEF, YAW_COEF and THRUST_COEF. It reports each one that is missing.

    Why it matters: the build fails with ``'MOTOR_MIXING_NB_MOTOR' undeclared`` or similar.

    Failing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">
          <define name="NB_MOTOR" value="4"/>
          <define name="ROLL_COEF" value="{ 181, -181, -181, 181 }"/>
        </section>

    Passing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">
          <define name="TYPE" value="QUAD_X"/>
        </section>

    Fix safety: no automatic fix.
    """

    code = "AL102"
    name = "mixing-define-missing"
    severity = Severity.ERROR


class TypeOverridesTable(Rule):
    """TYPE is set together with explicit arrays; the preset wins and the arrays are ignored.

    What it does: reports explicit coefficient arrays (and NB_MOTOR or SCALE) in a section that
    also selects a preset with TYPE.

    Why it matters: ``motor_mixing_types.h`` redefines the preset's macros after the airframe
    header, so the compiler silently uses the preset and the hand-written table is dead code
    that looks authoritative.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>

    Passing example::

        <define name="TYPE" value="QUAD_X"/>

    Fix safety: unsafe; ``airlint fix --unsafe-fixes --prefer type|table`` keeps one of the two.
    """

    code = "AL103"
    name = "type-overrides-table"
    severity = Severity.WARNING


class UnknownMixingType(Rule):
    """TYPE is not one of the six presets (QUAD_PLUS, QUAD_X, HEXA_X, HEXA_PLUS, OCTO_X, OCTO_PLUS) or 1-6.

    What it does: checks the value of MOTOR_MIXING_TYPE.

    Why it matters: an unknown TYPE leaves NB_MOTOR and the arrays undefined and the build fails.
    ``QUAD_X_CCW`` existed only in 2015; ``H120`` and ``HR120`` are swashplate types
    (``SW_MIXING_TYPE``), not motor-mixing presets.

    Failing example::

        <define name="TYPE" value="QUAD_X_CCW"/>

    Passing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="REVERSE" value="TRUE"/>

    Fix safety: no automatic fix.
    """

    code = "AL104"
    name = "unknown-mixing-type"
    severity = Severity.ERROR


class RemovedDefine(Rule):
    """MOTOR_MIXING_MIN_MOTOR or MOTOR_MIXING_MAX_MOTOR is defined; the build stops with ``#error``.

    What it does: reports MIN_MOTOR and MAX_MOTOR in a MOTOR_MIXING_ section.

    Why it matters: since 2013 motor_mixing.h has ``#error "MIN_MOTOR and MAX_MOTOR have to be
    set via neutral/max of the respective servo"``.

    Failing example::

        <define name="MIN_MOTOR" value="3"/>

    Passing example::

        <servo name="FRONT" no="0" min="0" neutral="3" max="200"/>

    Fix safety: no automatic fix here; the SUPERVISION_ migration moves these values into the
    servos.
    """

    code = "AL105"
    name = "removed-define"
    severity = Severity.ERROR


class CoefExceedsScale(Rule):
    """A coefficient's magnitude is larger than SCALE.

    What it does: compares every entry of the four arrays with SCALE.

    Why it matters: a normalized table never exceeds SCALE. An entry beyond it usually means the
    table was normalized to another SCALE (e.g. entries of 256 with SCALE 255), which changes the
    loop gain and can saturate the motor.

    Failing example::

        <define name="SCALE" value="255"/>
        <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>

    Passing example::

        <define name="SCALE" value="256"/>
        <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>

    Fix safety: unsafe; setting SCALE to the value the table was normalized to changes the gains.
    """

    code = "AL106"
    name = "coef-exceeds-scale"
    severity = Severity.WARNING


class DuplicateDefine(Rule):
    """A name is defined twice in one section; the last definition wins.

    What it does: reports the second and later definitions of a name.

    Why it matters: the generator emits two ``#define`` lines and C keeps the last, so the
    earlier line is dead but looks authoritative.

    Failing example::

        <define name="SCALE" value="256"/>
        <define name="SCALE" value="255"/>

    Passing example::

        <define name="SCALE" value="255"/>

    Fix safety: removing the earlier definition is safe when both have the same value; otherwise
    there is no automatic fix.
    """

    code = "AL107"
    name = "duplicate-define"
    severity = Severity.WARNING


class UnevaluatedCoef(Rule):
    """A coefficient entry is an expression airlint cannot evaluate.

    What it does: reports entries that are neither numbers nor simple expressions of numbers,
    the section's own defines (``MOTOR_MIXING_SCALE``) and ``MAX_PPRZ``.

    Why it matters: airlint cannot check a table it cannot evaluate; the geometry rules skip it.

    Failing example::

        <define name="ROLL_COEF" value="{ MY_ROLL_GAIN, -256, 0, 256 }"/>

    Passing example::

        <define name="ROLL_COEF" value="{ MOTOR_MIXING_SCALE, -256, 0, 256 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL108"
    name = "unevaluated-coef"
    severity = Severity.INFO


class LegacySupervisionSection(Rule):
    """A SUPERVISION_ section, which nothing has read since Paparazzi v5.0.

    What it does: reports ``prefix="SUPERVISION_"`` sections.

    Why it matters: the supervision code was replaced by motor_mixing in 2012; its defines are
    dead, so the aircraft flies with whatever MOTOR_MIXING_ settings it has, or fails to build.

    Failing example::

        <section name="SUPERVISION" prefix="SUPERVISION_">

    Passing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">

    Fix safety: unsafe; ``airlint fix --unsafe-fixes`` migrates the section (TRIM_A/E/R to
    TRIM_ROLL/PITCH/YAW, MIN/MAX/STOP_MOTOR into the motor servos, command laws rewritten) and
    lists every step it could not prove.
    """

    code = "AL109"
    name = "legacy-supervision-section"
    severity = Severity.WARNING


REMOVED_DEFINES = ("MIN_MOTOR", "MAX_MOTOR")


def check(context: Context) -> None:
    for table in mixing_tables(context.airframe):
        _check_legacy(context, table)
        _check_duplicates(context, table)
        if table.type_define is not None:
            _check_type(context, table)
        elif not table.legacy:  # a dead SUPERVISION_ section often held only trims (AL109)
            _check_missing(context, table)
        _check_counts(context, table)
        _check_entries(context, table)


def _check_legacy(context: Context, table: MixingTable) -> None:
    section = table.section
    if table.legacy:
        element = section.element
        context.report(
            LegacySupervisionSection,
            element.start,
            element.end,
            "SUPERVISION_ section is dead since Paparazzi v5.0; migrate it to "
            'name="MIXING" prefix="MOTOR_MIXING_"',
            supervision_fix(context.document, context.airframe, table),
        )
        return
    for name in REMOVED_DEFINES:
        define = section.lookup(name)
        if define is not None:
            context.report(
                RemovedDefine,
                define.element.start,
                define.element.end,
                f"MOTOR_MIXING_{name} stops the build with #error; set it as the motor servos' "
                + ("neutral" if name == "MIN_MOTOR" else "max"),
            )


def _check_duplicates(context: Context, table: MixingTable) -> None:
    document = context.document
    counts = Counter(define.name for define in table.section.defines)
    for name, count in counts.items():
        if count < 2:
            continue
        defines = table.section.all(name)
        for earlier, later in zip(defines, defines[1:]):
            first_line = document.position(earlier.element.start)[0]
            fix = None
            if earlier.value == later.value:
                fix = Fix(
                    "safe",
                    f"remove the earlier {name}",
                    (remove_element(document, earlier.element),),
                )
            context.report(
                DuplicateDefine,
                later.element.start,
                later.element.end,
                f"{name} is defined again (first at line {first_line}"
                + (", same value)" if fix else f", value {earlier.value!r}); the last one wins"),
                fix,
            )


def _check_type(context: Context, table: MixingTable) -> None:
    define = table.type_define
    assert define is not None
    value = (define.value or "").strip()
    if table.preset_name is None:
        hint = ""
        if value.upper().startswith("QUAD_X_"):
            hint = "; use QUAD_X with REVERSE TRUE for the opposite spin"
        elif value.upper() in ("H120", "HR120"):
            hint = "; that is a swashplate type, set as SW_MIXING_TYPE"
        span = define.value_attr or define.name_attr
        context.report(
            UnknownMixingType,
            span.value_start,
            span.value_end,
            f"TYPE {value!r} is not one of {', '.join(PRESET_NAMES)} or 1-6{hint}",
        )
        return
    overridden = table.explicit_arrays() + [
        d for d in (table.section.lookup("NB_MOTOR"), table.section.lookup("SCALE")) if d
    ]
    prefer = context.options.fix_request.prefer
    fix = prefer_fix(context.document, context.airframe, table, prefer)
    for item in sorted(overridden, key=lambda d: d.element.start):
        context.report(
            TypeOverridesTable,
            item.element.start,
            item.element.end,
            f"{item.name} is ignored: TYPE {value} redefines it (the preset wins)",
            fix,
        )


def _check_missing(context: Context, table: MixingTable) -> None:
    missing = [
        name for name in ("NB_MOTOR", "SCALE", *ARRAY_NAMES) if table.section.lookup(name) is None
    ]
    if missing:
        element = table.section.element
        context.report(
            MixingDefineMissing,
            element.start,
            element.end,
            f"section has no TYPE and lacks {', '.join(missing)}",
        )


def _check_counts(context: Context, table: MixingTable) -> None:
    if table.type_define is not None and table.preset_name is not None:
        return  # the arrays are ignored (AL103)
    lengths = {
        name: len(array.entries) for name, array in table.arrays.items() if array is not None
    }
    if not lengths:
        return
    nb_motor = table.nb_motor
    agreed = set(lengths.values())
    nb_define = table.section.lookup("NB_MOTOR")
    if len(agreed) == 1 and len(lengths) == len(ARRAY_NAMES):
        length = agreed.pop()
        if nb_motor is not None and nb_motor != length and nb_define and nb_define.value_attr:
            attribute = nb_define.value_attr
            context.report(
                CoefCountMismatch,
                attribute.value_start,
                attribute.value_end,
                f"NB_MOTOR is {nb_define.value}, but all four arrays have {length} entries",
                Fix(
                    "safe",
                    f"set NB_MOTOR to {length}",
                    (replace_value(context.document, attribute, str(length)),),
                ),
            )
        return
    reference = nb_motor if nb_motor is not None else Counter(lengths.values()).most_common(1)[0][0]
    for name, length in lengths.items():
        if length != reference:
            define = table.entry_define(name)
            assert define.value_attr is not None
            against = (
                f"NB_MOTOR is {int(reference)}"
                if nb_motor is not None
                else f"the other arrays have {int(reference)}"
            )
            context.report(
                CoefCountMismatch,
                define.value_attr.value_start,
                define.value_attr.value_end,
                f"{name} has {length} entries; {against}",
            )


def _thrust_mean_is_scale(array: CoefArray | None, scale: float | None) -> bool:
    values = array.values() if array is not None else None
    return bool(values) and scale is not None and abs(sum(values) / len(values) - scale) <= 1  # type: ignore[arg-type]


def _beyond_scale(value: float, scale: float, peak: float | None) -> bool:
    """Whether an entry exceeds SCALE. The wiki normalization divides the roll, pitch and yaw
    columns by their signed maximum, so when that maximum is exactly SCALE, negative entries
    may go below -SCALE."""
    return value > scale or (value < -scale and peak != scale)


def _roll_pitch_yaw_peak(table: MixingTable) -> float | None:
    values = [table.arrays[name] for name in ARRAY_NAMES[:3]]
    evaluated = [array.values() if array is not None else None for array in values]
    if any(v is None or not v for v in evaluated):
        return None
    return max(max(v) for v in evaluated if v)


def _check_entries(context: Context, table: MixingTable) -> None:
    if table.type_define is not None and table.preset_name is not None:
        return
    scale = table.scale
    peak = _roll_pitch_yaw_peak(table)
    for name, array in table.arrays.items():
        if name == "THRUST_COEF" and _thrust_mean_is_scale(array, scale):
            continue  # a thrust-decoupled column: entries spread around SCALE by design
        define = table.section.lookup(name)
        if define is None or define.value_attr is None:
            continue
        if array is None:
            attribute = define.value_attr
            context.report(
                UnevaluatedCoef,
                attribute.value_start,
                attribute.value_end,
                f"{name} is not a C array initialiser",
            )
            continue
        beyond = []
        for index, entry in enumerate(array.entries):
            if entry.value is None:
                context.report(
                    UnevaluatedCoef,
                    entry.start,
                    entry.end,
                    f"{name}[{index}] {entry.text!r} cannot be evaluated",
                )
            elif scale is not None and scale > 0 and _beyond_scale(entry.value, scale, peak):
                beyond.append((index, entry))
        if beyond:
            listed = ", ".join(f"{name}[{index}] is {entry.text}" for index, entry in beyond)
            context.report(
                CoefExceedsScale,
                beyond[0][1].start,
                beyond[-1][1].end,
                f"{listed}: beyond SCALE {scale:g}",
                scale_fix(context.document, table),
            )
