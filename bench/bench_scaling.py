"""Time airlint on inputs of 1x, 2x and 4x a base size and print the ratios.

Linear code doubles its time when the input doubles: the ratios stay near 2 (and 4 for 4x);
quadratic code shows 4 and 16. The test suite proves linearity by counting work instead of
timing (tests/test_big_input.py); this script is for people who want to see the times::

    python bench/bench_scaling.py            # every case at its base size
    python bench/bench_scaling.py --scale 4  # bigger base sizes
    python bench/bench_scaling.py nested motors

A last line gives the memory per byte of input of linting and of fixing the ``dense`` case
(the tracemalloc peak over the file's size); tests/test_robustness.py bounds the same ratio
for a whole ``airlint`` process on 50 MB.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import tracemalloc
from typing import Callable

from airlint.fixes.loop import fix_bytes
from airlint.rules.linting import lint_bytes
from airlint.source.scanner import scan

MIXING = b"""<section name="MIXING" prefix="MOTOR_MIXING_">
  <define name="NB_MOTOR" value="6"/><define name="SCALE" value="256"/>
  <define name="ROLL_COEF" value="{ 181, -181, -181, 181 }"/>
  <define name="PITCH_COEF" value="{ 181, 181, -181, -181 }"/>
  <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>
  <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>
</section>
"""


def dense(n: int) -> bytes:
    unit = b'<section name="S" prefix="S_">\n' + b'  <define name="G" value="1.5"/>\n' * 8
    return b'<airframe name="d">\n' + MIXING + (unit + b"</section>\n") * n + b"</airframe>\n"


def nested(n: int) -> bytes:
    return (
        b'<airframe name="n"><firmware name="f">'
        + b"<a>" * n
        + b"</a>" * n
        + (b"</firmware>" + MIXING + b"</airframe>")
    )


def stray_end_tags(n: int) -> bytes:
    return b'<airframe name="s">' + b"<a>" * n + b"</b>" * n


def motors(n: int) -> bytes:
    def array(values: list[int]) -> bytes:
        return ("{" + ", ".join(map(str, values)) + "}").encode()

    roll = [round(256 * math.sin(2 * math.pi * i / n)) for i in range(n)]
    pitch = [round(256 * math.cos(2 * math.pi * i / n)) for i in range(n)]
    yaw = [128 if i % 2 else -128 for i in range(n)]
    roll[1] = -roll[1] + 1000  # a typo, so that the geometry rules do their deepest work
    servos = b"".join(
        b'<servo name="M%d" no="%d" min="1" neutral="2" max="3"/>\n' % (i, i) for i in range(n)
    )
    laws = b"".join(
        b'<set servo="M%d" value="motor_mixing.commands[%d]"/>\n' % (i, i) for i in range(n)
    )
    return (
        b'<airframe name="m"><servos>'
        + servos
        + b"</servos><command_laws>"
        + laws
        + b'</command_laws><section name="MIXING" prefix="MOTOR_MIXING_">'
        + b'<define name="NB_MOTOR" value="%d"/><define name="SCALE" value="256"/>' % n
        + b'<define name="ROLL_COEF" value="'
        + array(roll)
        + b'"/>'
        + b'<define name="PITCH_COEF" value="'
        + array(pitch)
        + b'"/>'
        + b'<define name="YAW_COEF" value="'
        + array(yaw)
        + b'"/>'
        + b'<define name="THRUST_COEF" value="'
        + array([256] * n)
        + b'"/></section></airframe>'
    )


def long_line(n: int, text: bytes = b"ascii") -> bytes:
    array = b"{" + b",".join(b"X" if i % 50 == 0 else b"100" for i in range(n)) + b"}"
    return (
        b'<airframe name="l"><!-- '
        + text
        + b' --><section name="M" prefix="MOTOR_MIXING_">'
        + b'<define name="NB_MOTOR" value="%d"/><define name="SCALE" value="256"/>' % n
        + b"".join(
            b'<define name="%s" value="%s"/>' % (name, array)
            for name in (b"ROLL_COEF", b"PITCH_COEF", b"YAW_COEF", b"THRUST_COEF")
        )
        + b"</section></airframe>\n"
    )


def long_utf8_line(n: int) -> bytes:
    return long_line(n, "é ü ∑".encode())


def repeated(unit: bytes) -> Callable[[int], bytes]:
    return lambda n: b'<airframe name="r">' + unit * n


def attributes(n: int) -> bytes:
    return (
        b"<airframe "
        + b" ".join(b'a%d="%d"' % (i, i) for i in range(n))
        + b">"
        + (MIXING + b"</airframe>")
    )


CASES: dict[str, tuple[Callable[[int], bytes], int, str]] = {
    "dense": (dense, 20_000, "lint"),
    "nested": (nested, 50_000, "lint"),
    "stray-end-tags": (stray_end_tags, 50_000, "scan"),
    "motors": (motors, 5_000, "lint"),
    "long-line": (long_line, 50_000, "lint"),
    "long-utf8-line": (long_utf8_line, 50_000, "lint"),
    "attributes": (attributes, 50_000, "lint"),
    "unterminated-doctype": (repeated(b"<!DOCTYPE ["), 50_000, "scan"),
    "unterminated-comment": (repeated(b"<!--"), 50_000, "scan"),
    "unterminated-quote": (repeated(b'<a x="'), 50_000, "scan"),
    "escaped-quote": (repeated(b'<a x="\\'), 50_000, "scan"),
    "unclosed-tag": (repeated(b'<a x="1" '), 50_000, "scan"),
}


def measure(data: bytes, what: str) -> float:
    best = math.inf
    for _ in range(2):
        start = time.perf_counter()
        if what == "scan":
            scan(data)
        else:
            lint_bytes(data, "bench.xml")
        best = min(best, time.perf_counter() - start)
    return best


def memory_per_byte(data: bytes, run: Callable[[bytes], object]) -> float:
    """The tracemalloc peak of ``run(data)`` over ``len(data)``."""
    tracemalloc.start()
    try:
        run(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return peak / len(data)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("cases", nargs="*", help=f"cases to run (all): {', '.join(CASES)}")
    parser.add_argument("--scale", type=float, default=1.0, help="multiply the base sizes")
    args = parser.parse_args(argv)
    unknown = [name for name in args.cases if name not in CASES]
    if unknown:
        parser.error(f"unknown case {unknown[0]!r} (choose from {', '.join(CASES)})")
    print(f"{'case':22} {'bytes at 1x':>12} {'1x s':>8} {'2x/1x':>6} {'4x/1x':>6}")
    for name in args.cases or CASES:
        make, base, what = CASES[name]
        size = max(1, int(base * args.scale))
        times = [measure(make(size * factor), what) for factor in (1, 2, 4)]
        ratios = [t / times[0] if times[0] > 0 else math.nan for t in times[1:]]
        print(
            f"{name:22} {len(make(size)):12,} {times[0]:8.3f} {ratios[0]:6.2f} {ratios[1]:6.2f}",
            flush=True,
        )
    data = dense(max(1, int(CASES["dense"][1] * args.scale)))
    lint = memory_per_byte(data, lambda d: lint_bytes(d, "bench.xml"))
    fix = memory_per_byte(data, lambda d: fix_bytes(d, "bench.xml"))
    print(f"memory per byte of input ({len(data):,} bytes, dense): lint {lint:.1f}, fix {fix:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
