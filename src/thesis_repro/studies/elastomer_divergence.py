"""Evidence of the elastomer listing's divergence (docs/reproduction-notes.md#the-elastomer-program-diverges,
Table 5).

Two computations per elastomer design:

* the printed program (thesis fidelity) at a few speeds: the RK4 step at which the state
  turns non-finite or exceeds the amplitude limit (:class:`thesis_repro.errors.DivergenceError`);
* the RK4 stability of its machine: the linear model (:mod:`thesis_repro.frequency.linear`, float64,
  real moments) with all the listing's elastomer quirks, with each quirk alone on the
  corrected machine, and corrected. RK4 is stable for a mode λ when its amplification
  |R(λ·dt)| = |1 + z + z²/2 + z³/6 + z⁴/24| ≤ 1 (on the imaginary axis: |λ|·dt ≤ 2√2 = 2.83).

:func:`divergence_evidence` returns both as plain data (JSON), written by the workflow to
``results/findings/elastomer_divergence.json``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from thesis_repro.config.case import Case, apply_overrides, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.errors import DivergenceError
from thesis_repro.frequency.linear import linear_model
from thesis_repro.frequency.modal import eigensystem
from thesis_repro.solver.simulate import simulate
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.studies.ablation import override_text

#: The elastomer type's name in config/designs.yaml.
ELASTOMER_TYPE = "elastomer"


def rk4_amplification(eigenvalues, dt: float) -> np.ndarray:
    """|R(λ·dt)| of classical RK4 for each eigenvalue λ [1/s] and step ``dt`` [s] (dimensionless)."""
    z = np.asarray(eigenvalues, dtype=np.complex128) * dt
    return np.abs(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24)


def elastomer_switches(config: Config) -> list[str]:
    """The elastomer switches whose value differs between the thesis and corrected fidelities."""
    thesis, corrected = (config.fidelity(f)["switches"] for f in ("thesis", "corrected"))
    return [s for s in thesis if s.startswith("elastomer_") and thesis[s] != corrected[s]]


def stability(case: Case) -> dict:
    """RK4 stability of ``case``'s linear model at its ``dt``: the largest |λ|·dt, Re λ·dt (> 0:
    the machine itself has a growing motion) and |R(λ·dt)| (> 1: RK4 at this step grows)."""
    eigenvalues, _ = eigensystem(linear_model(case))
    dt = float(case.solver["dt"])
    amplification = rk4_amplification(eigenvalues, dt)
    worst = int(np.argmax(amplification))
    return {"max_abs_lambda_dt": float(np.max(np.abs(eigenvalues)) * dt),
            "max_real_lambda_dt": float(np.max(eigenvalues.real) * dt),
            "max_amplification": float(amplification[worst]),
            "worst_lambda_dt": [float(eigenvalues[worst].real * dt), float(eigenvalues[worst].imag * dt)],
            "stable": bool(amplification[worst] <= 1.0 + 1e-12)}


def machine_variants(config: Config, design: str, rpm: float) -> dict[str, Case]:
    """Label → case: the listing's elastomer (float64, real moments), each quirk alone, corrected."""
    thesis = case_config(config, design, rpm, "thesis")
    variants = {"listing (every elastomer quirk; float64, real moments)":
                apply_overrides(thesis, ["float32=false", "integer_moments=false"])}
    corrected = case_config(config, design, rpm, "corrected")
    for switch in elastomer_switches(config):
        value = override_text(thesis.switches[switch])
        variants[f"corrected + {switch} = {value}"] = apply_overrides(corrected, [f"{switch}={value}"])
    variants["corrected"] = corrected
    return variants


def printed_run(config: Config, design: str, rpm: float) -> Case:
    """The printed program (thesis fidelity) of ``design`` at ``rpm``: where it diverges."""
    case = case_config(config, design, rpm, "thesis")
    try:
        result = simulate(case)
    except DivergenceError as error:
        return {"rpm": rpm, "diverged": True, "step": error.step, "time_s": error.time_s, "error": str(error)}
    return {"rpm": rpm, "diverged": False, "status": result.status, "n_steps": result.n_steps}


def divergence_evidence(config: Config, speeds) -> dict:
    """Both computations (module docstring) for every elastomer design the workflow runs."""
    designs = [name for name in config.designs if config.design(name)["type"] == ELASTOMER_TYPE]
    evidence = {"speeds_rpm": [float(r) for r in speeds], "designs": {}}
    for design in designs:
        evidence["designs"][design] = {
            "title": config.design(design).get("title", design),
            "printed": [printed_run(config, design, float(rpm)) for rpm in speeds],
            "stability": {label: stability(case)
                          for label, case in machine_variants(config, design, float(speeds[0])).items()},
        }
    return evidence


def write_divergence_evidence(config: Config, speeds, path: Path | str) -> Path:
    """Compute :func:`divergence_evidence` and write it as JSON (atomically) to ``path``."""
    return write_text_atomic(json.dumps(divergence_evidence(config, speeds), indent=1) + "\n", path)
