"""Start-up budget: what one ``airlint`` command costs over ``python -c pass``, side by side
for this checkout and, with ``--against REV``, another commit.

A pre-commit hook or an editor runs airlint on one file at a time, so its start-up is what such
a user feels. The cases, each in a folder of its own with no configuration:

- ``airlint -V``;
- ``check`` of one airframe without a mixing table, and of one with a table (which loads the
  mixing math and numpy);
- ``check`` of one airframe in a whole Paparazzi tree, its DOCTYPE's DTD read and proved,
  without a table and with one (numpy imported);
- and, as floors of that last case, ``import numpy`` alone; numpy with the standard library
  modules that the check imports; and those with as many data classes made as the check makes,
  of the same shapes (fields, defaults, ``frozen``): what it costs before any of airlint's
  own code runs, on this Python.

Runs are alternated between the commands and the checkouts, and medians printed, with the
number of modules each command imports. Budget: one airframe in a Paparazzi tree, with numpy,
the standard library and the DTD, at most +150 ms over ``python -c pass``: the case with a
table, since the one without does not import numpy. Nothing is asserted; the test suite runs
``--quick``.

Usage: ``python bench/bench_startup.py [--runs N] [--against REV] [--quick]``. The other
commit is checked out in a temporary git worktree and run from its ``src`` with this
interpreter, so its dependencies must be installed here too.
"""

from __future__ import annotations

import argparse
import ast
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "fixtures" / "airframes"
PLAIN = FIXTURES / "AL001_xml_not_well_formed_pass.xml"
TABLE = FIXTURES / "AL101_coef_count_pass.xml"
WITH_DTD = FIXTURES / "AL006_dtd_rejects_v6_pass.xml"
DTD = FIXTURES / "dtd" / "v6" / "airframe.dtd"
BUDGET_MS = {"tree_table": 150.0}
CASES = {
    "version": "airlint -V",
    "plain": "check, one airframe without a table",
    "table": "check, one airframe with a table",
    "tree": "check, one in a Paparazzi tree, DTD proved",
    "tree_table": "the same with a table (numpy)",
    "numpy": "floor: import numpy",
    "stdlib": "floor: numpy and its standard library",
    "classes": "floor: and as many data classes, made",
}
COUNT_MODULES = (
    "import atexit, sys; atexit.register(lambda: print(len(sys.modules), file=sys.stderr))"
)


def _lay_out(folder: Path) -> dict[str, list[str]]:
    """Copy the sample airframes into ``folder``; the airlint arguments of each case."""
    for small in (PLAIN, TABLE):
        shutil.copyfile(small, folder / small.name)
    airframes = folder / "paparazzi" / "conf" / "airframes"
    airframes.mkdir(parents=True)
    (folder / "paparazzi" / "conf" / "modules").mkdir()
    (folder / "paparazzi" / "sw").mkdir()
    shutil.copyfile(DTD, airframes / "airframe.dtd")
    text = WITH_DTD.read_text(encoding="utf-8").replace("dtd/v6/airframe.dtd", "airframe.dtd")
    (airframes / "with_dtd.xml").write_text(text, encoding="utf-8")
    declaration, table = TABLE.read_text(encoding="utf-8").split("\n", 1)
    doctype = '<!DOCTYPE airframe SYSTEM "airframe.dtd">'  # the DTD accepts the table sample
    (airframes / "table.xml").write_text(f"{declaration}\n{doctype}\n{table}", encoding="utf-8")
    check = ["check", "--no-cache", "--format", "concise"]
    return {
        "version": ["-V"],
        "plain": [*check, PLAIN.name],
        "table": [*check, TABLE.name],
        "tree": [*check, str(airframes / "with_dtd.xml")],
        "tree_table": [*check, str(airframes / "table.xml")],
    }


def _floors(
    cases: dict[str, list[str]], cwd: Path, env: dict[str, str]
) -> tuple[dict[str, str], int]:
    """Python code that does what the table-in-a-tree check cannot do without: import numpy;
    numpy and the standard library modules that check ends with; and those, making as many
    data classes of the same shapes as the check ends with. Also how many data classes."""
    code = (
        "import sys; from airlint.cli import run; "
        f"sys.argv = ['airlint', *{cases['tree_table']!r}]\n"
        "try: run()\nexcept SystemExit: pass\n"
        "import dataclasses\n"
        "shapes = [\n"
        "    (c.__dataclass_params__.frozen, [f.default is not dataclasses.MISSING\n"
        "     or f.default_factory is not dataclasses.MISSING for f in dataclasses.fields(c)])\n"
        "    for name, m in list(sys.modules.items()) if name.startswith('airlint')\n"
        "    for c in vars(m).values()\n"
        "    if isinstance(c, type) and c.__module__ == name and dataclasses.is_dataclass(c)\n"
        "]\n"
        "print(repr(shapes), file=sys.stderr)\n"
        "print(' '.join(sorted(sys.modules)), file=sys.stderr)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True
    )
    bare = subprocess.run(
        [sys.executable, "-c", "import sys; print(' '.join(sys.modules))"],
        capture_output=True,
        text=True,
    )
    before = set(bare.stdout.split())
    lines = done.stderr.strip().splitlines()
    modules = lines[-1].split() if lines else []
    shapes = lines[-2] if len(lines) > 1 else "[]"
    classes = len(ast.literal_eval(shapes))
    stdlib = [
        name
        for name in modules
        if name not in before and name.split(".")[0] in sys.stdlib_module_names
    ]
    importing = (
        f"import importlib, numpy\nfor name in {stdlib!r}:\n"
        "    try:\n        importlib.import_module(name)\n    except ImportError:\n        pass\n"
    )
    making = importing + (
        "from dataclasses import field, make_dataclass\n"
        f"for i, (frozen, defaults) in enumerate({shapes}):\n"
        "    fields = [(f'f{j}', 'object', field(default=None)) if d else (f'f{j}', 'object')\n"
        "              for j, d in enumerate(defaults)]\n"
        "    make_dataclass(f'C{i}', fields, frozen=frozen)\n"
    )
    return {"numpy": "import numpy", "stdlib": importing, "classes": making}, classes


def _seconds(command: list[str], cwd: Path, env: dict[str, str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def _modules(arguments: list[str], cwd: Path, env: dict[str, str]) -> int:
    """How many modules the command has imported when it ends."""
    code = f"{COUNT_MODULES}; from airlint.cli import run; sys.argv = ['airlint', *{arguments!r}]; run()"
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True
    )
    lines = done.stderr.strip().splitlines()
    return int(lines[-1]) if lines and lines[-1].isdigit() else -1


def _checkout(rev: str, into: Path) -> Path:
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(into), rev],
        check=True,
        capture_output=True,
    )
    return into


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n", 1)[0])
    parser.add_argument("--runs", type=int, default=15)
    parser.add_argument("--against", metavar="REV", help="also time this commit, side by side")
    parser.add_argument("--quick", action="store_true", help="three runs, for the test suite")
    args = parser.parse_args(argv)
    runs = 3 if args.quick else args.runs
    print(
        f"machine: {os.cpu_count()} cores, {platform.machine()}, Python "
        f"{sys.version.split()[0]}, {time.strftime('%Y-%m-%d')}, {runs} runs each"
    )
    with tempfile.TemporaryDirectory() as scratch:
        sources = {"this checkout": ROOT / "src"}
        if args.against:
            other = _checkout(args.against, Path(scratch) / "other")
            sources[args.against] = other / "src"
        try:
            work = Path(scratch) / "work"
            work.mkdir()
            cases = _lay_out(work)
            envs = {
                name: {
                    **os.environ,
                    "PYTHONPATH": str(src),
                    "AIRLINT_CACHE_DIR": scratch,
                    "OPENBLAS_NUM_THREADS": "1",  # as airlint sets it, for the numpy floor too
                }
                for name, src in sources.items()
            }
            floors, classes = {}, {}
            for name, env in envs.items():
                floors[name], classes[name] = _floors(cases, work, env)
            times: dict[tuple[str, str], list[float]] = {}
            for _ in range(runs):
                for name, env in envs.items():
                    commands = {"python": [sys.executable, "-c", "pass"]}
                    for case, arguments in cases.items():
                        commands[case] = [sys.executable, "-m", "airlint", *arguments]
                    for case, code in floors[name].items():
                        commands[case] = [sys.executable, "-c", code]
                    for case, command in commands.items():
                        times.setdefault((name, case), []).append(_seconds(command, work, env))
            header = "".join(f"{name[:22]:>24}" for name in sources)
            print(f"{'ms over python -c pass (modules)':44}{header}")
            for case, what in CASES.items():
                cells = []
                for name, env in envs.items():
                    base = statistics.median(times[(name, "python")])
                    extra = (statistics.median(times[(name, case)]) - base) * 1000
                    modules: int | str = "-"
                    if case in cases:
                        modules = _modules(cases[case], work, env)
                    elif case == "classes":
                        modules = f"{classes[name]} classes"
                    cells.append(f"{f'+{extra:.0f} ({modules})':>24}")
                budget = f"  budget <= +{BUDGET_MS[case]:.0f}" if case in BUDGET_MS else ""
                print(f"{what:44}{''.join(cells)}{budget}")
        finally:
            if args.against:
                subprocess.run(
                    ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(other)],
                    capture_output=True,
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
