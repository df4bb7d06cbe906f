"""The fixer's bookkeeping is linear in the fixes: its indexed lookups give exactly what a
plain walk over every edit, piece and finding gives.

The walks below are the straightforward definitions (what the fixer did before it indexed
them); hypothesis draws edits, pieces and findings, and both must agree on every one.
"""

from __future__ import annotations

from collections.abc import Sequence

from hypothesis import given
from hypothesis import strategies as st

from airlint.findings import Applicability, Edit, Finding, Fix, Severity
from airlint.fixes.loop import _choose, _conflict, _well_formed
from airlint.fixes.pieces import Mapper, Pieces, splice
from airlint.fixes.verification import _NUMBER_RE, _overlaps, unannounced

# --- the plain walks ----------------------------------------------------------------------------


def walk_map(edits: Sequence[Edit], offset: int, at_end: bool) -> int:
    delta = 0
    for edit in edits:
        if offset < edit.start or (at_end and offset == edit.start):
            break
        if offset < edit.end or (at_end and offset == edit.end):
            return edit.start + delta + (len(edit.content) if at_end else 0)
        delta += len(edit.content) - (edit.end - edit.start)
    return offset + delta


def walk_original_offset(pieces: Pieces, offset: int, at_end: bool) -> int:
    position, before = 0, 0
    for index, piece in enumerate(pieces.pieces):
        size = pieces._size(piece)
        inside = position <= offset < position + size or (at_end and offset == position + size)
        if isinstance(piece, tuple):
            if inside:
                return piece[0] + offset - position
            before = piece[1]
        elif inside:
            if not at_end:
                return before
            after = (p for p in pieces.pieces[index + 1 :] if isinstance(p, tuple))
            return next(after, (pieces.length, pieces.length))[0]
        position += size
    return before


def walk_apply(current: bytes, edits: Sequence[Edit]) -> bytes:
    return splice(current, edits)


def walk_unannounced(
    before: Sequence[Finding], after: Sequence[Finding], edits: Sequence[Edit], allowed: set[str]
) -> list[Finding]:
    left = list(range(len(before)))
    new, unmatched = [], []
    for finding in after:
        match = next(
            (
                key
                for key in left
                if before[key].code == finding.code
                and _overlaps(
                    finding,
                    walk_map(edits, before[key].start, False),
                    walk_map(edits, before[key].end, True),
                )
            ),
            None,
        )
        if match is None:
            unmatched.append(finding)
        else:
            left.remove(match)
    for finding in unmatched:
        shape = _NUMBER_RE.sub("#", finding.message)
        match = next(
            (
                key
                for key in left
                if before[key].code == finding.code
                and _NUMBER_RE.sub("#", before[key].message) == shape
            ),
            None,
        )
        if match is not None:
            left.remove(match)
        elif finding.code not in allowed and finding.severity >= Severity.WARNING:
            new.append(finding)
    return new


def walk_choose(findings: Sequence[Finding], applicability: str) -> dict[Fix, list[Finding]]:
    accepted: dict[Fix, list[Finding]] = {}
    taken: list[Edit] = []
    for finding in findings:
        fix = finding.fix
        if fix is None or not fix.edits or fix.applicability != applicability:
            continue
        if fix in accepted:
            accepted[fix].append(finding)
            continue
        if not _well_formed(fix.edits) or any(_conflict(a, b) for a in fix.edits for b in taken):
            continue
        accepted[fix] = [finding]
        taken.extend(fix.edits)
    return accepted


# --- what hypothesis draws ----------------------------------------------------------------------


@st.composite
def sorted_edits(draw: st.DrawFn, length: int) -> list[Edit]:
    """Sorted, well-formed edits of ``length`` bytes: insertions, deletions, replacements,
    touching each other or not."""
    cuts = sorted(draw(st.lists(st.integers(0, length), max_size=12)))
    edits, cursor = [], 0
    for start, end in zip(cuts[::2], cuts[1::2]):
        if start < cursor:
            continue
        content = draw(st.sampled_from([b"", b"x", b"yz", b"0123"]))
        if start == end and not content:
            continue
        edits.append(Edit(start, end, content))
        cursor = end if end > start else end + 1
    return edits


def finding(code: str, start: int, end: int, message: str, severity: Severity) -> Finding:
    return Finding("a.xml", code, "name", severity, message, start, end, 1, 1, 1, 1)


@st.composite
def findings(draw: st.DrawFn, length: int) -> list[Finding]:
    drawn = []
    for _ in range(draw(st.integers(0, 10))):
        start = draw(st.integers(0, length))
        end = draw(st.integers(start, min(length, start + 6)))
        drawn.append(
            finding(
                draw(st.sampled_from(["AL107", "AL204", "AL501"])),
                start,
                end,
                draw(st.sampled_from(["a 1", "a 2", "b"])),
                draw(st.sampled_from([Severity.INFO, Severity.WARNING, Severity.ERROR])),
            )
        )
    return drawn


# --- the properties -----------------------------------------------------------------------------

LENGTH = 40
APPLICABILITIES: list[Applicability] = ["safe", "unsafe"]


@given(sorted_edits(LENGTH), st.integers(0, LENGTH + 2), st.booleans())
def test_offsets_map_as_the_walk_maps_them(edits: list[Edit], offset: int, at_end: bool) -> None:
    assert Mapper(edits)(offset, at_end) == walk_map(edits, offset, at_end)


@given(st.data())
def test_pieces_apply_and_trace_offsets_as_the_walk_does(data: st.DataObject) -> None:
    original = bytes(range(65, 65 + LENGTH))
    current, pieces = original, Pieces(len(original))
    for _ in range(data.draw(st.integers(1, 4))):
        edits = data.draw(sorted_edits(len(current)))
        pieces, current = pieces.apply(edits), walk_apply(current, edits)
        assert splice(original, pieces.changes(original)) == current
        for offset in range(len(current) + 2):
            for at_end in (False, True):
                expected = walk_original_offset(pieces, offset, at_end)
                assert pieces.original_offset(offset, at_end) == expected


@given(st.data())
def test_findings_are_matched_as_the_walk_matches_them(data: st.DataObject) -> None:
    edits = data.draw(sorted_edits(LENGTH))
    before = data.draw(findings(LENGTH))
    after = data.draw(findings(LENGTH + 10))
    allowed = data.draw(st.sets(st.sampled_from(["AL107", "AL204"])))
    expected = walk_unannounced(before, after, edits, allowed)
    assert unannounced(before, after, edits, allowed) == expected


@given(st.data())
def test_fixes_are_chosen_as_the_walk_chooses_them(data: st.DataObject) -> None:
    drawn = []
    for index in range(data.draw(st.integers(0, 12))):
        edits = data.draw(
            st.lists(st.tuples(st.integers(0, LENGTH), st.integers(0, 4)), max_size=3)
        )
        fix = Fix(
            data.draw(st.sampled_from(APPLICABILITIES)),
            f"fix {index}",
            tuple(
                Edit(start, start + size, b"z" * data.draw(st.integers(0, 2)))
                for start, size in edits
            ),
        )
        drawn.append(
            Finding("a.xml", "AL107", "name", Severity.WARNING, "m", 0, 1, 1, 1, 1, 1, fix)
        )
        if data.draw(st.booleans()):
            drawn.append(drawn[-1])  # one fix claimed by two findings
    for applicability in ("safe", "unsafe"):
        assert _choose(drawn, applicability) == walk_choose(drawn, applicability)


def test_many_fixes_in_one_file_are_matched_in_linear_steps() -> None:
    """Thousands of findings of one code, as a fix of every duplicate leaves them: each moved
    finding is explained by its own old one, and a new one is still caught."""
    before = [
        finding("AL107", 10 * i, 10 * i + 3, f"dup {i}", Severity.WARNING) for i in range(2000)
    ]
    edits = [Edit(10 * i, 10 * i + 1, b"") for i in range(0, 2000, 2)]  # one byte less each
    mapped = Mapper(edits)
    after = [
        finding("AL107", mapped(f.start, False), mapped(f.end, True), f.message, f.severity)
        for f in before
    ]
    assert unannounced(before, after, edits, set()) == []
    assert unannounced(
        before, [*after, finding("AL107", 5, 6, "new", Severity.ERROR)], edits, set()
    )
