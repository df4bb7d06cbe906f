"""Every warning and error airlint reports on the corpus has a verdict in the ledger, no FALSE
one is reported any more, and no TRUE one has gone (see ``ledger.py`` and CONTRIBUTING.md).

Run with ``-s`` to see the precision per code and per severity; the test writes nothing
(``python tests/corpus/update_triage_docs.py`` puts the figures into docs/corpus-triage.md).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conftest import CORPUS
from tests.corpus.ledger import (
    LEDGER,
    Current,
    compare,
    current_findings,
    load_ledger,
    precision_tables,
)


def test_ledger_entries_are_well_formed() -> None:
    load_ledger()  # raises on a missing key, an unknown verdict or a duplicated entry


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_corpus_findings_match_the_verdict_ledger() -> None:
    if not CORPUS.is_dir():
        pytest.skip("the shared Paparazzi corpus is not present")
    if not any(LEDGER.glob("*.toml")):
        pytest.skip("the verdict ledger is empty")
    ledger = load_ledger()
    findings = current_findings(CORPUS)
    print("\n" + precision_tables(findings, ledger))
    problems = compare(findings, ledger).problems()
    assert not problems, f"{len(problems)} disagreements with the ledger:\n" + "\n".join(problems)


def test_compare_flags_each_kind_of_disagreement(tmp_path: Path) -> None:
    (tmp_path / "demo.toml").write_text(
        "\n".join(
            f'[[verdict]]\npath = "a.xml"\ncode = "{code}"\nline = {line}\ncolumn = 1\n'
            f'verdict = "{verdict}"\nreason = "r"\n'
            for code, line, verdict in [
                ("AL201", 1, "TRUE"),
                ("AL202", 2, "FALSE"),
                ("AL203", 3, "TRUE"),
                ("AL204", 4, "UNCLEAR"),
                ("AL205", 5, "FALSE"),
            ]
        )
    )
    ledger = load_ledger(tmp_path)
    findings = [
        Current("a.xml", "AL201", 1, 1, "error", "kept"),
        Current("a.xml", "AL202", 2, 1, "warning", "false, still there"),
        Current("a.xml", "AL205", 5, 1, "info", "false, demoted to info: fine"),
        Current("a.xml", "AL206", 6, 1, "warning", "new, unjudged"),
        Current("a.xml", "AL601", 7, 1, "info", "info needs no verdict"),
    ]
    result = compare(findings, ledger)
    assert [f.code for f in result.unjudged] == ["AL206"]
    assert [f.code for f, _ in result.false_reported] == ["AL202"]
    assert [v.code for v in result.true_lost] == ["AL203"]
    tables = precision_tables(findings, ledger)
    assert "| AL201 | 1 | 1 | 0 | 0 | 0 | 100% |" in tables
    assert "precision 50%" in tables  # 2 TRUE, 2 FALSE (and 1 UNCLEAR) in the ledger
