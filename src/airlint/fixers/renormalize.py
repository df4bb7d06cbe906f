"""Re-normalization of a table to another convention (AL602)."""

from __future__ import annotations

from dataclasses import dataclass

from airlint.findings import Fix
from airlint.fixers.style import entry_edits, gain_text, integer_table
from airlint.math.conventions import ENTRY_TOLERANCE
from airlint.math.layout import Geometry
from airlint.model.coefs import CoefArray
from airlint.model.mixing import ARRAY_NAMES, MixingTable
from airlint.source.scanner import Document


@dataclass(frozen=True)
class Renormalization:
    """The convention a table follows and, when provable, the fix to the requested one."""

    current: str
    fix: Fix | None
    why_not: str = ""


def renormalize(
    document: Document, table: MixingTable, geometry: Geometry | None, target: str
) -> Renormalization | None:
    """Recompute the table under ``target`` from the declared (else implied) layout, at its SCALE
    (with the declared rotors' thrust and torque factors).

    None when the table already follows ``target`` or follows no known convention. An implied
    layout is used only where it determines the new table: a wiki table gives the layout in
    metres; paparazzi and per-axis tables give it up to scale (per-axis also up to aspect), so
    under every convention and model the table fits, the new table must be the same. From an
    implied layout, entries carry the source table's rounding: within 1 of the exact ones.
    """
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    old = integer_table(table)
    ct, km = mixmath.geometry_factors(geometry) if geometry is not None else (None, None)
    if old is None or table.type_define is not None or table.legacy:
        return None
    try:
        if geometry is not None:
            if len(geometry.rotors) != old.nb_motor:
                return None
            xs, ys, spins = list(geometry.xs), list(geometry.ys), list(geometry.spins)
            fits = mixmath.fits_for(old, xs, ys, spins, ct=ct, km=km)
        else:
            readback = mixmath.read_back(old.roll, old.pitch, old.yaw, old.thrust, old.scale)
            if readback.rank < 3:
                return None
            xs, ys = list(readback.positions[:, 0]), list(readback.positions[:, 1])
            spins, fits = list(readback.spins), readback.fits
    except (ValueError, mixmath.LayoutError):
        return None
    if not fits or fits[0].max_error > ENTRY_TOLERANCE:
        return None
    if any(fit.normalization == target and fit.max_error <= ENTRY_TOLERANCE for fit in fits):
        return None
    best = fits[0]
    sources = [fit for fit in fits if fit.max_error <= ENTRY_TOLERANCE]
    current = " or ".join(dict.fromkeys(fit.normalization for fit in sources))
    try:
        new = mixmath.compute_table(xs, ys, spins, target, old.scale, best.model, ct=ct, km=km)
        doubt = ""
        for fit in sources:
            layouts = [(xs, ys)] + ([] if geometry else _unknowns(fit.normalization, xs, ys))
            if any(
                mixmath.compute_table(vx, vy, spins, target, old.scale, fit.model, ct=ct, km=km)
                != new
                for vx, vy in layouts
            ):
                doubt = (
                    f"as a {fit.normalization} table ({fit.model}) it gives another {target} table"
                )
                break
    except mixmath.LayoutError as error:
        return Renormalization(current, None, f"the layout has no {target} table: {error}")
    if doubt:
        hint = "" if geometry else "; declare the layout with --geometry"
        return Renormalization(current, None, doubt + hint)
    edits = [
        edit
        for name, values in zip(ARRAY_NAMES, new.columns)
        for edit in entry_edits(document, _array(table, name), values)
    ]
    factors = mixmath.gain_factors(old, new)
    source = geometry.source if geometry is not None else "the implied layout"
    return Renormalization(
        current,
        Fix(
            "unsafe",
            f"re-normalize the table from {best.normalization} to {target} ({source}, "
            f"{best.model} model, SCALE {old.scale}): {gain_text(factors)}",
            tuple(edits),
        ),
    )


def _array(table: MixingTable, name: str) -> CoefArray:
    array = table.arrays[name]
    assert array is not None
    return array


def _unknowns(
    normalization: str, xs: list[float], ys: list[float]
) -> list[tuple[list[float], list[float]]]:
    """Other layouts that the same table could come from under ``normalization``."""
    if normalization == "wiki":
        return []
    scaled = [([x * k for x in xs], [y * k for y in ys]) for k in (0.5, 2.0)]
    if normalization == "per-axis":
        scaled += [([x * k for x in xs], ys) for k in (0.7, 1.4)]
    return scaled
