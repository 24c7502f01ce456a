"""The generated kernel sources are pinned: any change to the generated code fails here.

The thesis fidelity is the original program bit for bit, and its kernel is generated Python
source (:func:`thesis_repro.solver.kernel.generate_source`): a refactor of the generator must
leave every byte of it unchanged. This test pins the SHA-256 of the source of a representative
set of specialisations — the thesis fidelity (float32, integer moments) and the corrected one
(float64), 19 and 20 chain points, every coupling kind of the absorbers, constants baked into
the code and per-lane forces, and the float64 division variants — without compiling anything.

The specialisations come from the shipped designs through :func:`thesis_repro.solver.batch.plan`
with one case each (a family of one reads every coefficient per lane, so the source depends on
the structure only, not on the configuration's values), or are derived from those by hand where
no shipped design has the structure (the spring coupling, baked constants). A deliberate change
of the generated code updates :data:`PINNED` in the same commit, saying why.
"""

from __future__ import annotations

import hashlib

import pytest

from thesis_repro.config.case import case_config
from thesis_repro.model.absorbers.base import (
    COUPLING_CENTRIFUGAL,
    COUPLING_DAMPER_FORCE,
    COUPLING_SPRING,
    COUPLING_VISCOUS,
    COUPLING_VOIGT,
    COUPLING_VOIGT_LISTING,
)
from thesis_repro.solver import batch, kernel

#: SHA-256 of the generated source of each specialisation of :func:`specialisation`.
PINNED = {
    "thesis_free_end": "451e275e24f2d8ecc3f5b7885664948f6e88df7727a1b53846f823e5cb46fff6",
    "corrected_free_end": "f77357ff227d81a30128a4cee10d28c4c3b3981f176ef6d7d5a9a13e9ad6ee1c",
    "thesis_roller": "82fd924954d51a8cdd7d4df8e5160dde01fa8dc7b355d6c15f08a449d5f0c1c9",
    "thesis_elastomer_20_points": "415b91a13fe9a37e71b8395f92e066d53351d6e20b8d3b3615a4ba8b96af0af9",
    "corrected_elastomer": "4c7ea66ca1772aee6d4c4fae862c88d98f785a2512af32b46575562e11da5810",
    "corrected_spring": "ab7d6a560ad7f88a61b603059022c83e3773b9677e6ee2234317a77cdda814d8",
    "thesis_baked_per_lane_forces": "62051a22c2649b3887e86debe331a750c309b73ba62477834825b644c5f77dcf",
    "corrected_native_division": "a3e97e904cfda059084a293eadb948b1affe0aa904428ff54da0b42eae1ca96d",
    "corrected_reciprocal_division": "5a3deb90d1cb0fac2b4178eb17132562d9cd49dba6b70dcd244a53a836ea3355",
}


def design_spec(config, design: str, fidelity: str, rpm: float = 4000) -> kernel.Spec:
    """The kernel specification of one case of ``design`` (a batch of one lane)."""
    batches, _ = batch.plan([case_config(config, design, rpm, fidelity)], lanes=1)
    return batches[0].spec


def specialisation(config, name: str) -> kernel.Spec:
    """The specialisation called ``name`` (a key of :data:`PINNED`)."""
    if name == "thesis_free_end":
        return design_spec(config, "free_end", "thesis")
    if name == "corrected_free_end":
        return design_spec(config, "free_end", "corrected")
    if name == "thesis_roller":
        return design_spec(config, "roller_1", "thesis")
    if name == "thesis_elastomer_20_points":
        return design_spec(config, "elastomer_1", "thesis")
    if name == "corrected_elastomer":
        return design_spec(config, "elastomer_1", "corrected")
    if name == "corrected_spring":  # a spring between the rear point's rotation and the extra DOF
        spec = design_spec(config, "roller_1", "corrected")
        rear, extra = 2 * spec.n_points - 1, 2 * spec.n_points
        return spec._replace(couplings=((COUPLING_SPRING, rear, extra, -1), *spec.couplings))._replace(
            slots=spec.slots + (("l",),) * 4)
    if name == "thesis_baked_per_lane_forces":  # every third coefficient a constant, 16 lanes at several speeds
        spec = design_spec(config, "free_end", "thesis")
        slots = tuple(("c", 0.5 + index / 64) if index % 3 == 0 else slot for index, slot in enumerate(spec.slots))
        return spec._replace(lanes=16, shared_force=False, slots=slots)
    if name == "corrected_native_division":
        return design_spec(config, "roller_1", "corrected")._replace(lanes=8, division="native")
    if name == "corrected_reciprocal_division":
        return design_spec(config, "roller_1", "corrected")._replace(lanes=8, division="reciprocal")
    raise KeyError(name)


def source_hash(spec: kernel.Spec) -> str:
    return hashlib.sha256(kernel.generate_source(spec).encode()).hexdigest()


@pytest.mark.parametrize("name", sorted(PINNED))
def test_generated_source_is_pinned(project_config, name):
    assert source_hash(specialisation(project_config, name)) == PINNED[name], (
        f"the generated kernel source of {name!r} changed: a refactor of the generator must keep it "
        f"byte-identical (the thesis fidelity is bit for bit the original program)")


def test_the_pinned_set_covers_what_it_claims(project_config):
    """The set has both working dtypes, 19 and 20 points, integer moments, every coupling kind,
    baked constants, per-lane forces and every division."""
    specs = [specialisation(project_config, name) for name in PINNED]
    assert {s.float32 for s in specs} == {True, False}
    assert {s.n_points for s in specs} == {19, 20}
    assert {s.integer_moments for s in specs} == {True, False}
    assert {kind for s in specs for kind, *_ in s.couplings} == {
        COUPLING_VISCOUS, COUPLING_CENTRIFUGAL, COUPLING_VOIGT, COUPLING_VOIGT_LISTING,
        COUPLING_DAMPER_FORCE, COUPLING_SPRING}
    assert any(slot[0] == "c" for s in specs for slot in s.slots)
    assert {s.shared_force for s in specs} == {True, False}
    assert {s.division for s in specs} == {"exact", "native", "reciprocal"}


def test_a_changed_specialisation_changes_the_hash(project_config):
    """Negative control: one changed coefficient constant, or one lane more, is another source."""
    spec = specialisation(project_config, "thesis_baked_per_lane_forces")
    assert source_hash(spec) == PINNED["thesis_baked_per_lane_forces"]
    changed = spec._replace(slots=(("c", 0.25),) + spec.slots[1:])
    assert source_hash(changed) != source_hash(spec)
    assert source_hash(spec._replace(lanes=8)) != source_hash(spec)
