"""The viscous roller damper (thesis Chapter Three, "Viscous Roller Damper" and "Mathematical
Roller Damper Model"; Chapter Four, "Viscous Roller Damper"; Tables 7–10; Appendix A,
"Viscous Roller Damper added Crankshaft Bending Response Code"; Appendix B).

A steel case (disk ODF × Lf) replaces mass point 19. It holds ``n_rollers`` cavities of
diameter ODC drilled across it, perpendicular to the shaft, at distance d from the axis;
each holds a roller of diameter ODR and length Lr in a fluid of viscosity ``viscous`` (a design
gives ODR as the listing does, or the radial clearance of the fluid film, ODR = ODC − 2·clearance). A
roller is a tube (bore IDR = ODR − 2·tube_wall) whose bore is half filled, so its centre of
mass is off its axis. One extra DOF, the roller angle θ_R (listing ``Y(77)``), joins the
chain. The equations of the listing (Chapter Three: J_case θ'' = T_input − T_friction,
J_roller θ_R'' = T_friction − T_centrifugal) are::

    YD(J,76) = (-ML(19) - (viscous/clearen)*2*pi*Lr*ODR**3*(Y(76)-Y(78))) / II(19)
    YD(J,78) = ((viscous/clearen)*2*pi*Lr*ODR**3*(Y(76)-Y(78))
                - 2*excent*arm*Mass(20)*sin(Y(77))*omega**2) / II(20)

modelled as a viscous coupling (kernel ``COUPLING_VISCOUS``, c = (viscous/clearen)*2*pi*
Lr*ODR**3 between θ19 and θ_R) and a centrifugal torque on θ_R (``COUPLING_CENTRIFUGAL``,
K = 2*excent*arm*Mass(20), Ω² = omega**2, omega = Speed*2*pi/60). Both coefficients are
computed in the working dtype in the listing's left-to-right order, so the float32 build is
the listing bit for bit. The point-19 translation is ``(VL(19) + CD(18)*(Y(36)-Y(38))) /
Mass(19)``: no ground term (``bdamp`` is not used by this listing), and CD(18) is
recomputed from the case mass Mass(19).

Listing properties (every variable is REAL: ``Lf`` and ``Lr`` are declared, unlike the
flywheel listing's INTEGER ``Lf``; RO = .28/gr)::

    IDR = ODR - 0.0625            excent = (4*IDR)/(3*pi)        clearen = ODC/2 - ODR/2
    arm = d + ODR/2 - clearen     AREA(19) = pi*(ODF**2)/4       Massfly = L(19)*AREA(19)*RO
    Mcavity = (pi/4)*(0.75**2)*4*4*RO                            Mass(19) = Massfly - Mcavity
    II(19) = (Mass(19)/48)*(3*ODF**2 + 4*Lf**2) - 2*(((Mcavity/4)/8)*ODC**2 + ((Mcavity/4)*d**2))
    masscyl2 = (pi*(ODR**2 - IDR**2)/4)*Lr*RO                    masshaf2 = RO*Lr*.5*(pi*IDR**2)/4
    AREA(20) = pi*(ODR**2 - IDR**2)/4 + .5*(pi/4*IDR**2)         Mass(20) = Lr*AREA(20)*RO
    II(20) = masscyl2/8*(ODR**2 - IDR**2) + .5*masshaf2*((IDR/2)**2) + masshaf2*excent**2

Here 0.0625 = 2·tube_wall, ``0.75`` = ODC and ``4*4`` = Lr × n_rollers for every thesis
design; the listing's factor 2 is read as n_rollers/2, the rollers whose axes are parallel
to the bending axis (for n equally spaced rollers Σcos²φ = n/2).

Quirks, each a switch (docs/fidelity-switches.md, "Absorber switches"):

* ``roller_translation``: ``missing`` — the rollers' mass is in neither equation of point 19
  ("F = ma for 20" is commented out, and ``YD(J,39)`` would have overwritten θ1 anyway);
  ``with_case`` — the rollers, held by a film of a few thousandths of an inch, move with the
  case: m_19 = M_case + n·m_R in eq. (1), CD(18) from m_19, and
  J_19 = J_case + (n/2)(m_R d² + J_T): the centres of the rollers parallel to the bending
  axis are at d from it (their spin is θ_R), the perpendicular ones tilt bodily (J_T, the
  roller's inertia about a transverse axis through its centre).
* ``roller_petroff_radius``: ``diameter`` — the listing's torque coefficient uses ODR**3;
  ``radius`` — Petroff's T = 2π μ r³ L ω / c with r = ODR/2 (the text's "r = bearing
  radius"; the text's printed T = (μ/c) 4π² r² N L / 60 has lost one power of r).
* ``roller_properties``: ``listing`` — the formulas above: excent is the half-disk centroid
  4r/(3π) with the diameter IDR for r and multiplies the whole roller mass Mass(20); II(20)
  has ODR² − IDR² where a tube has ODR² + IDR², and adds masshaf2·excent² to an inertia
  already taken about the roller axis; II(19) applies the disk formula to Mass(19), whose
  cavities are removed already, and subtracts the parallel cavities again (the perpendicular
  ones not at all); the one roller DOF has one roller's inertia and friction but the
  centrifugal torque of two; the arm is d + ODR/2 − clearen. ``consistent`` — first moment
  S = masshaf2 · 4(IDR/2)/(3π), arm R = d (the text: "distance from roller's center to
  crankshaft center"), J_R = masscyl2 (ODR² + IDR²)/8 + masshaf2 (IDR/2)²/2,
  J_case = Massfly (3 ODF² + 4 Lf²)/48 − (n/2) m_c (ODC²/8 + d²) − (n/2) m_c (ODC²/16 + Lr²/12)
  with m_c = Mcavity/n, and the DOF lumps the n/2 active rollers: inertia (n/2) J_R,
  friction (n/2) c, centrifugal (n/2) S R Ω².

Not modelled in either fidelity (the text's and the listing's model): the centrifugal torque
acts on the absolute roller angle, sin θ_R, with no reaction on the case; the lubrication
regime is Petroff's concentric film throughout.
"""

from __future__ import annotations

import math

from thesis_repro.model.absorbers.base import (
    COUPLING_CENTRIFUGAL,
    COUPLING_VISCOUS,
    Assembly,
    Coupling,
    Parameter,
    Switch,
    replace_rear_point,
)
from thesis_repro.model.crankshaft import circular_section

NAME = "roller"

PARAMETERS = {
    "ODF": Parameter(unit="in", description="case outer diameter (listing ODF)", minimum=0.0, exclusive_minimum=True),
    "Lf": Parameter(unit="in", description="case thickness along the shaft (listing Lf, REAL)",
                    minimum=0.0, exclusive_minimum=True),
    "d": Parameter(unit="in", description="distance of the cavity centres from the shaft axis (listing d)",
                   minimum=0.0),
    "ODC": Parameter(unit="in", description="cavity diameter (listing ODC)", minimum=0.0, exclusive_minimum=True),
    "ODR": Parameter(unit="in", description="roller outer diameter (listing ODR); radial clearance "
                                            "= ODC/2 - ODR/2 (give ODR or clearance)", minimum=0.0,
                     exclusive_minimum=True, required=False),
    "clearance": Parameter(unit="in", description="radial clearance between roller and cavity, the fluid film: "
                                                  "ODR = ODC - 2*clearance (give clearance or ODR)",
                           minimum=0.0, exclusive_minimum=True, required=False),
    "Lr": Parameter(unit="in", description="roller and cavity length (listing Lr)", minimum=0.0,
                    exclusive_minimum=True),
    "tube_wall": Parameter(unit="in", description="radial wall of the roller tube: IDR = ODR - 2*tube_wall "
                                                  "(listing IDR = ODR - 0.0625)", minimum=0.0),
    "n_rollers": Parameter(unit="1", description="number of cavities and rollers, equally spaced (the "
                                                 "listing's 4 in Mcavity; its factor 2 = n_rollers/2)",
                           minimum=2.0),
    "viscous": Parameter(unit="lbf*s/in^2 (reyn)", description="dynamic viscosity of the fluid "
                                                               "(listing viscous)", minimum=0.0),
}

SWITCHES = {
    "roller_translation": Switch(
        allowed=("missing", "with_case"), thesis="missing", corrected="with_case",
        meaning="the rollers' mass absent from point 19's equations (the listing's F = ma for point 20 "
                "commented out) or riding with the case"),
    "roller_petroff_radius": Switch(
        allowed=("diameter", "radius"), thesis="diameter", corrected="radius",
        meaning="Petroff friction torque with ODR**3 (the listing: the diameter where Petroff has r) or r**3"),
    "roller_properties": Switch(
        allowed=("listing", "consistent"), thesis="listing", corrected="consistent",
        meaning="the listing's excent, II(20), II(19) and one-roller DOF with a factor 2, or consistent "
                "mass properties of the n/2 active rollers"),
}


def roller_diameter(design: dict) -> float:
    """The roller's outer diameter ODR [in]: as given, or ODC − 2·clearance from the radial clearance."""
    if "ODR" in design:
        return design["ODR"]
    return design["ODC"] - 2 * design["clearance"]


def check_geometry(design: dict) -> str | None:
    """A message naming the field if the roller, cavities and case cannot be built, else ``None``.

    Lengths in in. Rejected: a roller not narrower than its cavity (clearance ≤ 0), a tube
    wall leaving no bore, a cavity wider than the case is thick, a roller longer than the
    case diameter, a fractional roller count, cavities holding more than the case's volume,
    and cavities removing more rotary inertia than the case has (listing II(19) ≤ 0). The
    cavity centre d is not checked against ODF/2: the thesis's d = 7 in lies outside its
    8 in case.
    """
    given = [k for k in ("ODR", "clearance") if k in design]
    if len(given) != 1:
        return (f"fields 'ODR', 'clearance': give exactly one (the roller diameter ODR in, or the radial clearance "
                f"in, ODR = ODC - 2*clearance); {'both are' if given else 'neither is'} given")
    if "clearance" in design and not design["clearance"] < design["ODC"] / 2:
        return (f"field 'clearance': {design['clearance']!r} in leaves no roller in the cavity ODC = "
                f"{design['ODC']!r} in (must be < ODC/2)")
    odf, lf, d, odc, lr = (design[k] for k in ("ODF", "Lf", "d", "ODC", "Lr"))
    odr = roller_diameter(design)
    n = design["n_rollers"]
    if not odr < odc:
        return (f"field 'ODR': roller diameter {odr!r} in must be smaller than the cavity diameter "
                f"ODC = {odc!r} in (radial clearance ODC/2 - ODR/2 = {(odc - odr) / 2:g} in must be > 0)")
    if design["tube_wall"] > odr / 2:
        return (f"field 'tube_wall': {design['tube_wall']!r} in exceeds the roller radius ODR/2 = {odr / 2!r} in "
                f"(bore IDR = ODR - 2*tube_wall must not be negative)")
    if not odc < lf:
        return (f"field 'ODC': cavity diameter {odc!r} in must be smaller than the case thickness Lf = {lf!r} in "
                f"(the cavities are drilled across the case)")
    if lr > odf:
        return f"field 'Lr': roller length {lr!r} in exceeds the case diameter ODF = {odf!r} in"
    if n != int(n):
        return f"field 'n_rollers': {n!r} is not a whole number of rollers"
    if not n * odc ** 2 * lr < odf ** 2 * lf:
        return (f"fields 'n_rollers', 'ODC', 'Lr': {n:g} cavities of {odc!r} in x {lr!r} in hold more than the "
                f"volume of the {odf!r} in x {lf!r} in case")
    cavity = math.pi / 4 * odc ** 2 * lr  # one cavity's volume; inertias below per unit density
    case_volume = math.pi / 4 * odf ** 2 * lf - n * cavity
    case_inertia = case_volume / 48 * (3 * odf ** 2 + 4 * lf ** 2) - n / 2 * cavity * (odc ** 2 / 8 + d ** 2)
    if not case_inertia > 0:
        return (f"field 'd': cavities at d = {d!r} in remove more rotary inertia than the case has "
                f"(listing II(19) = {case_inertia:.4g} in^5 x RO <= 0)")
    return None


def assemble(model, params, switches, rpm):
    """The roller case at point 19 and one roller DOF (module docstring); ``rpm`` in rev/min.

    Returns the :class:`~thesis_repro.model.absorbers.base.Assembly` with the changed point 19, the
    roller DOF (inertia lbf·in·s²), the viscous coupling c [lbf·in·s/rad] and the
    centrifugal torque K [lbf·s²·in], Ω² [1/s²].
    """
    f = model.dtype.type
    pi, ro = model.pi, model.mass_density
    params = {**params, "ODR": roller_diameter(params)}  # a design given by its clearance: ODR = ODC - 2*clearance
    odf, lf, d, odc, odr, lr, wall, n, viscous = (
        f(params[k]) for k in ("ODF", "Lf", "d", "ODC", "ODR", "Lr", "tube_wall", "n_rollers", "viscous"))
    pairs = n / 2                                    # the listing's factor 2
    idr = odr - 2 * wall                             # IDR = ODR - 0.0625
    clearen = odc / 2 - odr / 2                      # clearen = ODC/2 - ODR/2
    omega = f(rpm) * 2 * pi / 60                     # omega = Speed*2*pi/60  [rad/s]

    # the case ("Computed Flywheel values")
    area_case, _ = circular_section(odf, f(0), pi)   # AREA(19) = pi*(ODF**2)/4
    mass_fly = lf * area_case * ro                   # Massfly = L(19)*AREA(19)*RO
    mass_cavity = pi / 4 * (odc * odc) * lr * n * ro  # Mcavity = (pi/4)*(0.75**2)*4*4*RO
    mass_case = mass_fly - mass_cavity               # Mass(19) = Massfly - Mcavity
    one_cavity = mass_cavity / n                     # Mcavity/4
    disk_factor = 3 * (odf * odf) + 4 * (lf * lf)    # 3*ODF**2 + 4*Lf**2

    # one roller ("Computed Roller values")
    annulus = odr * odr - idr * idr                  # ODR**2 - IDR**2
    mass_tube = pi * annulus / 4 * lr * ro           # masscyl2 = (pi*(ODR**2 - IDR**2)/4)*Lr*RO
    mass_half = ro * lr * 0.5 * (pi * (idr * idr)) / 4  # masshaf2 = RO*Lr*.5*(pi*IDR**2)/4
    area_roller = pi * annulus / 4 + 0.5 * (pi / 4 * (idr * idr))  # AREA(20)
    mass_roller = lr * area_roller * ro              # Mass(20) = Lr*AREA(20)*RO
    core_radius = idr / 2

    if switches["roller_properties"] == "listing":
        eccentricity = 4 * idr / (3 * pi)            # excent = (4*IDR)/(3*pi)
        eccentric_mass = mass_roller                 # ... *Mass(20)
        arm = d + odr / 2 - clearen                  # arm = d + ODR/2 - clearen
        case_inertia = (mass_case / 48 * disk_factor
                        - pairs * (one_cavity / 8 * (odc * odc) + one_cavity * (d * d)))  # II(19)
        roller_inertia = (mass_tube / 8 * annulus + 0.5 * mass_half * (core_radius * core_radius)
                          + mass_half * (eccentricity * eccentricity))                    # II(20)
        active = f(1)                                # one roller's inertia and friction
    else:  # consistent
        eccentricity = 4 * core_radius / (3 * pi)    # half-disk centroid 4r/(3 pi), r = IDR/2
        eccentric_mass = mass_half                   # the tube is concentric
        arm = d                                      # text: R = roller centre to shaft centre
        case_inertia = (mass_fly / 48 * disk_factor
                        - pairs * one_cavity * (odc * odc / 8 + d * d)
                        - pairs * one_cavity * (odc * odc / 16 + lr * lr / 12))
        roller_inertia = mass_tube * (odr * odr + idr * idr) / 8 + mass_half * (core_radius * core_radius) / 2
        active = pairs                               # the DOF lumps the n/2 active rollers

    mode = switches["roller_translation"]
    if mode == "missing":
        point_mass, point_inertia = mass_case, case_inertia
    else:  # with_case
        transverse = (mass_tube * ((odr * odr + idr * idr) / 16 + lr * lr / 12)
                      + mass_half * (idr * idr / 16 + lr * lr / 12))   # J_T about a transverse axis
        point_mass = mass_case + n * mass_roller
        point_inertia = case_inertia + pairs * (mass_roller * (d * d) + transverse)

    if switches["roller_petroff_radius"] == "diameter":
        petroff_radius = odr                         # the listing's ODR**3
    else:  # radius
        petroff_radius = odr / 2
    # (viscous/clearen)*2*pi*Lr*ODR**3, left to right; ODR**3 = (ODR*ODR)*ODR
    friction = viscous / clearen * 2 * pi * lr * (petroff_radius * petroff_radius * petroff_radius)
    centrifugal = pairs * eccentricity * arm * eccentric_mass  # 2*excent*arm*Mass(20)

    chain = replace_rear_point(model, point_mass, point_inertia)
    case_dof = 2 * model.n_points - 1                # θ19, the listing's Y(75)
    roller_dof = 2 * model.n_points                  # θ_R, the listing's Y(77)
    couplings = (
        Coupling(COUPLING_VISCOUS, case_dof, roller_dof, (active * friction, f(0))),
        Coupling(COUPLING_CENTRIFUGAL, roller_dof, roller_dof, (centrifugal, omega * omega)),
    )
    return Assembly(chain=chain, extra_dof_names=("roller",), extra_inertia=(active * roller_inertia,),
                    couplings=couplings)
