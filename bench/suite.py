"""Measure the test suite as README.md states it: how many tests, and how long they take.

    python bench/suite.py                 # measure the whole suite and the fast loop, print
    python bench/suite.py --only fast     # measure one of them (``full`` or ``fast``)
    python bench/suite.py --write         # and write the figures into README.md

Each run is ``python -m pytest`` (the whole suite, one process) or ``python -m pytest -m "not
slow" -n 2`` (the fast loop, two processes), timed by the wall clock, once, from the project
root, with bytecode written. The README states what the last measurement found, dated, with the
machine's cores, the Python version and the load average when it began (other work on the
machine slows the suite down); a figure that was not measured again keeps its own date.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
START, END = "<!-- suite:start -->", "<!-- suite:end -->"
RUNS = {
    "full": ("the whole suite", "python -m pytest", []),
    "fast": ("the fast loop", 'python -m pytest -m "not slow" -n 2', ["-m", "not slow", "-n", "2"]),
}


@dataclass
class Measured:
    """One run of the suite: what pytest reported, how long it took, and where and when."""

    run: str
    passed: int
    skipped: int
    failed: int
    seconds: float
    date: str
    cores: int
    python: str
    load: float

    def sentence(self) -> str:
        label, command, _ = RUNS[self.run]
        tests = self.passed + self.skipped + self.failed
        failed = f", {self.failed} failed" if self.failed else ""
        return (
            f"- {label}, `{command}`: {tests} tests ({self.passed} passed, {self.skipped} "
            f"skipped{failed}) in {_duration(self.seconds)}, measured {self.date} on {self.cores} "
            f"cores, Python {self.python}, load average {self.load:.1f} at the start"
        )


LINE = re.compile(
    r"- (?P<label>[^,]+), `(?P<command>[^`]+)`: (?P<tests>\d+) tests \((?P<passed>\d+) passed, "
    r"(?P<skipped>\d+) skipped(?:, (?P<failed>\d+) failed)?\) in (?P<duration>[^,]+), measured "
    r"(?P<date>\d{4}-\d\d-\d\d) on (?P<cores>\d+) cores, Python (?P<python>\S+), load average "
    r"(?P<load>[\d.]+) at the start"
)


def _duration(seconds: float) -> str:
    minutes, rest = divmod(round(seconds), 60)
    return f"{minutes} min {rest} s" if minutes else f"{rest} s"


def _seconds(duration: str) -> float:
    found = re.fullmatch(r"(?:(\d+) min )?(\d+) s", duration)
    if found is None:
        raise ValueError(f"not a duration: {duration!r}")
    return int(found.group(1) or 0) * 60 + int(found.group(2))


def parse(block: str) -> dict[str, Measured]:
    """The runs a README block states, by name; ValueError when a line is not one."""
    found: dict[str, Measured] = {}
    for line in block.strip().splitlines():
        match = LINE.fullmatch(line)
        run = next(
            (n for n, (label, _, _) in RUNS.items() if match and label == match["label"]), None
        )
        if match is None or run is None or match["command"] != RUNS[run][1]:
            raise ValueError(f"not a line bench/suite.py writes: {line!r}")
        measured = Measured(
            run,
            int(match["passed"]),
            int(match["skipped"]),
            int(match["failed"] or 0),
            _seconds(match["duration"]),
            match["date"],
            int(match["cores"]),
            match["python"],
            float(match["load"]),
        )
        if int(match["tests"]) != measured.passed + measured.skipped + measured.failed:
            raise ValueError(f"the counts do not add up: {line!r}")
        found[run] = measured
    return found


def render(runs: dict[str, Measured]) -> str:
    return "\n".join(runs[name].sentence() for name in RUNS if name in runs)


def readme_block(text: str) -> str:
    """What README.md holds between the suite markers."""
    start, end = text.index(START) + len(START), text.index(END)
    return text[start:end].strip("\n")


def measure(run: str) -> Measured:
    _, _, arguments = RUNS[run]
    env = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}
    scratch = tempfile.mkdtemp(prefix="airlint-suite-")  # pytest's own, not shared with others
    load = os.getloadavg()[0]
    began = time.monotonic()
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            *arguments,
            "--basetemp",
            os.path.join(scratch, "t"),
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    seconds = time.monotonic() - began
    subprocess.run(["rm", "-rf", scratch], check=False)
    summary = done.stdout.strip().splitlines()[-1] if done.stdout.strip() else ""

    def count(word: str) -> int:
        found = re.search(rf"(\d+) {word}", summary)
        return int(found.group(1)) if found else 0

    if count("failed") or count("error"):
        print(done.stdout[-4000:], file=sys.stderr)
    if not count("passed"):
        raise SystemExit(f"pytest reported no passed test: {summary!r}\n{done.stderr[-2000:]}")
    return Measured(
        run,
        count("passed"),
        count("skipped"),
        count("failed") + count("error"),
        seconds,
        datetime.datetime.now(datetime.timezone.utc).date().isoformat(),
        os.cpu_count() or 1,
        platform.python_version(),
        load,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", choices=sorted(RUNS), help="measure only this run")
    parser.add_argument("--write", action="store_true", help="write the figures into README.md")
    args = parser.parse_args(argv)
    text = README.read_text(encoding="utf-8")
    runs = parse(readme_block(text))
    for name in [args.only] if args.only else list(RUNS):
        runs[name] = measure(name)
        print(runs[name].sentence(), flush=True)
    if args.write:
        block = render(runs)
        start, end = text.index(START) + len(START), text.index(END)
        README.write_text(text[:start] + "\n" + block + "\n" + text[end:], encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
