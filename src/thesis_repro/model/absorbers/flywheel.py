"""The solid or annular flywheel (thesis Chapter Three, "Solid Flywheel"; Chapter Four,
"Flywheel"; Table 4; Appendix A, "Flywheel added Crankshaft Bending Response Code").

The flywheel replaces mass point 19: a steel disk of outer diameter ODF, inner diameter IDF
and thickness Lf. The listing ("for the flywheel") computes, with RO = .28/gr::

    AREA(19) = pi * (ODF ** 2 - IDF ** 2) / 4                       [in²]
    L(19)    = Lf                                                   [in]
    Mass(19) = L(19) * AREA(19) * RO                                [lbf·s²/in]
    II(19)   = Mass(19) * L(19) ** 2 / 12
               + L(19) * .25 * pi * RO * ((ODF / 2) ** 4 - (IDF / 2) ** 4)   [lbf·in·s²]

i.e. the inertia of a disk about a diameter, M L²/12 + M (r_o² + r_i²)/4, and then loop 110
recomputes CD(18) from the new Mass(19). ``EI(19)``, ``C(19)``, ``g(19)``, ``P(19)`` are
also set but unused: there is no element after point 19. The listing keeps ``bdamp = 0``
(the theoretical damper's term ``- bdamp*Y(N)``), which is omitted here: it adds an exact
zero.

Quirk (switch ``flywheel_integer_dimensions``): ``IDF`` and ``Lf`` are never declared, so
Fortran's implicit typing makes them INTEGER (names starting I–N). The assignment
``Lf = 1.25`` stores 1, and ``(IDF/2)`` is an integer division. With the switch on (thesis
fidelity) both are truncated toward zero as the listing does: the text's 7.50 × 1.25 in
flywheel (Design 2) is run as 7.50 × 1 in, the same thickness as Design 1
(docs/reproduction-notes.md#implicit-integer-variables: this is what reproduces Table 4). Off
(corrected), the dimensions are used as given.
"""

from __future__ import annotations

from thesis_repro.model.absorbers.base import Assembly, Parameter, Switch, replace_rear_point
from thesis_repro.model.crankshaft import circular_section, disk_inertia

NAME = "flywheel"

PARAMETERS = {
    "ODF": Parameter(unit="in", description="flywheel outer diameter (listing ODF)",
                     minimum=0.0, exclusive_minimum=True),
    "IDF": Parameter(unit="in", description="flywheel inner diameter, 0 for a solid disk (listing IDF, "
                                            "implicitly INTEGER)", minimum=0.0),
    "Lf": Parameter(unit="in", description="flywheel thickness along the shaft (listing Lf, implicitly "
                                           "INTEGER)", minimum=0.0, exclusive_minimum=True),
}

SWITCHES = {
    "flywheel_integer_dimensions": Switch(
        allowed=(True, False), thesis=True, corrected=False,
        meaning="IDF and Lf implicitly INTEGER in the listing: Lf = 1.25 stores 1, and IDF/2 is an integer "
                "division"),
}


def check_geometry(design: dict) -> str | None:
    """A message if the annulus has no material (IDF >= ODF, both in), else ``None``."""
    if design["IDF"] >= design["ODF"]:
        return (f"field 'IDF': inner diameter {design['IDF']!r} in must be smaller than the outer "
                f"diameter ODF = {design['ODF']!r} in")
    return None


def fortran_integer(value: float) -> int:
    """The value a Fortran INTEGER variable stores when a real is assigned (truncated toward zero;
    same unit as ``value``, e.g. in)."""
    return int(value)


def _disk(model, odf, idf, idf_inertia, lf):
    """(mass [lbf·s²/in], inertia [lbf·in·s²]) of the disk, in the listing's order and the model's dtype."""
    area, _ = circular_section(odf, idf, model.pi)                          # AREA(19) = pi*(ODF**2 - IDF**2)/4
    mass = lf * area * model.mass_density                                   # Mass(19) = L(19)*AREA(19)*RO
    return mass, disk_inertia(mass, lf, model.mass_density, model.pi, odf, idf_inertia)  # II(19), listing form


def _truncation_note(params, effective: dict, designed, run) -> str:
    """One line: how the INTEGER truncation changes the design (in, and % of mass and inertia)."""
    texts = {"Lf": "Lf = {designed:g} in runs as {value:g} in",
             "IDF": "IDF = {designed:g} in runs as {value:g} in",
             "IDF_inertia": ("the inertia's bore radius IDF/2 = {half:g} in runs as {value_half:g} in "
                             "(integer division)")}
    changes = [texts[name].format(designed=params[name.removesuffix("_inertia")], value=value,
                                  half=params["IDF"] / 2, value_half=value / 2) for name, value in effective.items()]
    mass_change, inertia_change = (100 * (float(r) / float(d) - 1) for r, d in zip(run, designed, strict=False))
    return (f"switch flywheel_integer_dimensions (the listing's INTEGER IDF and Lf): {'; '.join(changes)}: "
            f"mass {mass_change:+.0f} %, rotary inertia {inertia_change:+.0f} % against the design "
            f"(the corrected fidelity runs it as designed)")


def assemble(model, params, switches, rpm):
    """Replace point 19 by the flywheel disk (module docstring; ``rpm`` is not used).

    Under ``flywheel_integer_dimensions`` a design whose IDF or Lf is not a whole inch runs
    truncated: the Assembly's ``effective`` holds ``Lf`` and ``IDF_inertia`` (the diameter
    2·(IDF/2) the inertia sees, in) and a note gives the change of mass and inertia.

    Raises :class:`~thesis_repro.errors.ConfigError` naming the field if the INTEGER
    truncation of the thesis fidelity leaves a flywheel of zero thickness (Lf < 1 in), before
    the simulation starts. (The check depends on a switch, so ``check_geometry``, which sees
    the design alone, cannot make it.)
    """
    f = model.dtype.type
    odf = f(params["ODF"])
    if switches["flywheel_integer_dimensions"]:
        thickness_in = fortran_integer(params["Lf"])   # Lf = 1.25 stores 1
        inner_in = fortran_integer(params["IDF"])
        if thickness_in == 0:
            from thesis_repro.errors import ConfigError  # config imports this package: import at call time

            raise ConfigError(f"field 'Lf': {params['Lf']!r} in truncates to the INTEGER 0 under the switch "
                             f"flywheel_integer_dimensions (the listing's implicit typing): a massless "
                             f"flywheel; use Lf >= 1 in or switch flywheel_integer_dimensions off")
        idf = f(inner_in)
        # (IDF / 2) is INTEGER division: the inertia sees the radius IDF // 2, a diameter 2*(IDF // 2)
        idf_inertia = f(2 * (inner_in // 2))
        lf = f(thickness_in)
    else:
        idf = idf_inertia = f(params["IDF"])
        lf = f(params["Lf"])
    mass, inertia = _disk(model, odf, idf, idf_inertia, lf)
    chain = replace_rear_point(model, mass, inertia)
    effective = {name: float(value) for name, value, designed in
                 (("Lf", lf, params["Lf"]), ("IDF", idf, params["IDF"]), ("IDF_inertia", idf_inertia, params["IDF"]))
                 if value != f(designed)}
    if not effective:
        return Assembly(chain=chain)
    designed = _disk(model, odf, f(params["IDF"]), f(params["IDF"]), f(params["Lf"]))
    return Assembly(chain=chain, notes=(_truncation_note(params, effective, designed, (mass, inertia)),),
                    effective=effective)
