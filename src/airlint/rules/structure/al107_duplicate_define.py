"""AL107: a name defined twice in one mixing section."""

from __future__ import annotations

from airlint.findings import Fix, Severity, excerpt
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.source.edits import remove_element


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
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "safe"

    @classmethod
    def check(cls, context: Context) -> None:
        document = context.document
        for table in mixing_tables(context.airframe):
            for name in table.section.repeated():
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
                    value = "None" if earlier.value is None else excerpt(earlier.value)
                    context.report(
                        cls,
                        later.element.start,
                        later.element.end,
                        f"{name} is defined again (first at line {first_line}"
                        + (", same value)" if fix else f", value {value}); the last one wins"),
                        fix,
                    )
