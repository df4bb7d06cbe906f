"""Fuzz airlint's whole pipeline on one file's bytes: scan, model, lint, suppressions, fix.

With atheris (``pip install atheris``), this is a coverage-guided libFuzzer target::

    python fuzz/fuzz_lint.py fuzz/corpus -max_total_time=3600

Without atheris, or with ``--no-atheris``, it runs a plain loop over random mutations of the
bundled fixtures and random bytes::

    python fuzz/fuzz_lint.py --iterations 100000 --seconds 600 --seed 7

Any input that raises is written to ``crash-<sha1>.xml`` (in ``--crash-dir``, default the
current folder) and the run stops with status 1; minimize it, add it as
``fixtures/airframes/crash_<short>.xml`` and tests/test_fuzz.py replays it.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib
import os
import pkgutil
import random
import sys
import time
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Callable

HERE = Path(__file__).resolve().parent
FIXTURES = HERE.parent / "fixtures" / "airframes"
TOKENS = [
    b"<",
    b">",
    b"/>",
    b"</",
    b"<!--",
    b"-->",
    b"<![CDATA[",
    b"]]>",
    b"<?",
    b"?>",
    b"<!DOCTYPE",
    b"<?xml version='1.0' encoding='x-none'?>",
    b"<?xml encoding='shift_jis'?>",
    b"<!ENTITY a 'b'>",
    b"[",
    b"]",
    b'"',
    b"'",
    b"\\",
    b"&",
    b"&lt;",
    b"=",
    b" ",
    b"\n",
    b"\r\n",
    b"\x00",
    b"\xff",
    b"\xef\xbb\xbf",
    b"\xc3\xa9",
    b"{",
    b"}",
    b",",
    b"-",
    b"(",
    b")",
    b"*",
    b"/0",
    b"1e999",
    b"nan",
    b"MAX_PPRZ",
    b"MOTOR_MIXING_",
    b"SUPERVISION_",
    b"<airframe>",
    b"</airframe>",
    b"<section name='MIXING' prefix='MOTOR_MIXING_'>",
    b"</section>",
    b"<define name='SCALE' value='256'/>",
    b"<define name='TYPE' value='QUAD_X'/>",
    b"<define name='ROLL_COEF' value='{1,-1,1,-1}'/>",
    b"<include href='",
    b"$AC_ID",
    b"motor_mixing.commands[",
    b"<!-- airlint: disable=AL101 -->",
]


def _airlint() -> dict[str, Any]:
    """The functions under test, imported lazily (after atheris instrumentation if any)."""
    try:
        import airlint  # noqa: F401
    except ImportError:  # a checkout that is not installed: use its src folder
        sys.path.insert(0, str(HERE.parent / "src"))
    from airlint.fixes.loop import FixOptions, fix_bytes
    from airlint.fixes.pieces import splice
    from airlint.rules.base import LintOptions, load_all
    from airlint.rules.linting import lint_bytes
    from airlint.rules.suppressions import apply
    from airlint.source.scanner import scan

    load_all()  # the rule families are imported on first use: import them now, instrumented
    for name in ("model", "math", "fixers", "source"):  # every module of these layers
        package = importlib.import_module(f"airlint.{name}")
        for module in pkgutil.iter_modules(package.__path__):
            importlib.import_module(f"airlint.{name}.{module.name}")

    return {
        "LintOptions": LintOptions,
        "lint_bytes": lint_bytes,
        "FixOptions": FixOptions,
        "fix_bytes": fix_bytes,
        "splice": splice,
        "scan": scan,
        "apply": apply,
    }


def make_target(api: dict[str, Any]) -> Callable[[bytes], None]:
    def one_input(data: bytes) -> None:
        document = api["scan"](data)
        joined = b"".join(data[token.start : token.end] for token in document.tokens)
        if joined != data:
            raise AssertionError("the scanner lost bytes")
        report = api["lint_bytes"](data, "fuzz.xml", api["LintOptions"]())
        for finding in report.findings:
            if not 0 <= finding.start <= finding.end <= len(data):
                raise AssertionError(f"finding outside the file: {finding}")
        api["apply"](report, api["LintOptions"]())
        for unsafe in (False, True):
            outcome = api["fix_bytes"](data, "fuzz.xml", api["FixOptions"](unsafe=unsafe))
            if outcome.error is None and api["splice"](data, outcome.changes) != outcome.data:
                raise AssertionError("the fix changed bytes outside its edits")

    return one_input


def seeds() -> list[bytes]:
    return [path.read_bytes() for path in sorted(FIXTURES.glob("*.xml"))] or [b"<airframe/>"]


def mutate(rng: random.Random, data: bytes) -> bytes:
    out = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        choice = rng.random()
        if choice < 0.25 and out:
            out[rng.randrange(len(out))] ^= 1 << rng.randrange(8)
        elif choice < 0.5:
            at = rng.randint(0, len(out))
            out[at:at] = rng.choice(TOKENS) * rng.randint(1, 4)
        elif choice < 0.6 and out:
            del out[rng.randrange(len(out)) :]
        elif choice < 0.75 and out:
            at = rng.randrange(len(out))
            del out[at : at + rng.randint(1, 32)]
        else:
            lines = bytes(out).splitlines(keepends=True)
            if lines:
                at = rng.randrange(len(lines))
                if rng.random() < 0.5:
                    lines.insert(at, lines[at])
                else:
                    del lines[at]
                out = bytearray(b"".join(lines))
    return bytes(out)


def fallback_loop(
    target: Callable[[bytes], None], iterations: int, seconds: float, seed: int, crash_dir: Path
) -> int:
    rng = random.Random(seed)
    corpus = seeds()
    deadline = time.monotonic() + seconds
    done = 0
    while done < iterations and time.monotonic() < deadline:
        if rng.random() < 0.15:
            data = bytes(rng.randrange(256) for _ in range(rng.randint(0, 600)))
        elif rng.random() < 0.15:
            data = b"".join(rng.choice(TOKENS) for _ in range(rng.randint(0, 60)))
        else:
            data = mutate(rng, rng.choice(corpus))
        try:
            target(data)
        except Exception:
            path = crash_dir / f"crash-{hashlib.sha1(data).hexdigest()[:12]}.xml"
            path.write_bytes(data)
            traceback.print_exc()
            print(f"fuzz_lint: crash after {done} inputs, written to {path}", file=sys.stderr)
            return 1
        done += 1
    print(f"fuzz_lint: {done} inputs, no crash (seed {seed})")
    return 0


def parse(argv: Sequence[str]) -> tuple[argparse.Namespace, list[str]]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--no-atheris", action="store_true", help="run the plain loop")
    parser.add_argument("--iterations", type=int, default=10_000, help="plain loop: inputs")
    parser.add_argument("--seconds", type=float, default=60.0, help="plain loop: time budget")
    parser.add_argument("--seed", type=int, default=None, help="plain loop: random seed")
    parser.add_argument("--crash-dir", type=Path, default=Path("."), help="where crashes go")
    return parser.parse_known_args(argv)


def main(argv: Sequence[str] | None = None) -> int:
    args, rest = parse(sys.argv[1:] if argv is None else argv)
    atheris: Any = None
    if not args.no_atheris:
        try:
            atheris = importlib.import_module("atheris")
        except ImportError:
            atheris = None
    if atheris is None:
        seed = args.seed if args.seed is not None else int.from_bytes(os.urandom(4), "big")
        return fallback_loop(
            make_target(_airlint()), args.iterations, args.seconds, seed, args.crash_dir
        )
    with atheris.instrument_imports():
        api = _airlint()
    target = make_target(api)
    atheris.Setup([sys.argv[0], *rest], target)
    atheris.Fuzz()
    return 0  # pragma: no cover - atheris.Fuzz() exits the process


if __name__ == "__main__":
    sys.exit(main())
