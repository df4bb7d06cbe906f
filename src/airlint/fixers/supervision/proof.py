"""The proof: the legacy build and the migrated one run on seeded commands must drive each
motor alike (:mod:`airlint.analysis.legacy_proof`)."""

from __future__ import annotations

from airlint.analysis.legacy_proof import TOLERANCE, Target, describe, legacy_path, target_path
from airlint.analysis.legacy_proof import prove as prove_paths
from airlint.fixers.supervision.legacy import MIXER_ERA
from airlint.fixers.supervision.state import UNREPORTED, Migration
from airlint.model.airframe import build
from airlint.source.scanner import Document

PROOF_COUNT = 2000
ERA_TEXT = {"2010": "before 2012-03-22", "2012": "of 2012-03-22 to 2012-10-18"}


def prove(migration: Migration) -> str | None:
    """Run both paths on seeded commands (legacy_proof); the refusal text, or None."""
    if migration.driver.era == MIXER_ERA:
        return None
    legacy = legacy_path(migration.airframe, migration.table, migration.driver.name)
    target: Target | str = "the migration leaves the build incomplete"
    if not isinstance(legacy, str) and migration.limits is not None:
        data = migration.document.data
        for edit in sorted(migration.edits, key=lambda e: e.start, reverse=True):
            data = data[: edit.start] + edit.content + data[edit.end :]
        target = target_path(build(Document(data)))
    if isinstance(legacy, str) or isinstance(target, str):
        reason = legacy if isinstance(legacy, str) else target
        migration.undone.append(
            f"not proven to drive the motors as before ({reason}): check each motor's "
            f"value and destination before flying {UNREPORTED}"
        )
        return None
    found = {era: prove_paths(legacy, target, era) for era in migration.eras}
    worst = found[migration.eras[0]]
    if worst is not None:
        return (
            "the migrated airframe does not drive the motors as the legacy build did "
            f"(commands converted as advised below); worst case: {worst.text()}"
        )
    places = ", ".join(describe(out.destination) for out in target.outputs)
    migration.done.append(
        f"proven on {PROOF_COUNT} seeded commands, armed and disarmed, for the code "
        f"{ERA_TEXT[migration.eras[0]]}: each motor gets the legacy value within {TOLERANCE} driver units at "
        f"the same place ({places})"
    )
    later = found.get("2012")
    if migration.eras == ("2010", "2012"):
        if later is None:
            migration.done.append(
                "for code from 2012-03-22 on (commands in +-9600) the same holds with the gains x1"
            )
        else:
            migration.undone.append(
                "for code from 2012-03-22 on (commands in +-9600, gains x1) the result "
                f"differs; worst case: {later.text()} {UNREPORTED}"
            )
    return None
