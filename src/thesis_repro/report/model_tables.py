"""Tables 1 and 2 of the thesis, regenerated from the model configuration.

Table 1 is the numbering of the state vector (``Y`` of the listing, Table 1 of the text);
Table 2 the mass points: type, mass, non-crankshaft additions and weight, computed by
:func:`thesis_repro.model.build_crankshaft` for the code's crank-web masses and for the
text's (Table 2 option), beside the printed values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import build_crankshaft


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


@dataclass(frozen=True)
class MassTable:
    """Table 2 as computed: per-point rows and total weights [lb] of both mass sets."""

    rows: list[dict]
    total_weight_code: float
    total_weight_table2: float


def mass_table(model_config: dict) -> MassTable:
    """Masses [lbf·s²/in] and weights [lb] of every point for the code's and Table 2's
    crank-web masses (float64, the listing's formulas). Weight = mass × gravity."""
    gravity = float(model_config["shaft"]["gravity"])
    addition = model_config["piston_mass_addition"]
    code = build_crankshaft(model_config, np.float64, listing_pi=True, crank_web_masses="code")
    text = build_crankshaft(model_config, np.float64, listing_pi=True, crank_web_masses="table2")
    rows = []
    for index, kind in enumerate(point_types(model_config)):
        point = index + 1
        added = float(addition["mass"]) if point in addition["points"] else 0.0
        rows.append({"point": point, "type": kind, "mass_code": float(code.mass[index]) - added,
                     "mass_table2": float(text.mass[index]) - added, "addition": added,
                     "weight_code": float(code.mass[index]) * gravity,
                     "weight_table2": float(text.mass[index]) * gravity})
    return MassTable(rows, float(np.sum(code.mass)) * gravity, float(np.sum(text.mass)) * gravity)
