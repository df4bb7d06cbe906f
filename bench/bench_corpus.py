"""Benchmark ``airlint check`` against ``xmllint --noout`` on the same files, side by side.

Prints, for the shared Paparazzi corpus (``../shared/corpus/paparazzi``, relative to the project):

- the median wall time of ``airlint check`` and of ``xmllint --noout`` over the same file list,
  runs alternated, and their ratio (target: at most 1.5);
- the start-up cost of ``airlint check`` on one small airframe over ``python -c pass``
  (target: at most 100 ms), for an airframe without a mixing table and for one with a table
  (which needs numpy);
- airlint's peak memory on the whole corpus (target: at most 150 MB);
- the time for a tree of 10 copies of the corpus over the time for one (target: at most 11);
- apart from those cold runs, the corpus with a warm result cache.

Usage: ``python bench/bench_corpus.py [--runs N] [--jobs N]``. Needs ``xmllint`` (Debian package
``libxml2-utils``). The copies for the scaling run are made in a temporary folder.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT.parent / "shared" / "corpus" / "paparazzi" / "conf" / "airframes"
SMALL_PLAIN = ROOT / "fixtures" / "airframes" / "AL001_xml_not_well_formed_pass.xml"
SMALL_TABLE = ROOT / "fixtures" / "airframes" / "AL101_coef_count_pass.xml"


def wall(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - start


def alternate(commands: dict[str, list[str]], runs: int) -> dict[str, float]:
    """Median wall time of each command, the commands run in turn ``runs`` times."""
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(runs):
        for name, command in commands.items():
            times[name].append(wall(command))
    return {name: statistics.median(values) for name, values in times.items()}


def peak_memory_mb(command: list[str]) -> float:
    """Peak resident memory of a child process, in MB (ru_maxrss of the child)."""
    code = (
        "import resource, subprocess, sys;"
        "subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL);"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    out = subprocess.run([sys.executable, "-c", code, *command], capture_output=True, text=True)
    return int(out.stdout.strip() or 0) / 1024


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--jobs", type=int, default=None, help="airlint -j (default: its own)")
    args = parser.parse_args()
    if not CORPUS.is_dir():
        print(f"no corpus at {CORPUS}; nothing to measure")
        return 0
    xmllint = shutil.which("xmllint")
    if xmllint is None:
        print("xmllint not found (install libxml2-utils)")
        return 1
    files = sorted(str(path) for path in CORPUS.rglob("*.xml"))
    airlint = [sys.executable, "-m", "airlint", "check", "--no-cache", "--format", "concise"]
    if args.jobs is not None:
        airlint += ["-j", str(args.jobs)]
    print(f"machine: {os.cpu_count()} cores, Python {sys.version.split()[0]}, {len(files)} files")

    medians = alternate(
        {"airlint": airlint + files, "xmllint": [xmllint, "--noout", *files]}, args.runs
    )
    ratio = medians["airlint"] / medians["xmllint"]
    print(
        f"corpus: airlint {medians['airlint']:.3f} s, xmllint --noout {medians['xmllint']:.3f} s, "
        f"ratio {ratio:.2f} (target <= 1.5)"
    )

    serial = alternate({"airlint -j 1": airlint + ["-j", "1"] + files}, args.runs)["airlint -j 1"]
    print(f"corpus in one process (-j 1): {serial:.3f} s, ratio {serial / medians['xmllint']:.2f}")

    start_up = alternate(
        {
            "plain": airlint + [str(SMALL_PLAIN)],
            "table": airlint + [str(SMALL_TABLE)],
            "python": [sys.executable, "-c", "pass"],
        },
        args.runs * 2,
    )
    for name, what in (("plain", "without a mixing table"), ("table", "with a mixing table")):
        overhead = (start_up[name] - start_up["python"]) * 1000
        print(
            f"one small airframe {what}: {overhead:.0f} ms over python -c pass (target <= 100 ms)"
        )

    memory = peak_memory_mb(airlint + ["-j", "1"] + files)
    print(f"peak memory on the corpus, one process: {memory:.0f} MB (target <= 150 MB)")

    with tempfile.TemporaryDirectory() as folder:
        cached = [arg for arg in airlint if arg != "--no-cache"]
        os.environ["AIRLINT_CACHE_DIR"] = str(Path(folder) / "cache")
        wall(cached + files)  # fill the cache
        warm = alternate({"warm": cached + files}, args.runs)["warm"]
        print(
            f"corpus with a warm cache: {warm:.3f} s, ratio {warm / medians['xmllint']:.2f} "
            "(reported apart: the targets are for cold runs)"
        )

    with tempfile.TemporaryDirectory() as folder:
        tree = Path(folder)
        for copy in range(10):
            shutil.copytree(CORPUS, tree / f"copy{copy}")
        scaled = alternate(
            {"one": airlint + [str(tree / "copy0")], "ten": airlint + [str(tree)]},
            max(3, args.runs // 2),
        )
        print(f"10 copies / 1 copy: {scaled['ten'] / scaled['one']:.2f} (target <= 11)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
