"""INDI rules (AL4xx): the effectiveness arrays of STABILIZATION_INDI_, alone and against the rest.

The arrays are modelled by :class:`airlint.model.indi.IndiTable`; which servo each actuator
drives, by :class:`airlint.model.wiring.Wiring`.
"""

from airlint.rules.indi import (
    al401_indi_count_mismatch,
    al402_indi_g2_sign,
    al403_indi_thrust_sign,
    al404_indi_contradicts_mixing,
    al405_indi_name_sign,
)

__all__ = [
    "al401_indi_count_mismatch",
    "al402_indi_g2_sign",
    "al403_indi_thrust_sign",
    "al404_indi_contradicts_mixing",
    "al405_indi_name_sign",
]
