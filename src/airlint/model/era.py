"""Signs that an airframe was written for an older Paparazzi than the current one.

Airframes of the corpus span twenty years of Paparazzi. Some constructs were valid in their era
and no longer are (``SERVO_<name>`` in command laws, removed in #3206, 2023-12); a rule that
meets one in a file of an older era reports it as that era's idiom rather than as a defect.
The markers are those of the firmware description before Paparazzi v6 (2017): ``<subsystem>``
and ``<load>`` elements, ``subsystems/`` paths, and the ``autopilot_motors_on`` /
``fbw_motors_on`` variables that later became ``autopilot_get_motors_on()``.
"""

from __future__ import annotations

import re

_MARKERS = (
    (re.compile(rb"<\s*subsystem\b"), "<subsystem>"),
    (re.compile(rb"<\s*load\s+name\s*="), "<load name=...>"),
    (re.compile(rb"\bsubsystems/"), "subsystems/ paths"),
    (re.compile(rb"\b(?:autopilot|fbw)_motors_on\b(?!\s*\()"), "autopilot_motors_on"),
)


def old_era_marker(data: bytes) -> str | None:
    """The first pre-v6 marker found in the file's bytes (comments included), or None."""
    for pattern, label in _MARKERS:
        if pattern.search(data):
            return label
    return None
