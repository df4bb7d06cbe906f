"""Every rule's documented examples: the failing one reports the rule's code, the passing one
does not.

The examples are the ``Failing example::`` and ``Passing example::`` literal blocks of the rule
docstrings. Most are a few lines of an airframe, not a whole one: :func:`wrap` puts them into a
minimal, clean quadrotor (or hexarotor, when the example's arrays have six entries), replacing
the define, servo, command or section of the same name and adding the rest where it belongs.
A few examples only fail under a declared layout or an option, which their heading names
(``Failing example (seed hexa declared)::``); :data:`CONTEXT` supplies those.
"""

from __future__ import annotations

import re
import shutil
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import pytest

from airlint.fixers.request import FixRequest
from airlint.math.geometry import load_geometry
from airlint.rules.base import LintOptions, Rule, load_all
from airlint.run.runner import lint_data
from tests.conftest import FIXTURES, GEOMETRIES

BLOCK = re.compile(r"^(?P<title>[^\n]*)::\n\n(?P<body>(?:[ \t]+[^\n]*\n|\n)+)", re.M)

QUAD = {
    "NB_MOTOR": "4",
    "SCALE": "256",
    "ROLL_COEF": "{ 181, -181, -181, 181 }",
    "PITCH_COEF": "{ 181, 181, -181, -181 }",
    "YAW_COEF": "{ -128, 128, -128, 128 }",
    "THRUST_COEF": "{ 256, 256, 256, 256 }",
}
QUAD_SERVOS = ("FRONT_LEFT", "FRONT_RIGHT", "BACK_RIGHT", "BACK_LEFT")
HEXA = {  # the hexarotor of the RotorcraftMixing wiki page (fixtures/geometry/seed_hexa.toml)
    "NB_MOTOR": "6",
    "SCALE": "256",
    "ROLL_COEF": "{ 25, -25, 97, -97, 72, -72 }",
    "PITCH_COEF": "{ -75, -75, 0, 0, 75, 75 }",
    "YAW_COEF": "{ -154, 154, 256, -256, -115, 115 }",
    "THRUST_COEF": "{ 256, 256, 256, 256, 256, 256 }",
}
HEXA_SERVOS = ("M0", "M1", "M2", "M3", "M4", "M5")
HEXA_PAPARAZZI = {  # the same under the paparazzi normalization (airlint mix --model 3dof)
    **HEXA,
    "ROLL_COEF": "{ 67, -67, 256, -256, 189, -189 }",
    "PITCH_COEF": "{ -197, -197, 0, 0, 197, 197 }",
    "YAW_COEF": "{ -77, 77, 128, -128, -57, 57 }",
}
INDI = {  # QUAD_X: per actuator, FRONT_LEFT, FRONT_RIGHT, BACK_RIGHT, BACK_LEFT
    "G1_ROLL": "{20, -20, -20, 20}",
    "G1_PITCH": "{14, 14, -14, -14}",
    "G1_YAW": "{-1, 1, -1, 1}",
    "G1_THRUST": "{-0.4, -0.4, -0.4, -0.4}",
    "G2": "{-60, 60, -60, 60}",
}
TABLE = ("NB_MOTOR", "SCALE", "ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF")
SECTIONS = {  # where a define goes, by its name
    "MIXING": ('<section name="MIXING" prefix="MOTOR_MIXING_">', None),
    "STABILIZATION_ATTITUDE_INDI": (
        '<section name="STABILIZATION_ATTITUDE_INDI" prefix="STABILIZATION_INDI_">',
        re.compile(r"G1_|G2"),
    ),
    "SIMULATOR": (
        '<section name="SIMULATOR" prefix="NPS_">',
        re.compile(r"ACTUATOR_NAMES|JSBSIM_MODEL"),
    ),
}
JSBSIM_MODELS = FIXTURES.parent / "conf" / "simulator" / "jsbsim" / "aircraft"
INCLUDED = ("calib/imu_present.xml", "calib/imu.xml", "calib/imu_7.xml")
"""Files the include examples name, created under conf/airframes/mine of a Paparazzi root."""

CONTEXT: dict[str, dict[str, object]] = {
    "AL006": {"dtd": "v6"},
    "AL007": {"folder": "old", "dtd": "v6"},
    "AL204": {"geometry": "seed_hexa.toml"},
    "AL502": {"jsbsim": True},
    "AL503": {"jsbsim": True},
    "AL602": {"normalization": "paparazzi"},
    "AL603": {"fix_request": FixRequest(expand_type=True)},
}
"""What a failing example's heading says it needs besides the snippet."""

KNOWN_FAILURES: dict[tuple[str, str], str] = {}
"""Examples that do not do what they say: each is an xfail(strict=True), so fixing the
docstring (or the rule) makes the test fail until the entry is removed."""


@dataclass
class Airframe:
    """The parts of the minimal airframe an example is wrapped in."""

    top: list[str] = field(default_factory=list)
    firmware: list[str] = field(default_factory=lambda: ['<module name="motor_mixing"/>'])
    servos: list[str] = field(default_factory=list)
    laws: list[str] = field(default_factory=list)
    sections: dict[str, list[str]] = field(default_factory=dict)
    heads: dict[str, str] = field(default_factory=dict)

    def text(self) -> str:
        out = ['<?xml version="1.0"?>', '<airframe name="example">']
        out += [f"  {line}" for line in self.top]
        out += ['  <firmware name="rotorcraft">', *[f"    {x}" for x in self.firmware]]
        out += ["  </firmware>", '  <servos driver="Pwm">', *[f"    {x}" for x in self.servos]]
        out += ["  </servos>", "  <command_laws>", *[f"    {x}" for x in self.laws]]
        out.append("  </command_laws>")
        for name, lines in self.sections.items():
            out += [f"  {self.heads[name]}", *[f"    {x}" for x in lines], "  </section>"]
        return "\n".join([*out, "</airframe>", ""])


def base(motors: int, hexa: dict[str, str] = HEXA) -> Airframe:
    table, names = (hexa, HEXA_SERVOS) if motors == 6 else (QUAD, QUAD_SERVOS)
    airframe = Airframe()
    airframe.servos = [
        f'<servo name="{name}" no="{i}" min="0" neutral="20" max="255"/>'
        for i, name in enumerate(names)
    ]
    airframe.laws = ['<call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>']
    airframe.laws += [
        f'<set servo="{name}" value="motor_mixing.commands[{i}]"/>' for i, name in enumerate(names)
    ]
    airframe.sections["MIXING"] = [define(name, value) for name, value in table.items()]
    airframe.heads["MIXING"] = SECTIONS["MIXING"][0]
    return airframe


def define(name: str, value: str) -> str:
    return f'<define name="{name}" value="{value}"/>'


def elements(snippet: str) -> Iterator[str]:
    """The snippet's top-level elements (comments kept with the element after them)."""
    pending = ""
    lines = snippet.strip().splitlines()
    index = 0
    while index < len(lines):
        line = lines[index].strip()
        index += 1
        closer = re.match(r"<(section|servos|command_laws|airframe)\b", line)
        if closer and f"</{closer.group(1)}>" not in line and not line.endswith("/>"):
            end = f"</{closer.group(1)}>"
            while index < len(lines) and end not in line:
                line += "\n" + lines[index].strip()
                index += 1
        if line.startswith("<!--") and line.endswith("-->"):
            pending += line + "\n"
            continue
        yield pending + line
        pending = ""


def attribute(element: str, name: str) -> str | None:
    found = re.search(rf'\b{name}\s*=\s*"([^"]*)"', element)
    return found.group(1) if found else None


def motors_of(snippet: str) -> int:
    counts = [
        len(value.split(","))
        for name, value in re.findall(r'name="(\w+_COEF)" value="\{([^}]*)\}"', snippet)
    ]
    return max(counts, default=4)


def wrap(snippet: str, hexa: dict[str, str] = HEXA) -> str:
    """A whole airframe holding the snippet.

    Defines, servos and sets replace the base's of the same name (a new servo takes the number
    of the base's servo it names); several sets are the whole command law; servos that the sets
    name are declared unless the snippet declares servos itself; INDI defines come with a whole
    INDI section for the quadrotor.
    """
    if re.search(r"<airframe\b", snippet):
        return snippet.strip() + "\n"
    airframe = base(motors_of(snippet), hexa)
    defined = set(re.findall(r'<define name="(\w+)"', snippet))
    if any(name.startswith(("G1_", "G2")) for name in defined):
        section = "STABILIZATION_ATTITUDE_INDI"
        airframe.heads[section] = SECTIONS[section][0]
        airframe.sections[section] = [define(name, value) for name, value in INDI.items()]
    sets = re.findall(r'<set servo="(\w+)"', snippet)
    if len(sets) > 1:
        airframe.laws = [line for line in airframe.laws if not line.startswith("<set")]
        airframe.servos = [s for s in airframe.servos if attribute(s, "name") in sets]
    if "<servo " not in snippet and "<servos" not in snippet:
        declared = {attribute(servo, "name") for servo in airframe.servos}
        for servo in dict.fromkeys(sets):
            if servo not in declared:
                airframe.servos.append(
                    f'<servo name="{servo}" no="{len(airframe.servos)}" min="0" neutral="20" '
                    'max="255"/>'
                )
    if "TYPE" in defined:  # a TYPE stands for the table: keep only the entries the snippet gives
        airframe.sections["MIXING"] = [
            line
            for line in airframe.sections["MIXING"]
            if attribute(line, "name") not in TABLE or attribute(line, "name") in defined
        ]
    replaced: set[str] = set()
    for element in elements(snippet):
        _merge(airframe, element, replaced)
    return airframe.text()


def _put(lines: list[str], element: str, key: str, replaced: set[str], same: str) -> None:
    """Replace the first line matching ``same`` (once per key; the second one is added)."""
    for index, line in enumerate(lines):
        if key not in replaced and re.search(same, line):
            lines[index] = element
            replaced.add(key)
            return
    replaced.add(key)
    lines.append(element)


def _merge(airframe: Airframe, element: str, replaced: set[str]) -> None:
    tag = re.search(r"<(\w+)", element.split("-->")[-1])
    kind = tag.group(1) if tag else ""
    name = attribute(element, "name") or ""
    if kind == "section":
        section = "MIXING" if "MIXING" in name or "SUPERVISION" in name else name
        head, _, rest = element.partition(">")
        airframe.heads[section] = head + ">"
        if "</section>" in rest:
            body = rest.rsplit("</section>", 1)[0]
            airframe.sections[section] = [x.strip() for x in body.splitlines() if x.strip()]
        airframe.sections.setdefault(section, [])
    elif kind == "define":
        section = next(
            (s for s, (_, names) in SECTIONS.items() if names and names.match(name)), "MIXING"
        )
        airframe.heads.setdefault(section, SECTIONS[section][0])
        lines = airframe.sections.setdefault(section, [])
        _put(lines, element, f"define {name}", replaced, rf'<define name="{name}"')
    elif kind == "servos":
        airframe.servos = [x.strip() for x in re.findall(r"<servo\b[^>]*>", element)]
    elif kind == "servo":
        names = [attribute(servo, "name") for servo in airframe.servos]
        number = attribute(element, "no")
        if name not in names and number is not None:  # takes the place of the servo numbered so
            for index, servo in enumerate(airframe.servos):
                old = attribute(servo, "name")
                if attribute(servo, "no") == number and old:
                    airframe.servos[index] = element
                    airframe.laws = [
                        x.replace(f'servo="{old}"', f'servo="{name}"') for x in airframe.laws
                    ]
                    return
        _put(airframe.servos, element, f"servo {name}", replaced, rf'<servo name="{name}"')
    elif kind == "command_laws":
        body = element.split(">", 1)[1].rsplit("</command_laws>", 1)[0]
        airframe.laws = [x.strip() for x in re.findall(r"<(?:set|call|let)\b[^>]*>", body)]
    elif kind == "set":
        servo = attribute(element, "servo") or ""
        _put(airframe.laws, element, f"set {servo}", replaced, rf'<set servo="{servo}"')
    elif kind == "call":
        airframe.laws.insert(0, element)
    elif kind == "configure":
        airframe.firmware.append(element)
    else:  # includes and anything else: at the top of the airframe
        airframe.top.append(element)


def examples() -> Iterator[tuple[type[Rule], str, str]]:
    """(rule, "fail" or "pass", snippet) for every example block of every rule."""
    for rule in load_all().values():
        for match in BLOCK.finditer(rule.documentation() + "\n"):
            title = match.group("title").strip()
            kind = "fail" if title.startswith("Failing") else "pass"
            if title.startswith(("Failing", "Passing")):
                yield rule, kind, _dedent(match.group("body"))


def _dedent(body: str) -> str:
    lines = body.rstrip().splitlines()
    indent = min(len(x) - len(x.lstrip()) for x in lines if x.strip())
    return "\n".join(x[indent:] for x in lines)


def _cases() -> list[Any]:
    cases: list[Any] = []
    for rule, kind, snippet in examples():
        marks = []
        known = KNOWN_FAILURES.get((rule.code, kind))
        if known:
            marks.append(pytest.mark.xfail(strict=True, reason=known))
        cases.append(pytest.param(rule, kind, snippet, id=f"{rule.code}-{kind}", marks=marks))
    return cases


def lint_example(rule: type[Rule], snippet: str, root: Path) -> tuple[str, set[str]]:
    """Wrap and lint the snippet inside a Paparazzi tree at ``root``; (airframe, codes)."""
    folder = root / "conf" / "airframes" / "mine"
    for whole_tree in ("conf/modules", "sw"):  # a whole Paparazzi tree: AL003 reports there
        (root / whole_tree).mkdir(parents=True, exist_ok=True)
    for included in INCLUDED:
        (folder / included).parent.mkdir(parents=True, exist_ok=True)
        (folder / included).write_text('<airframe name="part"/>\n')
    context = CONTEXT.get(rule.code, {})
    hexa = context.get("hexa", HEXA)
    assert isinstance(hexa, dict)
    doctype = ""
    if snippet.lstrip().startswith("<!DOCTYPE"):  # a DOCTYPE goes before the root
        doctype, snippet = snippet.strip(), ""
    text = wrap(snippet, hexa) if snippet else wrap("", hexa)
    if "dtd" in context:  # the era's DTD where the tree keeps it, named by the DOCTYPE
        dtd = FIXTURES / "dtd" / str(context["dtd"]) / "airframe.dtd"
        shutil.copyfile(dtd, root / "conf" / "airframes" / "airframe.dtd")
        doctype = doctype or '<!DOCTYPE airframe SYSTEM "../airframe.dtd">'
    if doctype:
        text = text.replace("?>\n", f"?>\n{doctype}\n", 1)
    if "jsbsim" in context:  # the tree's JSBSim models, where NPS loads them from
        models = root / "conf" / "simulator" / "jsbsim" / "aircraft"
        shutil.copytree(JSBSIM_MODELS, models, dirs_exist_ok=True)
    if "folder" in context:
        folder = folder / str(context["folder"])
        folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{rule.code}.xml"
    path.write_text(text)
    options = LintOptions(paparazzi_home=str(root))
    if "geometry" in context:
        options.geometry = load_geometry(str(GEOMETRIES / str(context["geometry"])))
    if "normalization" in context:
        options.normalization = str(context["normalization"])
    if "fix_request" in context:
        fix_request = context["fix_request"]
        assert isinstance(fix_request, FixRequest)
        options = replace(options, fix_request=fix_request)
    report = lint_data(text.encode(), str(path), options)
    return text, {finding.code for finding in report.findings}


def test_every_rule_documents_a_failing_and_a_passing_example() -> None:
    kinds: dict[str, set[str]] = {}
    for rule, kind, _ in examples():
        kinds.setdefault(rule.code, set()).add(kind)
    missing = [code for code in load_all() if kinds.get(code) != {"fail", "pass"}]
    assert missing == []


@pytest.mark.parametrize(("rule", "kind", "snippet"), _cases())
def test_documented_example(rule: type[Rule], kind: str, snippet: str, tmp_path: Path) -> None:
    text, codes = lint_example(rule, snippet, tmp_path)
    if kind == "fail":
        assert rule.code in codes, f"the failing example does not report {rule.code}:\n{text}"
    else:
        assert rule.code not in codes, f"the passing example reports {rule.code}:\n{text}"


def test_wrap_replaces_what_the_snippet_names() -> None:
    text = wrap('<define name="YAW_COEF" value="{ 0, 0, 0, 0 }"/>')
    assert text.count('name="YAW_COEF"') == 1 and "{ 0, 0, 0, 0 }" in text
    hexa = wrap('<define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, 72}"/>')
    assert '<define name="NB_MOTOR" value="6"/>' in hexa
    typed = wrap('<define name="TYPE" value="QUAD_X"/>')
    assert "ROLL_COEF" not in typed and "motor_mixing.commands[3]" in typed
