"""Peak memory of ``airlint check`` over 1x, 4x and 16x the corpus, and the CPU of its parent.

The corpus folder is named once, four times and sixteen times on one command line (each
naming is linted again, as a distinct run's worth of files). A run that keeps only what its
summary needs stays near the same peak at every scale; one that keeps each file's results
until the end grows with the input. For each output format and worker count this prints the
peak resident memory of the calling process and of its largest worker (``ru_maxrss``), and
the CPU seconds the calling process spent itself (with workers: its share of the pool's
overhead besides reading and reporting). No figure is asserted.

Usage: ``python bench/bench_memory.py [--scales 1,4,16] [--formats text,json] [--jobs 0,1]``
(``--jobs 0``: the default worker count). ``--quick`` (what the test suite runs) measures the
fixtures at 1x and 2x.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "fixtures" / "airframes"
CORPUS = ROOT.parent / "shared" / "corpus" / "paparazzi" / "conf" / "airframes"

DRIVER = """
import json, os, resource, sys
from airlint.cli import main
form, jobs, times, folder = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
report = sys.stdout
sys.stdout = open(os.devnull, "w")
arguments = ["check", "--no-cache", "--format", form, *(["-j", jobs] if jobs != "0" else [])]
main([*arguments, *[folder] * times])
me = resource.getrusage(resource.RUSAGE_SELF)
workers = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps([me.ru_maxrss, workers.ru_maxrss, me.ru_utime + me.ru_stime]), file=report)
"""


def measure(form: str, jobs: str, times: int, folder: Path) -> tuple[float, float, float]:
    """Peak RSS of the parent and of its largest worker (MiB), and the parent's CPU seconds."""
    done = subprocess.run(
        [sys.executable, "-c", DRIVER, form, jobs, str(times), str(folder)],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "CI": "1"},  # no progress bar
    )
    parent, worker, cpu = json.loads(done.stdout.splitlines()[-1])
    return parent / 1024, worker / 1024, cpu


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n", 1)[0])
    parser.add_argument("--scales", default="1,4,16")
    parser.add_argument("--formats", default="text,json")
    parser.add_argument("--jobs", default="0,1", help="worker counts; 0 is the default")
    parser.add_argument("--quick", action="store_true", help="the fixtures at 1x and 2x")
    args = parser.parse_args(argv)
    folder = CORPUS if CORPUS.is_dir() and not args.quick else FIXTURES
    scales = [1, 2] if args.quick else [int(scale) for scale in args.scales.split(",")]
    files = sum(1 for _ in folder.rglob("*.xml"))
    size = sum(path.stat().st_size for path in folder.rglob("*.xml")) / 1e6
    print(
        f"machine: {os.cpu_count()} cores, {platform.machine()}, Python "
        f"{sys.version.split()[0]}, {time.strftime('%Y-%m-%d')}; {folder.name}: {files} "
        f"files, {size:.1f} MB"
    )
    print(f"{'format':8} {'-j':>3} {'scale':>5} {'parent MiB':>11} {'worker MiB':>11} {'CPU s':>7}")
    for form in args.formats.split(","):
        for jobs in args.jobs.split(","):
            for times in scales:
                parent, worker, cpu = measure(form, jobs, times, folder)
                shown = "def" if jobs == "0" else jobs
                print(f"{form:8} {shown:>3} {times:>4}x {parent:11.1f} {worker:11.1f} {cpu:7.2f}")
    print("  target: the peak stays that of the largest file, not of the whole run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
