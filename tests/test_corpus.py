"""``airlint check`` over the whole shared Paparazzi corpus: no crash, no unreadable path."""

from __future__ import annotations

import json
from collections import Counter

import pytest

from tests.conftest import CORPUS, corpus_files, run_cli


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_check_whole_corpus(capsys: pytest.CaptureFixture[str]) -> None:
    files = corpus_files()
    status, out, err = run_cli(capsys, "check", "--format", "json", str(CORPUS))
    assert status in (0, 1), err
    assert "Traceback" not in err
    result = json.loads(out)
    assert result["files_checked"] + result["files_skipped"] == len(
        [f for f in files if f.suffix == ".xml"]
    )
    counts = Counter(f"{f['code']} {f['name']} [{f['severity']}]" for f in result["findings"])
    print(
        f"\n{result['files_checked']} corpus airframes checked, {result['files_skipped']} skipped"
    )
    for rule, count in sorted(counts.items()):
        print(f"  {count:5d}  {rule}")
