"""AL206 hover-infeasible: the CG outside the rotors' support."""

from __future__ import annotations

import random

from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, codes, findings


def test_every_rotor_ahead_of_the_cg() -> None:
    data = (FIXTURES / "AL206_hover_infeasible_fail.xml").read_bytes()
    found = [f for f in lint_bytes(data, "x.xml").findings if f.code == "AL206"]
    assert len(found) == 1 and found[0].message.startswith("the implied layout cannot hover")


def test_a_centred_layout_hovers() -> None:
    assert codes(findings(QUAD_X)) == []


def test_a_motor_mixing_table_of_a_layout_beside_the_cg() -> None:
    """A badly conditioned layout: the table motor_mixing.py gives is judged by its layout
    (AL206), not as a table that fits none (AL203)."""
    from airlint.math import mixmath  # noqa: PLC0415 (numpy, through mixmath)

    x, y, spins = [-0.4, -0.2, -0.5, 0.1], [0.7, 1.5, 0.9, 0.5], [1, -1, 1, -1]
    assert not mixmath.hover_feasible(x, y, spins)
    table = mixmath.compute_table(x, y, spins, "paparazzi", 256, "3dof")
    path = FIXTURES / "AL206_cg_outside_motor_mixing_fail.xml"
    data = path.read_bytes()
    for name, column in zip(("ROLL", "PITCH", "YAW", "THRUST"), table.columns):
        text = "{ " + ", ".join(f"{v:4d}" for v in column) + " }"
        assert f'name="{name}_COEF" value="{text}"'.encode() in data
    found = codes(lint_bytes(data, "x.xml").findings)
    assert "AL206" in found and "AL203" not in found


def test_refinement_keeps_off_centre_motor_mixing_tables_consistent() -> None:
    """Over layouts bunched on one side of the CG, every motor_mixing.py table fits its layout,
    so hover is judged: AL206 exactly when the layout cannot hover."""

    from airlint.math import mixmath  # noqa: PLC0415 (numpy, through mixmath)

    rng = random.Random(7)
    judged = 0
    for _ in range(40):
        x = [round(rng.uniform(-0.5, 1.0), 1) for _ in range(4)]
        y = [round(rng.uniform(0.2, 2.0), 1) for _ in range(4)]
        spins = [1, -1, 1, -1]
        try:
            table = mixmath.compute_table(x, y, spins, "paparazzi", 256, "3dof")
        except ValueError:
            continue
        judged += 1
        found = codes(findings([list(c) for c in table.columns]))
        assert "AL203" not in found and "AL207" not in found, (x, y)
        assert ("AL206" in found) == (not mixmath.hover_feasible(x, y, spins)), (x, y)
    assert judged > 20
