"""AL002: the file is not an airframe that Paparazzi's parser can read."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.rules.file.facts import readability


class UnreadableAirframe(Rule):
    """The file is not an airframe that Paparazzi's parser can read.

    What it does: reports an empty file, a named file whose root element is not
    ``<airframe>`` (a file whose root is one of Paparazzi's other documents, ``<conf>``,
    ``<control_panel>``, ``<flight_plan>``, a calibration ``<section>`` and the like, is
    skipped, named or found in a folder), and what xml-light 2.4 rejects too: mismatched or unclosed tags, an end tag in another case, an
    unterminated tag or comment, a ``<`` that starts no tag, an unquoted attribute value, text
    outside the root element, a ``>`` in text (a stray ``/>``), and a ``&`` in text that starts
    no entity, a tag or attribute name with a ``.`` (xml-light's names are letters, digits,
    ``_``, ``:`` and ``-``, in any order), a DOCTYPE with no SYSTEM, PUBLIC or internal subset,
    and an internal subset that xml-light's lexer cannot read. The first
    finding is xml-light's own error: its message (``Xml.error_msg``) and its position (line
    and character range, where xml-light puts them even when that is odd: after a stray text
    before the root it points into the root's start tag), then airlint's word for the cause.
    xml-light stops there; the other causes follow at airlint's positions, one finding each. A
    file that lacks its ``<airframe>`` start tag is one finding.

    After a structural error the other rules still judge what reads without ambiguity. An item
    of the airframe (a child of the root, or one that the error displaced into an element it
    left open, as a second ``<description>`` where ``</description>`` was meant holds the rest
    of the file) is intact when it and everything in it are closed by their own end tags and no
    error falls inside it. Where no error can hide a tag (an unterminated tag or construct, a
    ``<`` that starts none, a second root) and every section, servos, command laws, firmware,
    modules, include and makefile item is intact, every family judges the intact items. Else,
    where the file's one MOTOR_MIXING_ or SUPERVISION_ section is intact (no other in its
    bytes, outside comments), the structure, geometry and preset rules judge it, but AL109
    (which reads the firmware) and, on a table with an axis of zeros (which the command laws
    may drive), the geometry rules. Those findings end with "in a file the build cannot read
    yet", carry ``in_broken_file`` in JSON (``inBrokenFile`` in SARIF) and no fix, and the run
    says once how many such files it judged.

    Why it matters: the build stops on it, and no rule can judge what it cannot read
    faithfully.

    Failing example::

        <airframe name="quad">
          <firmware name="rotorcraft">
            <module name="motor_mixing">
          </firmware>
        </airframe>

    Passing example::

        <airframe name="quad">
          <firmware name="rotorcraft">
            <module name="motor_mixing"/>
          </firmware>
        </airframe>

    Fix safety: no automatic fix; the file is left alone.
    """

    code = "AL002"
    name = "unreadable-airframe"
    severity = Severity.ERROR

    @classmethod
    def check(cls, context: Context) -> None:
        for start, end, message in context.shared(readability).problems:
            context.report(cls, start, end, message)
