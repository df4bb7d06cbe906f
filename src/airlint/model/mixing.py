"""The mixing table a MIXING (or legacy SUPERVISION) section defines, as rules and fixes see it."""

from __future__ import annotations

from dataclasses import dataclass

from airlint.model.airframe import SUPERVISION_PREFIX, Airframe, Define, Section
from airlint.model.coefs import INT32_MAX, CoefArray

ARRAY_NAMES = ("ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF")
TABLE_NAMES = ("NB_MOTOR", "SCALE", *ARRAY_NAMES)
"""The defines that make up an explicit table."""
RUN_CALL = "motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"
"""The command-law call that runs the mixer, as Paparazzi's own airframes write it."""
PRESET_NAMES = ("QUAD_PLUS", "QUAD_X", "HEXA_X", "HEXA_PLUS", "OCTO_X", "OCTO_PLUS")


@dataclass
class MixingTable:
    """One mixing section with its arrays parsed and its scalars evaluated."""

    section: Section
    arrays: dict[str, CoefArray | None]
    nb_motor: float | None
    scale: float | None

    @property
    def usable_scale(self) -> int | None:
        """SCALE as the mixer can divide by it: a positive integer that an ``int32_t`` holds.
        None when SCALE is absent or anything else (AL110 says what)."""
        scale = self.scale
        if scale is None or not 0 < scale <= INT32_MAX or scale != int(scale):
            return None
        return int(scale)

    @property
    def legacy(self) -> bool:
        return self.section.prefix == SUPERVISION_PREFIX

    @property
    def type_define(self) -> Define | None:
        return None if self.legacy else self.section.lookup("TYPE")

    @property
    def preset_name(self) -> str | None:
        """The preset that TYPE selects (by name or number), or None."""
        define = self.type_define
        if define is None or define.value is None:
            return None
        value = define.value.strip()
        if value in PRESET_NAMES:
            return value
        if (
            value.isascii()
            and value.isdigit()
            and len(value.lstrip("0")) < 4
            and 1 <= int(value) <= len(PRESET_NAMES)
        ):
            return PRESET_NAMES[int(value) - 1]
        return None

    @property
    def overridden(self) -> bool:
        """Whether TYPE names a preset: the mixer then uses the preset's table and ignores the
        section's arrays, NB_MOTOR and SCALE (AL103)."""
        return self.preset_name is not None

    @property
    def reverse(self) -> bool:
        define = self.section.lookup("REVERSE")
        return define is not None and (define.value or "").strip() in ("TRUE", "true", "1")

    @property
    def common_length(self) -> int | None:
        """How many entries the four arrays each have, when all four are there and agree."""
        arrays = [self.arrays.get(name) for name in ARRAY_NAMES]
        lengths = {len(array.entries) for array in arrays if array is not None}
        return lengths.pop() if len(lengths) == 1 and None not in arrays else None

    def explicit_arrays(self) -> list[Define]:
        return [d for d in (self.section.lookup(name) for name in ARRAY_NAMES) if d is not None]

    def columns(self) -> list[list[int]] | None:
        """ROLL, PITCH, YAW and THRUST values when all four evaluate and have the same length."""
        columns = []
        for name in ARRAY_NAMES:
            array = self.arrays.get(name)
            values = array.values() if array is not None else None
            if values is None or not values:
                return None
            columns.append(values)
        if len({len(column) for column in columns}) != 1:
            return None
        return columns

    def entry_define(self, name: str) -> Define:
        define = self.section.lookup(name)
        assert define is not None
        return define


def mixing_tables(airframe: Airframe) -> list[MixingTable]:
    """Every MOTOR_MIXING_ and SUPERVISION_ section of the airframe, in document order.

    Parsed once per airframe: every rule family asks for them.
    """
    tables: list[MixingTable] | None = airframe.__dict__.get("_mixing_tables")
    if tables is None:
        tables = []
        for section in airframe.mixing_sections():
            arrays = {name: section.array(name) for name in ARRAY_NAMES}
            tables.append(
                MixingTable(section, arrays, section.number("NB_MOTOR"), section.number("SCALE"))
            )
        airframe.__dict__["_mixing_tables"] = tables
    return tables


def explicit_tables(airframe: Airframe) -> list[MixingTable]:
    """The mixing tables whose own arrays the mixer uses: every table but those a TYPE preset
    overrides (:attr:`MixingTable.overridden`), in document order."""
    return [table for table in mixing_tables(airframe) if not table.overridden]
