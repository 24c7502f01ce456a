"""Tables 1 and 2 of the thesis, regenerated from the model configuration.

Table 1 is the numbering of the state vector (``Y`` of the listing, Table 1 of the text);
Table 2 the mass points: type, mass, non-crankshaft additions and weight, computed three ways:

* ``code``: :func:`thesis_repro.model.crankshaft.build_crankshaft` with the listing's crank-web masses —
  what the programs ran with (segment mass ``L·π·OD²/4·ρ``);
* ``table2``: the same with the text's Table 2 crank-web masses;
* ``text``: Table 2's own arithmetic — the text's Table 2 crank webs, and a shaft segment
  "2.25 inch diameter by 1.025 inch … weighing 1.45 lbs" (Chapter Two), which is the weight
  ``w·L·OD²`` of a square section of side OD (no π/4); with it the total is the text's
  35.1553 lb.

Masses in lbf·s²/in, weights in lb (mass × gravity), lengths in inch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thesis_repro.model.crankshaft import build_crankshaft


def state_numbering(n_points: int) -> list[dict]:
    """Rows of Table 1: listing indices of y, y', θ, θ' of each point (1-based)."""
    return [{"point": p, "position": f"Y({2 * p - 1})", "velocity": f"Y({2 * p})",
             "angle": f"Y({2 * n_points + 2 * p - 1})", "angular_velocity": f"Y({2 * n_points + 2 * p})"}
            for p in range(1, n_points + 1)]


def point_types(model_config: dict) -> list[str]:
    """Type of each mass point (Free, Bearing, Crank, Piston), as Table 2 names them."""
    n = model_config["shaft"]["n_points"]
    types = ["Free"] * n
    for entry in model_config["crank_web_masses"]["code"]:
        for point in entry["points"]:
            types[point - 1] = "Crank"
    for point in model_config["piston_mass_addition"]["points"]:
        types[point - 1] = "Piston"
    for point in model_config["bearings"]["points"]:
        types[point - 1] = "Bearing"
    return types


def text_segment_mass(model_config: dict) -> float:
    """Mass [lbf·s²/in] of a shaft segment as Table 2 computes it: weight density × L × OD²
    (a square section of side OD) / gravity."""
    shaft = model_config["shaft"]
    return shaft["weight_density"] * shaft["element_length"] * shaft["outer_diameter"] ** 2 / shaft["gravity"]


@dataclass(frozen=True)
class MassTable:
    """Table 2 as computed: per-point rows and the total weights [lb] of the three mass sets."""

    rows: list[dict]
    total_weight_code: float
    total_weight_table2: float
    total_weight_text: float


def mass_table(model_config: dict) -> MassTable:
    """Masses [lbf·s²/in] and weights [lb] of every point for the ``code``, ``table2`` and
    ``text`` mass sets (module docstring); ``mass_*`` exclude the piston addition, ``weight_*``
    include it. Weight = mass × gravity."""
    gravity = float(model_config["shaft"]["gravity"])
    addition = model_config["piston_mass_addition"]
    code = build_crankshaft(model_config, np.float64, listing_pi=True, crank_web_masses="code")
    table2 = build_crankshaft(model_config, np.float64, listing_pi=True, crank_web_masses="table2")
    webs = {p: e["mass"] for e in model_config["crank_web_masses"]["table2"] for p in e["points"]}
    segment = text_segment_mass(model_config)
    rows = []
    for index, kind in enumerate(point_types(model_config)):
        point = index + 1
        added = float(addition["mass"]) if point in addition["points"] else 0.0
        text = float(webs.get(point, segment))
        rows.append({"point": point, "type": kind, "mass_code": float(code.mass[index]) - added,
                     "mass_table2": float(table2.mass[index]) - added, "mass_text": text, "addition": added,
                     "weight_code": float(code.mass[index]) * gravity,
                     "weight_table2": float(table2.mass[index]) * gravity, "weight_text": (text + added) * gravity})
    return MassTable(rows, float(np.sum(code.mass)) * gravity, float(np.sum(table2.mass)) * gravity,
                     sum(r["weight_text"] for r in rows))
