"""Time the single-entry repair search on broken tables and print the figures per table.

Every preset's table under every normalization, with one entry negated or zeroed (what a sign
typo or a lost value does), is a broken table; ``airlint.analysis.repairs.search`` looks for the
entries whose change makes it fit a layout again. The script prints, per preset and over all
tables, the median and the largest CPU time of one search (target: at most 50 ms a table), and
how many candidates a table has, pass the screen and are repairs::

    python bench/bench_repairs.py            # every broken table (about 800)
    python bench/bench_repairs.py --every 10 # one in ten

No figure is asserted: tests/test_repair_properties.py checks that the search finds what
reading every candidate back in full finds.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the command runs it (airlint.cli)

from airlint.analysis import repairs
from airlint.math import mixmath
from airlint.math.conventions import NORMALIZATIONS
from airlint.math.geometry import PRESETS

SCALE = 256
TARGET_MS = 50.0


def broken_tables() -> list[tuple[str, list[list[int]]]]:
    """``(preset, columns)`` for every preset, normalization, entry and typo (negated, zeroed)."""
    tables = []
    for name in sorted(PRESETS):
        for normalization in NORMALIZATIONS:
            table = mixmath.table_for(PRESETS[name].geometry, normalization, SCALE)
            columns = [list(column) for column in table.columns]
            for column in range(4):
                for index, value in enumerate(columns[column]):
                    for typo in sorted({-value, 0} - {value}):
                        broken = [list(c) for c in columns]
                        broken[column][index] = typo
                        tables.append((name, broken))
    return tables


def cpu_ms(columns: list[list[int]]) -> tuple[float, int]:
    """The CPU milliseconds of one search, and the repairs it found."""
    start = time.process_time()
    found = repairs.search(columns, SCALE)
    return (time.process_time() - start) * 1e3, len(found)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--every", type=int, default=1, help="time one broken table in N")
    args = parser.parse_args(argv)
    tables = broken_tables()[:: max(1, args.every)]
    print(
        f"machine: {os.cpu_count()} cores, {platform.machine()}, Python "
        f"{sys.version.split()[0]}, {len(tables)} broken tables, {time.strftime('%Y-%m-%d')}"
    )
    cpu_ms(tables[0][1])  # warm: numpy loaded, first calls made
    times: dict[str, list[float]] = {}
    counts: dict[str, list[tuple[int, int, int]]] = {}
    for name, columns in tables:
        elapsed, found = cpu_ms(columns)
        candidates = repairs._candidates(columns, SCALE)
        screened = sum(repairs._screened(columns, candidates))
        times.setdefault(name, []).append(elapsed)
        counts.setdefault(name, []).append((len(candidates), screened, found))
    print(
        f"{'preset':10} {'tables':>6} {'median ms':>10} {'max ms':>8} "
        f"{'candidates':>10} {'screened':>8} {'repairs':>7}"
    )
    for name, values in times.items():
        mean = [statistics.mean(c[k] for c in counts[name]) for k in range(3)]
        print(
            f"{name:10} {len(values):6} {statistics.median(values):10.1f} {max(values):8.1f} "
            f"{mean[0]:10.1f} {mean[1]:8.1f} {mean[2]:7.1f}"
        )
    every = [t for values in times.values() for t in values]
    median, top = statistics.median(every), max(every)
    print(
        f"all tables: median {median:.1f} ms, max {top:.1f} ms a table "
        f"(target: at most {TARGET_MS:.0f} ms; max/target {top / TARGET_MS:.2f})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
