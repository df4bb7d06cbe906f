"""Benchmark ``airlint check`` against ``xmllint --noout`` on the same files, side by side.

Prints the figures of the performance table (README, "Performance"), cold runs (``--no-cache``):

- the wall and CPU time of ``airlint check`` and of ``xmllint --noout`` over the same file list,
  runs alternated (medians), and their ratios (target: CPU at most 8x);
- the cost of ``airlint check FILE`` over ``python -c pass`` for one airframe with a mixing
  table and one without (reported, no target), run in a folder of
  their own with no configuration, as in a Paparazzi checkout (a ``pyproject.toml`` with a
  ``[tool.airlint]`` table adds the TOML parser, about 3 ms), and apart from those, the same
  two in a whole Paparazzi tree, whose DOCTYPE's DTD is read and proved, as a pre-commit hook
  there checks them (target: the one with a table, which imports numpy, at most +150 ms);
- the default ``-j`` on one folder of about 100 files against ``-j 1`` (never slower);
- apart from those, ``fix --diff`` over the same files with the default ``-j`` and ``-j 1``;
- airlint's peak memory on the whole corpus in one process (target: at most 60 MB);
- apart from those, the corpus with a warm result cache.

Usage: ``python bench/bench_corpus.py [--runs N] [--quick]``. ``--quick`` (what the test suite
runs) takes one run over a few files. ``xmllint`` comes from the Debian package
``libxml2-utils``; where it is absent its column is skipped, with a message.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "fixtures" / "airframes"
CORPUS = ROOT.parent / "shared" / "corpus" / "paparazzi" / "conf" / "airframes"
SMALL_PLAIN = ROOT / "fixtures" / "airframes" / "AL001_xml_not_well_formed_pass.xml"
SMALL_TABLE = ROOT / "fixtures" / "airframes" / "AL101_coef_count_pass.xml"
SMALL_WITH_DTD = ROOT / "fixtures" / "airframes" / "AL006_dtd_rejects_v6_pass.xml"
DTD = ROOT / "fixtures" / "airframes" / "dtd" / "v6" / "airframe.dtd"


def wall(command: list[str], cwd: str | None = None) -> tuple[float, float]:
    """Wall and CPU (user + system, of the child) seconds of one run of ``command``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        command, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False
    )
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return elapsed, cpu


def alternate(
    commands: dict[str, list[str]], runs: int, cwd: str | None = None
) -> dict[str, tuple[float, float]]:
    """Median wall and CPU time of each command, the commands run in turn ``runs`` times."""
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in commands}
    for _ in range(runs):
        for name, command in commands.items():
            times[name].append(wall(command, cwd))
    return {
        name: (statistics.median(w for w, _ in values), statistics.median(c for _, c in values))
        for name, values in times.items()
    }


def peak_memory_mb(command: list[str]) -> float:
    """Peak resident memory of a child process, in MB (ru_maxrss of the child)."""
    code = (
        "import resource, subprocess, sys;"
        "subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL);"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    out = subprocess.run([sys.executable, "-c", code, *command], capture_output=True, text=True)
    return int(out.stdout.strip() or 0) / 1024


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n", 1)[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="one run over a few files")
    args = parser.parse_args(argv)
    runs = 1 if args.quick else args.runs
    if CORPUS.is_dir():
        files = sorted(str(path) for path in CORPUS.rglob("*.xml"))
        folder = CORPUS / "obsolete"
    else:
        print(f"no corpus at {CORPUS}; measuring the fixtures instead")
        files = sorted(str(path) for path in FIXTURES.glob("*.xml"))
        folder = FIXTURES
    if args.quick:
        files = files[:20]
    xmllint = shutil.which("xmllint")
    if xmllint is None:
        print("xmllint not found (install libxml2-utils): its column is skipped")
    airlint = [sys.executable, "-m", "airlint", "check", "--no-cache", "--format", "concise"]
    print(
        f"machine: {os.cpu_count()} cores, {platform.machine()}, Python "
        f"{sys.version.split()[0]}, {len(files)} files, {time.strftime('%Y-%m-%d')}"
    )

    commands = {"airlint": airlint + files, "airlint -j 1": [*airlint, "-j", "1", *files]}
    if xmllint is not None:
        commands["xmllint"] = [xmllint, "--noout", *files]
    medians = alternate(commands, runs)
    print(f"{'files':34} {'wall s':>8} {'CPU s':>8} {'wall x':>7} {'CPU x':>7}")
    base = medians.get("xmllint")
    for name, (elapsed, cpu) in medians.items():
        ratios = (
            f"{elapsed / base[0]:7.2f} {cpu / max(base[1], 1e-6):7.2f}"
            if base
            else f"{'-':>7} {'-':>7}"
        )
        print(f"{name:34} {elapsed:8.3f} {cpu:8.3f} {ratios}")
    print("  target: airlint CPU <= 8x xmllint's")

    with tempfile.TemporaryDirectory() as alone:  # as in a Paparazzi checkout: no pyproject
        for small in (SMALL_PLAIN, SMALL_TABLE):
            shutil.copyfile(small, Path(alone) / small.name)
        tree = Path(alone) / "paparazzi"  # a whole tree: the DOCTYPE's DTD is read and proved
        for part in ("conf/airframes", "conf/modules", "sw"):
            (tree / part).mkdir(parents=True)
        shutil.copyfile(DTD, tree / "conf" / "airframes" / "airframe.dtd")
        text = SMALL_WITH_DTD.read_text(encoding="utf-8")
        in_tree = tree / "conf" / "airframes" / "with_dtd.xml"
        in_tree.write_text(text.replace("dtd/v6/airframe.dtd", "airframe.dtd"), encoding="utf-8")
        declaration, table = SMALL_TABLE.read_text(encoding="utf-8").split("\n", 1)
        table_in_tree = tree / "conf" / "airframes" / "table.xml"
        doctype = '<!DOCTYPE airframe SYSTEM "airframe.dtd">'  # the DTD accepts the sample
        table_in_tree.write_text(f"{declaration}\n{doctype}\n{table}", encoding="utf-8")
        start_up = alternate(
            {
                "plain": [*airlint, SMALL_PLAIN.name],
                "table": [*airlint, SMALL_TABLE.name],
                "tree": [*airlint, str(in_tree)],
                "tree_table": [*airlint, str(table_in_tree)],
                "python": [sys.executable, "-c", "pass"],
            },
            runs * 4,
            cwd=alone,
        )
    for name, what, target in (
        ("table", "one airframe with a mixing table", "(no target)"),
        ("plain", "one airframe without a mixing table", "(no target)"),
        ("tree", "one without a table in a Paparazzi tree, its DTD proved", "(no target)"),
        ("tree_table", "one with a table in a Paparazzi tree (numpy)", "(target <= +150 ms)"),
    ):
        overhead = (start_up[name][0] - start_up["python"][0]) * 1000
        print(f"{what}: +{overhead:.0f} ms over python -c pass {target}")

    count = len(list(folder.rglob("*.xml")))
    pool = alternate(
        {"default": [*airlint, str(folder)], "one": [*airlint, "-j", "1", str(folder)]}, runs
    )
    print(
        f"default -j on a {count}-file folder: {pool['default'][0]:.3f} s, -j 1: "
        f"{pool['one'][0]:.3f} s (target: never slower than -j 1)"
    )

    fixing = [sys.executable, "-m", "airlint", "fix", "--diff", "--unsafe-fixes", "--no-cache"]
    fixes = alternate({"default": fixing + files, "one": [*fixing, "-j", "1", *files]}, runs)
    print(
        f"fix --diff --unsafe-fixes over the files: default -j {fixes['default'][0]:.3f} s, "
        f"-j 1 {fixes['one'][0]:.3f} s (reported apart: no target)"
    )

    memory = peak_memory_mb([*airlint, "-j", "1", *files])
    print(f"peak memory, one process: {memory:.0f} MB (target <= 60 MB)")

    with tempfile.TemporaryDirectory() as cache:
        cached = [arg for arg in airlint if arg != "--no-cache"]
        os.environ["AIRLINT_CACHE_DIR"] = str(Path(cache) / "cache")
        wall(cached + files)  # fill the cache
        warm = alternate({"warm": cached + files}, runs)["warm"][0]
        print(f"with a warm cache: {warm:.3f} s (reported apart: the targets are for cold runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
