"""Top view of a rotor layout as SVG 1.1: a pure function of its input, with no I/O.

Nose up: body ``x`` (forward) points up the page and ``y`` (right) to the right, so the page
is the layout as seen from above and a clockwise arrow on the page is a CW rotor. Output is
deterministic: fixed viewBox, coordinates rounded to 2 decimals, no external resources.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Iterable
from dataclasses import dataclass
from xml.sax.saxutils import escape, quoteattr

from airlint.analysis.explain import Explanation
from airlint.math.conventions import AXES, ENTRY_TOLERANCE

WIDTH, HEIGHT = 800, 640
CX, CY = 300.0, 350.0
ARM = 185.0
"""Pixels per unit arm: the longest arm of the layout is drawn this long."""
LEGEND_X = 575.0
FONT = "DejaVu Sans, Verdana, Arial, sans-serif"
INK = "#222222"
FRAME = "#BBBBBB"
MARK = "#D00000"
GREY = "#999999"
QUADRANTS = (  # (sign of ROLL_COEF, sign of PITCH_COEF), Okabe-Ito colours
    ((1, 1), "#0072B2", "front-left: roll +, pitch +"),
    ((-1, 1), "#E69F00", "front-right: roll \u2212, pitch +"),
    ((1, -1), "#009E73", "back-left: roll +, pitch \u2212"),
    ((-1, -1), "#CC79A7", "back-right: roll \u2212, pitch \u2212"),
)


@dataclass(frozen=True)
class Rotor:
    """One rotor as drawn: ``x`` forward, ``y`` right, in units of the longest arm.

    ``spin`` is +1 (CCW), -1 (CW) or 0 (unknown), seen from above; ``roll`` and ``pitch`` are
    its table coefficients (they pick the colour). ``mark`` says why it disagrees with the
    declared layout; ``ghost`` is where the table puts it when it is drawn elsewhere. A rotor of
    a coaxial pair has its ``level`` (``upper`` or ``lower``) and its ``partner``'s index; both
    are drawn at the upper rotor's place. ``thrust`` is an implied thrust factor, if any.
    """

    index: int
    x: float
    y: float
    roll: int
    pitch: int
    spin: int
    label: str = ""
    mark: str = ""
    ghost: tuple[float, float] | None = None
    level: str = ""
    partner: int | None = None
    thrust: float | None = None


@dataclass(frozen=True)
class Diagram:
    """What ``airlint show`` draws: the rotors of one table, with its title and notes."""

    title: str
    subtitle: str
    rotors: tuple[Rotor, ...]
    placement: str = "positions implied by the table"
    notes: tuple[str, ...] = ()
    compared: bool = False  # a declared layout was compared: explain the marks
    misfit: str = ""  # the table fits no layout: said under the title, rotors marked
    simulator: str = ""  # the JSBSim model NPS flies, whose rotors are drawn too
    simulated: tuple[SimulatedRotor, ...] = ()


@dataclass(frozen=True)
class SimulatedRotor:
    """Where NPS's model has the rotor output ``index`` drives (``x``, ``y`` in units of the
    model's longest arm), its spin, and whether it is ``against`` the table's row."""

    index: int
    name: str
    x: float
    y: float
    spin: int
    against: bool


GHOST_DISTANCE = 0.05
"""Draw where the table puts a disagreeing rotor when that is this far (in arms) from its place."""


def diagram_of(name: str, explanation: Explanation) -> Diagram:
    """The picture of one explained table: at the declared positions when there are some, else
    at the implied ones."""
    compared = any(m.declared is not None for m in explanation.motors)
    rotors = []
    for m in explanation.motors:
        x, y, ghost = m.x, m.y, None
        mark = m.mismatch
        if explanation.misfit and not compared and m.deviation is not None:
            mark = ", ".join(
                f"{AXES[a]} {e:+.0f}" for a, e in enumerate(m.deviation) if abs(e) > ENTRY_TOLERANCE
            )
        if m.declared is not None:
            x, y = m.declared[0], m.declared[1]
            placed = math.isfinite(m.x) and math.isfinite(m.y)
            moved = placed and math.hypot(m.x - x, m.y - y) > GHOST_DISTANCE
            ghost = (m.x, m.y) if m.mismatch and moved else None
        rotors.append(
            Rotor(
                m.index,
                x,
                y,
                m.coefs[0],
                m.coefs[1],
                m.spin,
                ", ".join(m.servos),
                mark,
                ghost,
                m.level,
                m.partner,
                m.thrust,
            )
        )
    parts = [p for p in (explanation.title, explanation.origin, explanation.fit) if p]
    parts.append(f"SCALE {explanation.scale}")
    placement = "Positions and spins: implied by the table."
    if compared:
        placement = (
            f"Positions: declared ({explanation.declared_source}); spins and colours: the table."
        )
    notes = tuple(f"{label}: {text}" for label, text in explanation.facts if label == "note")
    places = [out.effect.place for out, _ in explanation.simulated if out.effect is not None]
    arm = max((math.hypot(*place) for place in places if place is not None), default=0.0)
    simulated = tuple(
        SimulatedRotor(
            output.index,
            output.name,
            output.effect.place[0] / arm,
            output.effect.place[1] / arm,
            output.effect.spin or 0,
            against,
        )
        for output, against in explanation.simulated
        if output.effect is not None and output.effect.place is not None and arm > 0
    )
    return Diagram(
        name,
        " · ".join(parts),
        tuple(rotors),
        placement,
        notes,
        compared,
        explanation.misfit,
        explanation.simulator if simulated else "",
        simulated,
    )


def colour(roll: int, pitch: int) -> str:
    """The quadrant colour of a rotor's roll/pitch signs; grey when either is zero."""
    key = ((roll > 0) - (roll < 0), (pitch > 0) - (pitch < 0))
    for signs, value, _ in QUADRANTS:
        if signs == key:
            return value
    return GREY


def _tint(value: str, amount: float = 0.35) -> str:
    """``value`` (``#RRGGBB``) blended with white: an opaque light fill."""
    channels = (int(value[i : i + 2], 16) for i in (1, 3, 5))
    return "#" + "".join(f"{round(255 - (255 - c) * amount):02X}" for c in channels)


def _n(value: float) -> str:
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _clean(text: str) -> str:
    """Drop characters that XML 1.0 cannot hold."""
    return "".join(c for c in text if c in "\t\n" or (c >= " " and c not in "\ufffe\uffff"))


def _text(
    x: float,
    y: float,
    content: str,
    size: float = 12,
    anchor: str = "start",
    fill: str = INK,
    bold: bool = False,
) -> str:
    weight = ' font-weight="bold"' if bold else ""
    return (
        f'<text x="{_n(x)}" y="{_n(y)}" font-size="{_n(size)}" text-anchor="{anchor}" '
        f'fill="{fill}"{weight}>{escape(_clean(content))}</text>'
    )


def _screen(x: float, y: float) -> tuple[float, float]:
    return CX + y * ARM, CY - x * ARM


def _spin_arrow(
    cx: float, cy: float, radius: float, spin: int, width: float, head_scale: float = 1.0
) -> list[str]:
    """A 300° arc with an arrowhead (``head_scale`` times the usual size), clockwise on the page
    for CW; a dashed circle if unknown."""
    if spin == 0:
        return [
            f'<circle cx="{_n(cx)}" cy="{_n(cy)}" r="{_n(radius)}" fill="none" '
            f'stroke="{INK}" stroke-width="{_n(width)}" stroke-dasharray="3,3"/>'
        ]
    end = math.radians(-90.0)  # the head at the top: pointing right for CW, left for CCW
    start = end - math.radians(300.0) * (1 if spin < 0 else -1)  # page angles: + is clockwise
    x0, y0 = cx + radius * math.cos(start), cy + radius * math.sin(start)
    x1, y1 = cx + radius * math.cos(end), cy + radius * math.sin(end)
    sweep = 1 if spin < 0 else 0
    tx, ty = (-math.sin(end), math.cos(end)) if spin < 0 else (math.sin(end), -math.cos(end))
    nx, ny = math.cos(end), math.sin(end)
    head, half = radius * 0.6 * head_scale, radius * 0.34 * head_scale
    points = [
        (x1 + tx * head, y1 + ty * head),
        (x1 + nx * half, y1 + ny * half),
        (x1 - nx * half, y1 - ny * half),
    ]
    return [
        f'<path d="M {_n(x0)} {_n(y0)} A {_n(radius)} {_n(radius)} 0 1 {sweep} {_n(x1)} {_n(y1)}" '
        f'fill="none" stroke="{INK}" stroke-width="{_n(width)}"/>',
        '<polygon points="'
        + " ".join(f"{_n(px)},{_n(py)}" for px, py in points)
        + f'" fill="{INK}"/>',
    ]


def _sites(rotors: tuple[Rotor, ...]) -> list[tuple[Rotor, ...]]:
    """The places rotors are drawn: one rotor, or a coaxial pair (upper first) at the upper
    rotor's place."""
    by_index = {rotor.index: rotor for rotor in rotors}
    sites: list[tuple[Rotor, ...]] = []
    placed: set[int] = set()
    for rotor in rotors:
        if rotor.index in placed:
            continue
        partner = by_index.get(rotor.partner) if rotor.partner is not None else None
        if partner is None or partner.index in placed:
            sites.append((rotor,))
            placed.add(rotor.index)
            continue
        upper, lower = (partner, rotor) if partner.level == "upper" else (rotor, partner)
        sites.append((upper, lower))
        placed.update((rotor.index, partner.index))
    return sites


def _rotor_radius(sites: list[tuple[Rotor, ...]]) -> float:
    gaps = [
        math.hypot(a[0].x - b[0].x, a[0].y - b[0].y) * ARM
        for i, a in enumerate(sites)
        for b in sites[i + 1 :]
    ]
    return max(12.0, min(34.0, 0.4 * min(gaps, default=100.0)))


INNER = 0.56
"""The upper rotor of a coaxial pair is drawn inside the lower one, this share of its radius."""


def _disc(sx: float, sy: float, rotor: Rotor, radius: float) -> str:
    fill = colour(rotor.roll, rotor.pitch)
    return (
        f'<circle cx="{_n(sx)}" cy="{_n(sy)}" r="{_n(radius)}" fill="{_tint(fill)}" '
        f'stroke="{fill}" stroke-width="3"/>'
    )


def _rotor(site: tuple[Rotor, ...], radius: float) -> list[str]:
    """One rotor, or a coaxial pair as two concentric rotors: the lower one the outer ring with
    its spin arrow, the upper one drawn on top of it, inside, with its own arrow and index."""
    rotor = site[0]
    sx, sy = _screen(rotor.x, rotor.y)
    out = []
    if any(r.mark for r in site):
        out.append(
            f'<circle cx="{_n(sx)}" cy="{_n(sy)}" r="{_n(radius + 6)}" fill="none" '
            f'stroke="{MARK}" stroke-width="4"/>'
        )
    width = max(1.5, radius / 14)
    centre = radius
    if len(site) == 2:
        lower = site[1]
        out.append(_disc(sx, sy, lower, radius))
        out += _spin_arrow(sx, sy, radius * 0.79, lower.spin, width, head_scale=0.5)
        centre = radius * INNER
    out.append(_disc(sx, sy, rotor, centre))
    out += _spin_arrow(sx, sy, centre * 0.7, rotor.spin, width)
    size = max(9.0, centre * 0.55) if len(site) == 1 else max(8.0, centre * 0.6)
    out.append(_text(sx, sy + size * 0.36, str(rotor.index), size, "middle", bold=True))
    lines = []
    for r in site:
        if len(site) == 2:
            shown = f"{r.thrust:.2f}" if r.thrust is not None else "1.00"
            factor = f", thrust {shown}" if shown != "1.00" else ""  # a nominal rotor: unsaid
            lines.append((f"{r.level} {r.index}{factor}{': ' if r.label else ''}{r.label}", INK))
        elif r.label:
            lines.append((r.label, INK))
    for r in site:
        prefix = f"{r.index}: " if len(site) == 2 and r.mark else ""
        lines += [(part, MARK) for part in textwrap.wrap(prefix + r.mark, 24)]
    above = rotor.x > 0.2  # labels go outward, away from the body
    offset = radius + (10 if any(r.mark for r in site) else 4)
    for k, (content, ink) in enumerate(lines if not above else list(reversed(lines))):
        y = sy - offset - 6 - 14 * k if above else sy + offset + 13 + 14 * k
        out.append(_text(sx, y, content, 12 if ink == INK else 11, "middle", ink, ink == MARK))
    return out


def _simulated_rotor(rotor: SimulatedRotor, radius: float) -> list[str]:
    """The model's rotor for one output: a small square with its spin arrow and the output's
    index, red when it is against the table."""
    half = max(7.0, radius * 0.32)
    sx, sy = _screen(rotor.x, rotor.y)
    reach = math.hypot(sx - CX, sy - CY)
    if reach > 0:  # beside the table's rotor at that place, outward, so that both show
        sx += (sx - CX) / reach * (radius + half + 8)
        sy += (sy - CY) / reach * (radius + half + 8)
    ink = MARK if rotor.against else GREY
    out = [
        f'<rect x="{_n(sx - half)}" y="{_n(sy - half)}" width="{_n(2 * half)}" '
        f'height="{_n(2 * half)}" fill="#FFFFFF" fill-opacity="0.85" stroke="{ink}" '
        f'stroke-width="{2.5 if rotor.against else 1.5}"/>'
    ]
    out += _spin_arrow(sx, sy, half * 0.75, rotor.spin, 1.2, head_scale=0.5)
    out.append(_text(sx + half + 3, sy - half - 2, f"{rotor.index}: {rotor.name}", 10, fill=ink))
    return out


def _arrow(x0: float, y0: float, x1: float, y1: float) -> list[str]:
    length = math.hypot(x1 - x0, y1 - y0)
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    points = [
        (x1, y1),
        (x1 - ux * 9 - uy * 4, y1 - uy * 9 + ux * 4),
        (x1 - ux * 9 + uy * 4, y1 - uy * 9 - ux * 4),
    ]
    return [
        f'<line x1="{_n(x0)}" y1="{_n(y0)}" x2="{_n(x1 - ux * 8)}" y2="{_n(y1 - uy * 8)}" '
        f'stroke="{INK}" stroke-width="2"/>',
        '<polygon points="'
        + " ".join(f"{_n(px)},{_n(py)}" for px, py in points)
        + f'" fill="{INK}"/>',
    ]


def _body() -> list[str]:
    points = [
        (CX, CY - 26),
        (CX + 12, CY - 10),
        (CX + 12, CY + 18),
        (CX - 12, CY + 18),
        (CX - 12, CY - 10),
    ]
    return [
        '<polygon points="'
        + " ".join(f"{_n(x)},{_n(y)}" for x, y in points)
        + f'" fill="#DDDDDD" stroke="{INK}" stroke-width="1.5"/>',
        _text(CX, CY + 6, "CG", 9, "middle"),
    ]


def _wrapped(x: float, y: float, lines: Iterable[str], width: int = 34) -> tuple[list[str], float]:
    out = []
    for line in lines:
        for part in textwrap.wrap(line, width) or [""]:
            out.append(_text(x, y, part, 11))
            y += 15
    return out, y


def _key_circle(x: float, y: float, radius: str, stroke: str, width: str, more: str = "") -> str:
    """A legend key's circle, left of the line of text at ``y``."""
    return (
        f'<circle cx="{_n(x + 9)}" cy="{_n(y - 4)}" r="{radius}" fill="none" '
        f'stroke="{stroke}" stroke-width="{width}"{more}/>'
    )


def _key_text(x: float, y: float, lines: tuple[str, ...]) -> list[str]:
    """A legend key's explanation, right of its key, one line every 14 px from ``y``."""
    return [_text(x + 28, y + 14 * row, line, 11) for row, line in enumerate(lines)]


def _legend(diagram: Diagram) -> list[str]:
    x, y = LEGEND_X, 90.0
    out = [_text(x, y, "Colour: signs of ROLL, PITCH", 12, bold=True)]
    entries = [(value, text) for _, value, text in QUADRANTS] + [(GREY, "a zero roll or pitch")]
    for value, text in entries:
        y += 20
        out.append(
            f'<rect x="{_n(x)}" y="{_n(y - 11)}" width="14" height="14" '
            f'fill="{_tint(value)}" stroke="{value}" stroke-width="2"/>'
        )
        out.append(_text(x + 22, y, text, 11))
    y += 32
    out.append(_text(x, y, "Spin, seen from above", 12, bold=True))
    for spin, text in ((-1, "CW: YAW_COEF < 0"), (1, "CCW: YAW_COEF > 0")):
        y += 26
        out.append(_key_circle(x, y, "10", GREY, "1"))
        out += _spin_arrow(x + 9, y - 4, 7.0, spin, 1.5)
        out += _key_text(x, y, (text,))
    if any(rotor.partner is not None for rotor in diagram.rotors):
        y += 36
        out.append(_text(x, y, "Coaxial pair, one arm", 12, bold=True))
        y += 30
        for radius, arc, scale in ((13.0, 10.3, 0.5), (13.0 * INNER, 13.0 * INNER * 0.7, 1.0)):
            out.append(
                f'<circle cx="{_n(x + 9)}" cy="{_n(y - 6)}" r="{_n(radius)}" fill="#FFFFFF" '
                f'stroke="{GREY}" stroke-width="1.5"/>'
            )
            out += _spin_arrow(x + 9, y - 6, arc, 1 if scale < 1 else -1, 1.2, scale)
        out += _key_text(
            x, y - 8, ("inside, on top: the upper rotor", "outer ring: the lower rotor")
        )
        y += 6
    if diagram.misfit or diagram.compared:
        y += 32
        out.append(_text(x, y, "Marks", 12, bold=True))
        y += 24
        out.append(_key_circle(x, y, "9", MARK, "3"))
        if not diagram.compared:
            out += _key_text(x, y, ("off the best-fitting layout", "(the deviation, in red)"))
            y += 14
    if diagram.compared:
        out += _key_text(x, y, ("disagrees with the declared", "layout (why, in red)"))
        y += 34
        out.append(_key_circle(x, y, "9", INK, "1.5", ' stroke-dasharray="3,3"'))
        out += _key_text(x, y, ("where the table puts it",))
        if any(rotor.ghost is not None for rotor in diagram.rotors):
            y += 24
            out.append(
                f'<line x1="{_n(x)}" y1="{_n(y - 4)}" x2="{_n(x + 18)}" y2="{_n(y - 4)}" '
                f'stroke="{MARK}" stroke-width="1.5" stroke-dasharray="2,4"/>'
            )
            out += _key_text(
                x,
                y,
                ("joins a rotor to that place;", "two rotors joined both ways:", "a swapped pair"),
            )
            y += 28
    if diagram.simulated:
        y += 32
        out.append(_text(x, y, "NPS's JSBSim model", 12, bold=True))
        y += 18
        out.append(_text(x, y, diagram.simulator[:34], 11))
        y += 24
        out.append(
            f'<rect x="{_n(x + 2)}" y="{_n(y - 11)}" width="14" height="14" fill="#FFFFFF" '
            f'stroke="{GREY}" stroke-width="1.5"/>'
        )
        out += _key_text(
            x,
            y,
            (
                "i: name, the model's rotor that",
                "output i drives, beside where",
                "the model has it (red: against",
                "the table, AL503)",
            ),
        )
        y += 28
        y += 14
    notes, _ = _wrapped(x, y + 34, (diagram.placement, *diagram.notes))
    axes = _arrow(x + 10, 615, x + 10, 550) + _arrow(x + 10, 615, x + 75, 615)
    labels = [_text(x + 18, 560, "x forward (nose)", 11), _text(x + 82, 619, "y right", 11)]
    return out + notes + axes + labels


def svg(diagram: Diagram) -> str:
    """The diagram as a standalone SVG 1.1 document."""
    rotors = tuple(r for r in diagram.rotors if math.isfinite(r.x) and math.isfinite(r.y))
    sites = _sites(rotors)
    radius = _rotor_radius(sites)
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{WIDTH}" '
        f'height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family={quoteattr(FONT)}>',
        f"<title>{escape(_clean(diagram.title))}</title>",
        f'<rect x="0" y="0" width="{WIDTH}" height="{HEIGHT}" fill="#FFFFFF"/>',
        _text(20, 32, diagram.title, 18, bold=True),
        _text(20, 54, diagram.subtitle, 12, fill="#555555"),
    ]
    if diagram.misfit:  # not a healthy airframe: said where the eye starts
        out.append(_text(20, 76, f"\u26a0 {diagram.misfit}", 13, fill=MARK, bold=True))
    for site in sites:  # one arm per place: a coaxial pair shares its arm
        sx, sy = _screen(site[0].x, site[0].y)
        out.append(
            f'<line x1="{_n(CX)}" y1="{_n(CY)}" x2="{_n(sx)}" y2="{_n(sy)}" '
            f'stroke="{FRAME}" stroke-width="5" stroke-linecap="round"/>'
        )
    out += _body()
    for rotor in rotors:
        if rotor.ghost is not None and all(math.isfinite(v) for v in rotor.ghost):
            sx, sy = _screen(rotor.x, rotor.y)
            gx, gy = _screen(*rotor.ghost)
            out.append(
                f'<line x1="{_n(sx)}" y1="{_n(sy)}" x2="{_n(gx)}" y2="{_n(gy)}" '
                f'stroke="{MARK}" stroke-width="1.5" stroke-dasharray="2,4"/>'
            )
            out.append(
                f'<circle cx="{_n(gx)}" cy="{_n(gy)}" r="{_n(radius)}" fill="none" '
                f'stroke="{INK}" stroke-width="1.5" stroke-dasharray="4,4"/>'
            )
            out.append(_text(gx, gy + 4, str(rotor.index), 11, "middle"))
    for site in sites:
        out += _rotor(site, radius)
    for simulated in diagram.simulated:
        out += _simulated_rotor(simulated, radius)
    out += _legend(diagram)
    out.append("</svg>")
    return "\n".join(out) + "\n"
