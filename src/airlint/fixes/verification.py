"""What a round of fixes must pass: (a) the new bytes differ from the old only inside the
applied edits, (b) the findings the fixes claimed are gone and (c) no new AL001/AL002 appeared
(:func:`verify`); and (d) no warning or error of an enabled rule that the fixes did not
announce (:func:`unannounced`). The lint each check compares is a :class:`Lint`."""

from __future__ import annotations

import gc
import re
from bisect import bisect_right
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import replace

from airlint.findings import Edit, Finding, Fix, Severity
from airlint.fixes.pieces import Mapper, only_inside
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.rules.suppressions import apply as apply_suppressions

_COLLECT_BYTES = 1 << 20
"""From this size on, the tree of each lint is freed at once rather than by the next garbage
collection (which costs more than it saves on small files)."""


class Lint:
    """One lint of some bytes: every rule's findings, and those the user sees.

    ``raw`` has all rules and no suppression (for the AL001/AL002 check); ``visible`` has the
    enabled rules, suppression comments applied (and AL900): only its fixes are applied. Both
    are detached: the scanned tree is dropped as soon as the findings are known, so a fix
    holds one tree at a time, not one per round.

    ``held`` are the fixes shared by several findings (a block's edits, made whole or not at
    all) of which a suppression comment silenced some: applying one would edit a suppressed
    finding's bytes, and applying part of it would leave the block half done, so it waits.
    """

    def __init__(self, data: bytes, path: str, options: LintOptions) -> None:
        raw = lint_bytes(data, path, replace(options, enabled=lambda code: True))
        shown = apply_suppressions(raw, options)
        self.raw = raw.detached()
        self.visible = replace(
            shown.detached(), findings=[f for f in shown.findings if options.enabled(f.code)]
        )
        self.held: frozenset[Fix] = frozenset()
        if shown is not raw:  # suppression comments: some findings may have been silenced
            kept = {id(finding) for finding in shown.findings}
            self.held = frozenset(
                f.fix
                for f in raw.findings
                if f.fix is not None and id(f) not in kept and options.enabled(f.code)
            )
        del raw, shown
        if len(data) >= _COLLECT_BYTES:
            gc.collect()  # a tree is a cycle (elements and their document): free it now


class _SpanIndex:
    """Spans ``(start, end)`` keyed by code, found by where they lie: the ones that may
    :func:`_overlaps` a query are those meeting it, found by a binary search over the starts and
    a walk back bounded by the largest end so far."""

    def __init__(self, spans: Iterable[tuple[str, int, int, int]]) -> None:
        by_code: dict[str, list[tuple[int, int, int]]] = {}
        for code, start, end, key in spans:
            by_code.setdefault(code, []).append((start, end, key))
        self._spans: dict[str, tuple[list[int], list[int], list[tuple[int, int, int]]]] = {}
        for code, entries in by_code.items():
            entries.sort()
            reach, furthest = [], -1
            for _, end, _ in entries:
                furthest = max(furthest, end)
                reach.append(furthest)
            self._spans[code] = ([start for start, _, _ in entries], reach, entries)

    def meeting(self, code: str, start: int, end: int) -> Iterator[tuple[int, int, int]]:
        """Every ``(start, end, key)`` of ``code`` that meets the closed span ``[start, end]``
        (a superset of those that overlap it), latest start first."""
        found = self._spans.get(code)
        if found is None:
            return
        starts, reach, entries = found
        index = bisect_right(starts, end)
        while index > 0 and reach[index - 1] >= start:
            index -= 1
            if entries[index][1] >= start:
                yield entries[index]


def _overlaps(finding: Finding, start: int, end: int) -> bool:
    """Whether a new finding lies on the mapped span ``[start, end)`` of an old one."""
    if finding.start == finding.end:
        return start <= finding.start <= end
    if start == end:
        return finding.start < start < finding.end
    return finding.start < end and start < finding.end


def verify(
    old: bytes,
    new: bytes,
    edits: Sequence[Edit],
    accepted: dict[Fix, list[Finding]],
    before: Lint,
    after: Lint,
) -> str | None:
    """Why the round from ``old`` to ``new`` by ``edits`` fails checks (a)-(c), or None."""
    if not only_inside(old, new, edits):
        return "internal error: bytes outside the fixes' edits changed"
    mapped = Mapper(edits)
    remaining = after.visible.findings
    index = _SpanIndex((f.code, f.start, f.end, i) for i, f in enumerate(remaining))
    for fix, findings in accepted.items():
        for finding in findings:
            start, end = mapped(finding.start, False), mapped(finding.end, True)
            if any(
                _overlaps(remaining[key], start, end)
                for _, _, key in index.meeting(finding.code, start, end)
            ):
                return f"the fix {fix.message!r} did not remove {finding.code}"
    kept = {  # a file with an AL002 that only the DOCTYPE's internal subset causes is fixed
        (f.code, mapped(f.start, False))
        for f in before.raw.findings
        if f.code in ("AL001", "AL002")
    }
    for finding in after.raw.findings:
        if finding.code in ("AL001", "AL002") and (finding.code, finding.start) not in kept:
            return f"the fixes would introduce {finding.code}: {finding.message}"
    return None


ANNOUNCED_RE = re.compile(r"\[(AL\d{3})\]")
_NUMBER_RE = re.compile(r"\d+(?:\.\d+)?")


def announced(message: str) -> set[str]:
    """The codes a fix's message announces as consequences, written ``[AL105]``."""
    return set(ANNOUNCED_RE.findall(message))


def announced_by(accepted: Iterable[Fix]) -> set[str]:
    return {code for fix in accepted for code in announced(fix.message)}


def unannounced(
    before: Sequence[Finding],
    after: Sequence[Finding],
    edits: Sequence[Edit],
    allowed: set[str],
    at_least: Severity = Severity.WARNING,
) -> list[Finding]:
    """The findings of ``after`` at ``at_least`` or above that no finding of ``before`` explains,
    and whose code is not in ``allowed``; ``edits`` (sorted, in offsets of the bytes ``before``
    was found on) made the bytes ``after`` was found on.

    Info findings do not count: they are harmless or style by definition, and a fix that
    repairs a fact often reveals one (NB_MOTOR set right, the table now equals a preset:
    AL601); refusing a fix of an error for it would be wrong.

    A finding of ``before`` explains one of ``after`` with its code that lies on its span mapped
    through the edits, or else one whose message is the same up to its numbers (line numbers
    and values a fix moved). Each explains at most one.
    """
    mapped = Mapper(edits)
    spans = [(mapped(old.start, False), mapped(old.end, True)) for old in before]
    index = _SpanIndex((old.code, *spans[i], i) for i, old in enumerate(before))
    used = [False] * len(before)  # explained one already: the first unused in order explains
    new: list[Finding] = []
    unmatched: list[Finding] = []
    for finding in after:
        keys = [
            key
            for start, end, key in index.meeting(finding.code, finding.start, finding.end)
            if not used[key] and _overlaps(finding, start, end)
        ]
        if keys:
            used[min(keys)] = True
        else:
            unmatched.append(finding)
    shapes = Counter(  # the old findings left, by code and message up to its numbers
        (old.code, _NUMBER_RE.sub("#", old.message))
        for key, old in enumerate(before)
        if not used[key]
    )
    for finding in unmatched:
        shape = (finding.code, _NUMBER_RE.sub("#", finding.message))
        if shapes[shape] > 0:
            shapes[shape] -= 1
        elif finding.code not in allowed and finding.severity >= at_least:
            new.append(finding)
    return new
