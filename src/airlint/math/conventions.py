"""The conventions every layer shares, in a module light enough for the command line (no numpy)."""

from __future__ import annotations

NORMALIZATIONS = ("paparazzi", "wiki", "per-axis")
"""How a pseudo-inverse is scaled to integers (docs/design/mixing-math.md §3): by the largest
entry of the whole table, by each column's signed maximum, or by each column's largest
magnitude."""

AXES = ("roll", "pitch", "yaw", "thrust")
"""The columns of a mixing table, in the order of ROLL_COEF, PITCH_COEF, YAW_COEF, THRUST_COEF."""

ENTRY_TOLERANCE = 1.0 + 1e-6
"""How far an integer entry may lie from its exact value: rounding moves it by at most one."""

PRESET_SCALE = 256
"""The SCALE of Paparazzi's built-in presets (``motor_mixing_types.h``)."""
