"""Write the verdict ledger's figures into docs/corpus-triage.md, between its markers.

    python tests/corpus/update_triage_docs.py [--check]

Runs ``airlint check`` over the shared corpus (``../shared/corpus`` beside the repository),
compares it with ``tests/corpus/verdicts/*.toml`` and replaces what lies between
``<!-- ledger:start -->`` and ``<!-- ledger:end -->``. ``--check`` writes nothing and exits 1
when the page is out of date.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.corpus.ledger import current_findings, load_ledger, precision_tables  # noqa: E402

PAGE = ROOT / "docs" / "corpus-triage.md"
CORPUS = ROOT.parent / "shared" / "corpus" / "paparazzi" / "conf" / "airframes"
START, END = "<!-- ledger:start -->", "<!-- ledger:end -->"


def updated(page: str, figures: str) -> str:
    before, start, rest = page.partition(START)
    _, end, after = rest.partition(END)
    if not start or not end:
        raise SystemExit(f"{PAGE}: the markers {START} and {END} are missing")
    return f"{before}{START}\n{figures}{END}{after}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 when the page is stale")
    args = parser.parse_args(argv)
    if not CORPUS.is_dir():
        print(f"{CORPUS}: the shared corpus is not there", file=sys.stderr)
        return 2
    page = PAGE.read_text(encoding="utf-8")
    new = updated(page, precision_tables(current_findings(CORPUS), load_ledger()))
    if args.check:
        return 0 if new == page else 1
    PAGE.write_text(new, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
