"""Apply fixes byte-exactly, verify the result, and write it atomically.

:func:`fix_bytes` loops like ruff: lint, take the applicable fixes whose edits do not overlap
an already accepted fix, splice them into the bytes, lint again; at most :data:`MAX_ROUNDS`
rounds. After every round it checks that (a) the new bytes differ from the old only inside the
applied edits, computed two independent ways, (b) the findings the fixes claimed are gone and
(c) no new AL001/AL002 appeared. If any of these fails, a rule's fix is broken: nothing is
changed and the outcome says why. It then checks (d) that the round brought no warning or error
of an enabled rule that its fixes did not announce (by the code, as ``[AL105]``, in a fix's
message); see :func:`unannounced`. A fix that does is refused (:class:`Refused`): it is left
out, and the file is what the other fixes make it.

:func:`write_atomic` writes through :mod:`airlint.fixes.writer` (a temporary file in the same
folder, fsync, then a rename), so a file is always either the original or the whole result;
:func:`locked` opens the file without following symlinks and serializes airlint processes on
it with ``flock``.
"""

from __future__ import annotations

import difflib
import errno
import gc
import hashlib
import os
import re
import stat
import sys
from bisect import bisect_left, bisect_right, insort
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import BinaryIO, Union

from airlint.findings import Edit, Finding, Fix, Severity
from airlint.fixes import writer
from airlint.paths import relative, repository
from airlint.rules.base import LintOptions
from airlint.rules.linting import FileReport, lint_bytes
from airlint.rules.suppressions import apply as apply_suppressions
from airlint.source.regular_files import DEFAULT_MAX_BYTES, Outside, open_regular, read_capped
from airlint.source.scanner import Source

MAX_ROUNDS = 10
_COLLECT_BYTES = 1 << 20
"""From this size on, the tree of each lint is freed at once rather than by the next garbage
collection (which costs more than it saves on small files)."""
TEMP_MARKER = writer.TEMP_MARKER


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


def splice(data: bytes, edits: Sequence[Edit]) -> bytes:
    """Apply non-overlapping edits (sorted by start, ties in the given order) to ``data``.

    The kept runs are views of ``data``: the result is the only copy made.
    """
    view, cursor = memoryview(data), 0
    parts: list[bytes | memoryview] = []
    for edit in edits:
        parts += [view[cursor : edit.start], edit.content]
        cursor = edit.end
    parts.append(view[cursor:])
    return b"".join(parts)


_COMPARED_BYTES = 1 << 20
"""How many bytes :func:`_same` compares at a time: long runs are not copied whole."""


def _same(data: bytes, start: int, other: bytes, other_start: int, length: int) -> bool:
    """Whether ``data[start : start + length]`` equals ``other[other_start : other_start +
    length]``, a range that ``other`` holds; compared a piece at a time, without copying it."""
    if length == 0:
        return True
    if start + length > len(data):
        return False
    for offset in range(0, length, _COMPARED_BYTES):
        size = min(_COMPARED_BYTES, length - offset)
        at, other_at = start + offset, other_start + offset
        if data[at : at + size] != other[other_at : other_at + size]:
            return False
    return True


def _kept(data: bytes, start: int, stop: int | None) -> tuple[int, int]:
    """Where the run ``data[start:stop]`` begins, and its length."""
    begin, end, _ = slice(start, stop).indices(len(data))
    return begin, max(0, end - begin)


def _splices_to(data: bytes, edits: Sequence[Edit], expected: bytes) -> bool:
    """Whether ``splice(data, edits) == expected``, without making the spliced copy."""
    position, cursor = 0, 0
    for edit in edits:
        start, length = _kept(data, cursor, edit.start)
        if not _same(expected, position, data, start, length):
            return False
        position += length
        if not _same(expected, position, edit.content, 0, len(edit.content)):
            return False
        position += len(edit.content)
        cursor = edit.end
    start, length = _kept(data, cursor, None)
    return position + length == len(expected) and _same(expected, position, data, start, length)


class _Lint:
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


def fix_bytes(data: bytes, path: str, options: FixOptions | None = None) -> FixOutcome:
    """Fix one file's bytes in memory. Never raises for any input."""
    options = options or FixOptions()
    current, pieces, origin = data, _Pieces(len(data)), Source(data)
    lint = first = _Lint(current, path, options.lint)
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
        new_lint = _Lint(new, path, options.lint)
        problem = _verify(current, new, edits, accepted, lint, new_lint)
        if problem is not None:
            return _outcome(
                path,
                data,
                data,
                [],
                (),
                first.visible,
                options,
                f"{problem}; no fix was applied",
            )
        if unannounced(
            lint.visible.findings, new_lint.visible.findings, edits, _announced(accepted)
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
    if not _splices_to(data, changes, current):  # the composed edits explain every change
        return _outcome(
            path,
            data,
            data,
            [],
            (),
            first.visible,
            options,
            "internal error: the edits do not compose; no fix was applied",
        )
    return _outcome(path, data, current, applied, changes, lint.visible, options, None, refused)


def _edits(accepted: dict[Fix, list[Finding]]) -> list[Edit]:
    return sorted((e for fix in accepted for e in fix.edits), key=lambda e: e.start)


def _original_line(origin: Source, pieces: _Pieces, offset: int) -> int:
    return bisect_right(origin.line_starts(), pieces.original_offset(offset, False))


def _was_refused(finding: Finding, left_out: set[tuple[str, str]]) -> bool:
    return finding.fix is not None and (finding.code, finding.fix.message) in left_out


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


class _Mapper:
    """Where offsets of the old bytes land in the new bytes that ``edits`` (sorted, pairwise
    well-formed) make: each lookup is a binary search, not a walk over the edits."""

    def __init__(self, edits: Sequence[Edit]) -> None:
        self.edits = edits
        self.starts = [edit.start for edit in edits]
        self.deltas = [0]  # the length change of the edits before each one
        for edit in edits:
            self.deltas.append(self.deltas[-1] + len(edit.content) - (edit.end - edit.start))

    def __call__(self, offset: int, at_end: bool) -> int:
        """Where a start (or end) ``offset`` lands. An offset inside a replaced span goes to
        the start (or end) of its replacement."""
        count = (bisect_left if at_end else bisect_right)(self.starts, offset)
        if count == 0:
            return offset
        edit = self.edits[count - 1]  # only the last edit at or before offset can hold it
        if offset < edit.end or (at_end and offset == edit.end):
            return edit.start + self.deltas[count - 1] + (len(edit.content) if at_end else 0)
        return offset + self.deltas[count]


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


def _verify(
    old: bytes,
    new: bytes,
    edits: Sequence[Edit],
    accepted: dict[Fix, list[Finding]],
    before: _Lint,
    after: _Lint,
) -> str | None:
    if not _only_inside(old, new, edits):
        return "internal error: bytes outside the fixes' edits changed"
    mapped = _Mapper(edits)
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


# --- findings a fix brings ----------------------------------------------------------------------

ANNOUNCED_RE = re.compile(r"\[(AL\d{3})\]")
_NUMBER_RE = re.compile(r"\d+(?:\.\d+)?")


def announced(message: str) -> set[str]:
    """The codes a fix's message announces as consequences, written ``[AL105]``."""
    return set(ANNOUNCED_RE.findall(message))


def _announced(accepted: Iterable[Fix]) -> set[str]:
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
    mapped = _Mapper(edits)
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


def _without_unannounced(
    current: bytes,
    path: str,
    options: FixOptions,
    accepted: dict[Fix, list[Finding]],
    before: _Lint,
) -> tuple[dict[Fix, list[Finding]], _Lint, dict[Fix, tuple[list[Finding], str]]]:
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
        lint = _Lint(new, path, options.lint)
        problem = _verify(current, new, edits, trial, before, lint)
        brought = unannounced(
            before.visible.findings, lint.visible.findings, edits, _announced(trial)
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


def _only_inside(old: bytes, new: bytes, edits: Sequence[Edit]) -> bool:
    """Whether ``new`` keeps every byte of ``old`` outside the edits, in order and in place.

    Independent of :func:`splice`: walks both byte strings and compares the kept runs.
    """
    position, cursor = 0, 0
    for edit in edits:
        start, length = _kept(old, cursor, edit.start)
        if not _same(new, position, old, start, length):
            return False
        position += length + len(edit.content)
        cursor = edit.end
    start, length = _kept(old, cursor, None)
    return len(new) == position + length and _same(new, position, old, start, length)


_Piece = Union[tuple[int, int], bytes]


class _Pieces:
    """The current bytes as runs of the original (``(start, end)``) and new bytes."""

    def __init__(self, length: int, pieces: list[_Piece] | None = None) -> None:
        self.length = length
        self.pieces: list[_Piece] = [(0, length)] if pieces is None else pieces
        self._layout: tuple[list[int], list[int], list[int], list[int]] | None = None

    @staticmethod
    def _size(piece: _Piece) -> int:
        return piece[1] - piece[0] if isinstance(piece, tuple) else len(piece)

    def apply(self, edits: Sequence[Edit]) -> _Pieces:
        """The pieces after ``edits`` (sorted, in current offsets): one pass over both."""
        out: list[_Piece] = []
        pieces, size_of = self.pieces, self._size
        index = base = cursor = 0  # pieces[index] starts at current offset base

        def take(upto: int) -> None:
            nonlocal index, base, cursor
            while cursor < upto and index < len(pieces):
                piece = pieces[index]
                size = size_of(piece)
                if base + size <= cursor:
                    index, base = index + 1, base + size
                    continue
                low, high = cursor - base, min(upto, base + size) - base
                out.append(
                    (piece[0] + low, piece[0] + high)
                    if isinstance(piece, tuple)
                    else piece[low:high]
                )
                cursor = base + high

        for edit in edits:
            take(edit.start)
            if edit.content:
                out.append(edit.content)
            cursor = max(cursor, edit.end)
        take(sum(size_of(piece) for piece in pieces))
        return _Pieces(self.length, out)

    def changes(self, original: bytes) -> tuple[Edit, ...]:
        """The net edits in original offsets, trimmed to the bytes that really differ."""
        raw: list[Edit] = []
        cursor, pending = 0, b""
        for piece in self.pieces:
            if isinstance(piece, bytes):
                pending += piece
                continue
            if piece[0] != cursor or pending:
                raw.append(Edit(cursor, piece[0], pending))
            cursor, pending = piece[1], b""
        if cursor != self.length or pending:
            raw.append(Edit(cursor, self.length, pending))
        return tuple(edit for edit in (_trim(original, e) for e in raw) if edit is not None)

    def _laid_out(self) -> tuple[list[int], list[int], list[int], list[int]]:
        """Each piece's current start and end, the original end of the last original run before
        it (0 when none) and the original start of the first one after it (the original length
        when none): what :meth:`original_offset` looks up."""
        if self._layout is None:
            starts, ends, before, after = [], [], [], []
            position, last = 0, 0
            for piece in self.pieces:
                starts.append(position)
                position += self._size(piece)
                ends.append(position)
                before.append(last)
                if isinstance(piece, tuple):
                    last = piece[1]
            following = self.length
            for piece in reversed(self.pieces):
                after.append(following)
                if isinstance(piece, tuple):
                    following = piece[0]
            after.reverse()
            self._layout = (starts, ends, before, after)
        return self._layout

    def original_offset(self, offset: int, at_end: bool) -> int:
        """The original offset that a current ``offset`` comes from.

        Inside new bytes it is the start (for an end offset: the end) of the original span
        they replaced.
        """
        starts, ends, before, after = self._laid_out()
        # the first piece holding offset: [start, end), or [start, end] for an end offset
        index = bisect_left(ends, offset) if at_end else bisect_right(ends, offset)
        if index == len(ends) or starts[index] > offset:
            return self._last_original_end()
        piece = self.pieces[index]
        if isinstance(piece, tuple):
            return piece[0] + offset - starts[index]
        return after[index] if at_end else before[index]

    def _last_original_end(self) -> int:
        return next((p[1] for p in reversed(self.pieces) if isinstance(p, tuple)), 0)


def _trim(original: bytes, edit: Edit) -> Edit | None:
    old, new = original[edit.start : edit.end], edit.content
    head = 0
    while head < min(len(old), len(new)) and old[head] == new[head]:
        head += 1
    tail = 0
    while tail < min(len(old), len(new)) - head and old[-1 - tail] == new[-1 - tail]:
        tail += 1
    if head == len(old) == len(new):
        return None
    return Edit(edit.start + head, edit.end - tail, new[head : len(new) - tail])


# --- diffs ---------------------------------------------------------------------------------------

_LINE_RE = re.compile(rb"[^\n]*\n|[^\n]+")


def unified_diff(original: bytes, new: bytes, path: str) -> bytes:
    """A unified diff that ``git apply`` accepts: ``a/`` and ``b/`` prefixes, path relative to cwd."""
    name = _diff_path(path)
    lines = difflib.diff_bytes(
        difflib.unified_diff,
        _LINE_RE.findall(original),
        _LINE_RE.findall(new),
        quote_diff_name(b"a/" + name),
        quote_diff_name(b"b/" + name),
        lineterm=b"\n",
    )
    out = []
    for line in lines:
        out.append(line)
        if not line.endswith(b"\n"):
            out.append(b"\n\\ No newline at end of file\n")
    return b"".join(out)


_GIT_ESCAPES = {7: b"\\a", 8: b"\\b", 9: b"\\t", 10: b"\\n", 11: b"\\v", 12: b"\\f", 13: b"\\r"}
_GIT_ESCAPES.update({ord('"'): b'\\"', ord("\\"): b"\\\\"})


def quote_diff_name(name: bytes) -> bytes:
    """A diff header's name as git writes it: as is when it is printable ASCII without ``"``
    or ``\\``, else in double quotes with C escapes and every other byte (controls, DEL,
    and each byte of a non-ASCII name: bidi controls too) as ``\\ooo``; ``git apply`` reads
    both. A newline in a name then cannot start a forged line, nor ESC drive a terminal."""
    if all(32 <= byte < 127 and byte not in (34, 92) for byte in name):
        return name
    out = bytearray(b'"')
    for byte in name:
        if byte in _GIT_ESCAPES:
            out += _GIT_ESCAPES[byte]
        elif 32 <= byte < 127:
            out.append(byte)
        else:
            out += b"\\%03o" % byte
    return bytes(out + b'"')


def _diff_path(path: str) -> bytes:
    return os.fsencode(Path(os.path.relpath(path)).as_posix() if path != "-" else path)


# --- files ---------------------------------------------------------------------------------------


class WriteError(Exception):
    """The fixed file could not be written; the original is unchanged. One line."""


@dataclass
class Locked:
    """A file opened and locked for fixing: its bytes as read under the lock, the folder it is
    in (opened, every folder from the repository down, without following a symlink) and the
    file's identity and status as read."""

    path: str
    data: bytes
    mode: int
    folder_fd: int = -1
    name: str = ""
    status: os.stat_result | None = None
    fd: int = -1


_FOLDER = os.O_RDONLY | getattr(os, "O_DIRECTORY", 0) | getattr(os, "O_CLOEXEC", 0)
_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)


@contextmanager
def locked(path: str, max_bytes: int = DEFAULT_MAX_BYTES) -> Iterator[Locked]:
    """Open ``path``, take an exclusive ``flock`` on it and read it; released on exit.

    The file's real path must lie in its repository (:func:`airlint.paths.repository`); the
    folders from there down to the file, and the file itself, are opened with ``O_NOFOLLOW``
    (through ``dir_fd``), so a folder or the file swapped for a symlink meanwhile is not
    followed out. Another airlint that replaced the file meanwhile leaves this one holding a
    lock on a dead inode, so the lock is retaken until it is on the file the name holds. Only
    a regular file is opened (a FIFO would block forever) and at most ``max_bytes`` are read;
    OSError otherwise.
    """
    real = os.path.realpath(path)
    bound = repository(path)
    inside = relative(real, bound)
    if inside is None or inside == ".":
        raise Outside(errno.EXDEV, f"it leads to {real}, outside its repository {bound}")
    *folders, name = inside.split("/")
    folder_fd = _open_folders(bound, folders)
    try:
        while True:
            with open_regular(name, dir_fd=folder_fd, follow=False) as handle:
                _flock(handle.fileno())
                status = os.fstat(handle.fileno())
                current = os.stat(name, dir_fd=folder_fd, follow_symlinks=False)
                if (status.st_dev, status.st_ino) == (current.st_dev, current.st_ino):
                    data = read_capped(handle, max_bytes)
                    mode = stat.S_IMODE(status.st_mode)
                    yield Locked(path, data, mode, folder_fd, name, status, handle.fileno())
                    return
    finally:
        os.close(folder_fd)


def _open_folders(root: str, folders: list[str]) -> int:
    """The folder ``root/folders...`` opened, each part below ``root`` with ``O_NOFOLLOW``."""
    fd = os.open(root, _FOLDER)
    try:
        for folder in folders:
            below = os.open(folder, _FOLDER | _NOFOLLOW, dir_fd=fd)
            os.close(fd)
            fd = below
    except BaseException:
        os.close(fd)
        raise
    return fd


def _flock(fd: int) -> None:
    try:
        import fcntl  # noqa: PLC0415 (POSIX only)
    except ImportError:  # pragma: no cover - not on POSIX: no advisory lock
        return
    fcntl.flock(fd, fcntl.LOCK_EX)


def write_atomic(locked_file: Locked, data: bytes) -> None:
    """Replace the locked file's content by ``data``, or raise :class:`WriteError`.

    Everything goes through the folder and the file opened by :func:`locked`, never through a
    path. The file must still be the one read (same device and inode, not a symlink) and hold
    the bytes read under the lock (another writer is detected, just before the rename and,
    where names can be exchanged atomically, again just after it, the exchange then undone),
    be writable (its permission bits, not only ``access``, so that root respects them too) and
    have no other hard link (a new file would leave the other names with the old content).
    Owner, group, every mode bit (set-ID too) and the extended attributes are kept.
    """
    folder_fd, name, status = locked_file.folder_fd, locked_file.name, locked_file.status
    assert status is not None, "a Locked made by locked()"
    if not status.st_mode & 0o222 or not os.access(
        name, os.W_OK, dir_fd=folder_fd, follow_symlinks=False
    ):
        raise WriteError("the file is read-only")
    folder_status = os.fstat(folder_fd)
    if not folder_status.st_mode & 0o222 or not os.access(".", os.W_OK, dir_fd=folder_fd):
        raise WriteError("its folder is read-only")
    if status.st_nlink > 1:
        raise WriteError(
            f"the file has {status.st_nlink} hard links, and replacing it would leave the "
            "other names with the old content"
        )
    identity = (status.st_dev, status.st_ino)

    def same(current: str) -> None:
        try:
            with open_regular(current, dir_fd=folder_fd, follow=False) as handle:
                seen = os.fstat(handle.fileno())
                if (seen.st_dev, seen.st_ino) == identity and _holds(handle, locked_file.data):
                    return
        except OSError:
            pass
        raise WriteError("the file changed on disk while airlint was fixing it")

    try:
        writer.write_in(
            folder_fd,
            name,
            data,
            mode=stat.S_IMODE(status.st_mode),
            owner=status,
            attributes_of=locked_file.fd,
            before_rename=lambda: same(name),
            after_exchange=same,
        )
    except writer.TempFileError as error:
        raise WriteError(f"cannot create a temporary file: {error.strerror or error}") from None
    except OSError as error:
        raise WriteError(f"cannot write it: {error.strerror or error}") from None


def _holds(handle: BinaryIO, data: bytes) -> bool:
    """Whether what is left to read from ``handle`` is ``data``, read a piece at a time (not
    another copy of the file)."""
    position = 0
    while True:
        piece = handle.read(_COMPARED_BYTES)
        if not piece:
            return position == len(data)
        if not _same(data, position, piece, 0, len(piece)):
            return False
        position += len(piece)
