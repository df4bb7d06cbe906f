"""The fix loop: apply fixes byte-exactly, round after round, and verify every round.

:func:`fix_bytes` loops like ruff: lint, take the applicable fixes whose edits do not overlap
an already accepted fix, splice them into the bytes, lint again; at most :data:`MAX_ROUNDS`
rounds. Every round passes the checks of :mod:`airlint.fixes.verification`: a failure of (a)-(c)
means that a rule's fix is broken, and then nothing is changed and the outcome says why. A fix
whose round brings a finding it did not announce (by the code, as ``[AL105]``, in a fix's
message) is refused (:class:`Refused`): it is left out, and the file is what the other fixes
make it.
"""

from __future__ import annotations

import hashlib
import sys
from bisect import bisect_right, insort
from collections.abc import Sequence
from dataclasses import dataclass, field

from airlint.findings import Edit, Finding, Fix
from airlint.fixes.pieces import Pieces, splice, splices_to
from airlint.fixes.verification import Lint, announced_by, unannounced, verify
from airlint.rules.base import LintOptions
from airlint.rules.linting import FileReport
from airlint.source.text import Source

MAX_ROUNDS = 10


@dataclass(frozen=True)
class FixOptions:
    """How to lint (rules, severities, geometry) and which fixes to apply."""

    lint: LintOptions = field(default_factory=LintOptions)
    unsafe: bool = False
    consented: frozenset[str] = frozenset()  # codes whose unsafe fixes were asked for by name

    def allows_unsafe(self, code: str) -> bool:
        return self.unsafe or code in self.consented


@dataclass(frozen=True)
class Applied:
    """A fix that was applied and the findings it fixed.

    ``line`` (1-based) and ``spans`` (``[start, end)`` of each edit) are in the original file;
    the fix's own edits are in offsets of the bytes of its ``round``.
    """

    fix: Fix
    findings: tuple[Finding, ...]
    round: int
    line: int
    spans: tuple[tuple[int, int], ...]

    @property
    def codes(self) -> str:
        return ",".join(dict.fromkeys(finding.code for finding in self.findings))


@dataclass(frozen=True)
class Refused:
    """A fix that was left out because its result had a finding it did not announce.

    ``line`` (1-based) is in the original file; ``reason`` names the finding it would have
    brought.
    """

    fix: Fix
    findings: tuple[Finding, ...]
    round: int
    line: int
    reason: str

    @property
    def codes(self) -> str:
        return ",".join(dict.fromkeys(finding.code for finding in self.findings))


@dataclass
class FixOutcome:
    """The result of fixing one file's bytes.

    ``changes`` are the net edits in offsets of the original: ``splice(original, changes) ==
    data``; outside their spans ``data`` equals ``original`` byte for byte.
    """

    path: str
    original: bytes
    data: bytes
    applied: list[Applied]
    changes: tuple[Edit, ...]
    report: FileReport  # the result linted, with the enabled rules only
    hidden_unsafe: int = 0  # unsafe fixes left out because unsafe fixes were not enabled
    error: str | None = None  # why nothing was changed although fixes were found
    refused: list[Refused] = field(default_factory=list)  # left out; the others were applied

    @property
    def changed(self) -> bool:
        return self.data != self.original


def fix_bytes(data: bytes, path: str, options: FixOptions | None = None) -> FixOutcome:
    """Fix one file's bytes in memory. Never raises for any input."""
    options = options or FixOptions()
    current, pieces, origin = data, Pieces(len(data)), Source(data)
    lint = first = Lint(current, path, options.lint)
    applied: list[Applied] = []
    refused: list[Refused] = []
    left_out: set[tuple[str, str]] = set()  # (code, message) of refused fixes: not offered again
    seen = {hashlib.sha256(current).digest()}  # digests: not a copy of the bytes per round
    for round_number in range(1, MAX_ROUNDS + 1):
        offered = [
            f
            for f in lint.visible.findings
            if not _was_refused(f, left_out) and not (lint.held and f.fix in lint.held)
        ]
        accepted = _select(offered, options.unsafe, options.consented)
        if not accepted:
            break
        edits = _edits(accepted)
        new = splice(current, edits)
        new_lint = Lint(new, path, options.lint)
        problem = verify(current, new, edits, accepted, lint, new_lint)
        if problem is not None:
            return _unchanged(path, data, first, options, problem)
        if unannounced(
            lint.visible.findings, new_lint.visible.findings, edits, announced_by(accepted)
        ):
            kept, new_lint, rejected = _without_unannounced(current, path, options, accepted, lint)
            for fix, (findings, reason) in rejected.items():
                line = _original_line(origin, pieces, findings[0].start)
                refused.append(Refused(fix, tuple(findings), round_number, line, reason))
                left_out.update((finding.code, fix.message) for finding in findings)
            if not kept:
                continue  # fixes that waited for a refused one are offered in the next round
            accepted, edits = kept, _edits(kept)
            new = splice(current, edits)
        for fix, findings in accepted.items():
            line = _original_line(origin, pieces, findings[0].start)
            spans = tuple(
                (pieces.original_offset(e.start, False), pieces.original_offset(e.end, True))
                for e in fix.edits
            )
            applied.append(Applied(fix, tuple(findings), round_number, line, spans))
        pieces = pieces.apply(edits)
        current, lint = new, new_lint
        digest = hashlib.sha256(current).digest()
        if digest in seen:
            break  # fixes that undo each other
        seen.add(digest)
    changes = pieces.changes(data)
    if not splices_to(data, changes, current):  # the composed edits explain every change
        return _unchanged(path, data, first, options, "internal error: the edits do not compose")
    return _outcome(path, data, current, applied, changes, lint.visible, options, None, refused)


def _edits(accepted: dict[Fix, list[Finding]]) -> list[Edit]:
    return sorted((e for fix in accepted for e in fix.edits), key=lambda e: e.start)


def _original_line(origin: Source, pieces: Pieces, offset: int) -> int:
    return bisect_right(origin.line_starts(), pieces.original_offset(offset, False))


def _was_refused(finding: Finding, left_out: set[tuple[str, str]]) -> bool:
    return finding.fix is not None and (finding.code, finding.fix.message) in left_out


def _unchanged(path: str, data: bytes, first: Lint, options: FixOptions, why: str) -> FixOutcome:
    """The outcome when a rule's fix is broken (``why``): nothing changed, the first lint's
    findings reported."""
    return _outcome(path, data, data, [], (), first.visible, options, f"{why}; no fix was applied")


def _outcome(
    path: str,
    original: bytes,
    data: bytes,
    applied: list[Applied],
    changes: tuple[Edit, ...],
    report: FileReport,
    options: FixOptions,
    error: str | None = None,
    refused: list[Refused] | None = None,
) -> FixOutcome:
    hidden = {
        f.fix
        for f in report.findings
        if f.fix and f.fix.applicability == "unsafe" and not options.allows_unsafe(f.code)
    }
    return FixOutcome(
        path, original, data, applied, changes, report, len(hidden), error, refused or []
    )


def _select(
    findings: Sequence[Finding], unsafe: bool, consented: frozenset[str] = frozenset()
) -> dict[Fix, list[Finding]]:
    """Applicable fixes whose edits conflict with no earlier accepted fix.

    Safe fixes go first: unsafe ones (all with ``unsafe``, else those of the ``consented``
    codes) are taken only in a round without safe fixes, so that they see the file with its
    facts (NB_MOTOR, duplicates, wrong entries) repaired.
    """
    allowed = [f for f in findings if unsafe or f.code in consented]
    return _choose(findings, "safe") or _choose(allowed, "unsafe")


def _choose(findings: Sequence[Finding], applicability: str) -> dict[Fix, list[Finding]]:
    accepted: dict[Fix, list[Finding]] = {}
    taken: list[tuple[int, int]] = []  # the accepted edits' spans, sorted: they never conflict
    for finding in findings:
        fix = finding.fix
        if fix is None or not fix.edits or fix.applicability != applicability:
            continue
        if fix in accepted:
            accepted[fix].append(finding)
            continue
        if not _well_formed(fix.edits) or any(_conflicts_with(edit, taken) for edit in fix.edits):
            continue  # a conflicting fix is offered again in the next round
        accepted[fix] = [finding]
        for edit in fix.edits:
            insort(taken, (edit.start, edit.end))
    return accepted


def _conflicts_with(edit: Edit, taken: list[tuple[int, int]]) -> bool:
    """Whether ``edit`` conflicts with one of ``taken`` (sorted spans that do not conflict with
    each other): only the spans that meet ``[edit.start, edit.end]`` can, and those are
    neighbours in the sorted list, so this looks at a few of them, not all."""
    index = bisect_right(taken, (edit.end, sys.maxsize))  # every span starting by edit.end
    while index > 0:
        index -= 1
        start, end = taken[index]
        if end < edit.start:
            break  # disjoint and sorted: every span before this one ends earlier still
        if _conflict(edit, Edit(start, end, b"")):
            return True
    return False


def _well_formed(edits: Sequence[Edit]) -> bool:
    ordered = sorted(edits, key=lambda edit: edit.start)
    if any(edit.start < 0 or edit.end < edit.start for edit in ordered):
        return False
    return all(a.end <= b.start for a, b in zip(ordered, ordered[1:]))


def _conflict(a: Edit, b: Edit) -> bool:
    """Edits of two fixes conflict when they overlap or when an insertion touches the other."""
    if a.start == a.end:
        return b.start <= a.start <= b.end
    if b.start == b.end:
        return a.start <= b.start <= a.end
    return a.start < b.end and b.start < a.end


def _without_unannounced(
    current: bytes,
    path: str,
    options: FixOptions,
    accepted: dict[Fix, list[Finding]],
    before: Lint,
) -> tuple[dict[Fix, list[Finding]], Lint, dict[Fix, tuple[list[Finding], str]]]:
    """Take the round's fixes one at a time, in order, refusing each whose addition brings a
    finding that none of the fixes taken so far, itself included, announces.

    Returns the fixes kept, the lint of the bytes they make, and the refused fixes with why.
    """
    kept: dict[Fix, list[Finding]] = {}
    result = before
    refused: dict[Fix, tuple[list[Finding], str]] = {}
    for fix, findings in accepted.items():
        trial = {**kept, fix: findings}
        edits = _edits(trial)
        new = splice(current, edits)
        lint = Lint(new, path, options.lint)
        problem = verify(current, new, edits, trial, before, lint)
        brought = unannounced(
            before.visible.findings, lint.visible.findings, edits, announced_by(trial)
        )
        if problem is None and not brought:
            kept, result = trial, lint
            continue
        if problem is not None:
            reason = problem
        else:
            reason = "it would bring " + "; ".join(
                f"{f.code} ({f.message}) at line {f.line} of its result" for f in brought
            )
        refused[fix] = (findings, reason)
    return kept, result, refused
