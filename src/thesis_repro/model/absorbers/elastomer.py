"""The elastomer damper (thesis Chapter Three, "Elastomer Damper"; Chapter Four, Table 5;
Appendix A, "Elastomer Damper added Crankshaft Bending Response Code").

A steel disk (point 19, diameter ODD, thickness DL) carries an inertial ring (outer and
inner diameter ODIR, IDIR, length LIR) on an elastomer layer of thickness h. The
elastomer is a Voigt solid (Chapter Three): σ = G' ε + μ dε/dt with μ = G''/ω, the strain of
a tilt being ε = (r/h)(sin θ₁ − sin θ₂) (disk angle θ₁, ring angle θ₂).

**The listing** (thesis fidelity) makes the ring a 20th chain point, joined to the disk by a
*beam element* with the disk's section (``L(19) = DL``, ``EI(19)`` of a 10 in steel disk),
and adds the elastomer torque ``0.25*Darea*arm*(Gp*strain + mu*arm/thick*(Y(78)-Y(80)))``.
That element is far too stiff for dt = 1 µs (ω·dt ≈ 4.5 > 2.83,
docs/reproduction-notes.md#the-elastomer-program-diverges): the printed program diverges to
Inf/NaN within ~35 steps, so Table 5 cannot come from it. Its
other departures from the text, each a switch (docs/fidelity-switches.md):

* ``elastomer_joint``: ``listing_beam`` — the beam element above, and the ring's equations as
  printed: translation ``(VL(20) + CD(19)*(Y(18)-Y(20)))/Mass(20)`` (the velocities of points 9
  and 10, not 19 and 20) and rotation without ``−ML(20)``; ``elastomer_only`` — the ring
  translates with the disk (rigid in translation, its mass added to point 19) and rotates
  on the elastomer alone, as Figure 8 draws it.
* ``elastomer_disk_moment``: ``listing`` — the disk rotation uses ``+ML(19)`` and no
  ``MR(19)``; ``beam`` — eq. (2), M^R − M^L.
* ``elastomer_ring_damping_sign``: ``listing`` — the ring receives
  ``mu*arm/thick*(Y(80)-Y(78))``, the same sign as the disk, which feeds energy in;
  ``dissipative`` — action and reaction.
* ``elastomer_mu_precedence``: ``mu = Gpp / 2*pi*100`` evaluates left to right,
  (G''/2)·π·100 = 251.3, instead of G''/(2π·100) = 0.00255.
* ``elastomer_geometry``: ``listing`` — ``arm = (ODIR-IDIR)/2 + IDIR`` (6.125 in for a
  10 in ring: beyond its 5 in radius), the torque ``0.25*Darea*arm*(G' arm/h Δsin θ)``,
  ``L(20) = DL`` (LIR unused), ``II(20)`` with ODD, and ``II(9)`` of the crank webs with
  ``2.25**2`` instead of the other listings' ``2.5**2``; ``exact`` — the torque of a tilted
  annular layer, T = (I_a/h)(G' Δsin θ + μ Δω) with I_a = π(R_o⁴ − R_i⁴)/4 (the second
  moment of the elastomer annulus), the ring of length LIR and its own diameters.

Both fidelities keep the listing's centrifugal term on the ring,
``−arm*sin(Y(79))*mass(20)*omega**2``, with the arm of the chosen geometry. The moduli are
used as printed (G' = 2.00, G'' = 1.60, "100 Hz"): the text gives no unit and the listing
uses them as lbf/in²; Vitron A's published moduli of that size are in MPa (1 MPa = 145 psi),
which would make the mount 145 times stiffer. Not a switch: a design parameter.
"""

from __future__ import annotations

import numpy as np

from thesis_repro.model.absorbers.base import (
    COUPLING_CENTRIFUGAL,
    COUPLING_DAMPER_FORCE,
    COUPLING_VOIGT,
    COUPLING_VOIGT_LISTING,
    Assembly,
    Coupling,
    Parameter,
    Switch,
    replace_rear_point,
)
from thesis_repro.model.crankshaft import append_point, circular_section, disk_inertia, element_flexibilities

NAME = "elastomer"

_positive = dict(minimum=0.0, exclusive_minimum=True)
PARAMETERS = {
    "ODD": Parameter(unit="in", description="disk outer diameter (listing ODD)", **_positive),
    "DL": Parameter(unit="in", description="disk thickness along the shaft (listing DL)", **_positive),
    "ODIR": Parameter(unit="in", description="inertial ring outer diameter (listing ODIR)", **_positive),
    "IDIR": Parameter(unit="in", description="inertial ring inner diameter (listing IDIR)", minimum=0.0),
    "LIR": Parameter(unit="in", description="inertial ring length along the shaft (listing LIR)", **_positive),
    "thick": Parameter(unit="in", description="elastomer layer thickness h (listing thick)", **_positive),
    "Gp": Parameter(unit="lbf/in^2", description="elastomer storage modulus G' (listing Gp)", **_positive),
    "Gpp": Parameter(unit="lbf/in^2", description="elastomer loss modulus G'' (listing Gpp)", minimum=0.0),
    "test_frequency": Parameter(unit="Hz", description="frequency of the moduli; mu = G''/(2 pi f)", **_positive),
}

SWITCHES = {
    "elastomer_joint": Switch(
        allowed=("listing_beam", "elastomer_only"), thesis="listing_beam", corrected="elastomer_only",
        meaning="ring = point 20 on a beam element with the disk's section (the listing, with its ring "
                "equations) or joined to the disk by the elastomer alone"),
    "elastomer_disk_moment": Switch(
        allowed=("listing", "beam"), thesis="listing", corrected="beam",
        meaning="disk rotation (ML(19) - ...)/II(19): +ML and no MR (the listing) or MR - ML"),
    "elastomer_ring_damping_sign": Switch(
        allowed=("listing", "dissipative"), thesis="listing", corrected="dissipative",
        meaning="the ring gets mu*arm/thick*(Y(80)-Y(78)) (the listing: anti-dissipative) or action-reaction"),
    "elastomer_mu_precedence": Switch(
        allowed=(True, False), thesis=True, corrected=False,
        meaning="mu = Gpp / 2*pi*100 evaluated left to right (= 251.3, the listing) or Gpp / (2 pi 100)"),
    "elastomer_geometry": Switch(
        allowed=("listing", "exact"), thesis="listing", corrected="exact",
        meaning="the listing's arm = (ODIR-IDIR)/2 + IDIR, L(20) = DL, II(20) with ODD and II(9) with "
                "2.25**2, or the exact annulus"),
}

#: The crank-web inertia line of the elastomer listing: II(9) = (Mass(9)/12)*(2.25**2 + 0.75**2)
#: + Mass(9)*0.5**2 (the other listings have 2.5**2); it applies to points 9 and 11.
LISTING_WEB_INERTIA = {"points": (9, 11), "a": 2.25, "b": 0.75, "d": 0.5}


def check_geometry(design: dict) -> str | None:
    """A message for an impossible elastomer damper (in), else ``None``."""
    if design["IDIR"] >= design["ODIR"]:
        return (f"field 'IDIR': ring inner diameter {design['IDIR']!r} in must be smaller "
                f"than ODIR = {design['ODIR']!r} in")
    if design["ODIR"] > design["ODD"]:
        return (f"field 'ODIR': ring outer diameter {design['ODIR']!r} in exceeds the disk "
                f"diameter ODD = {design['ODD']!r} in")
    return None


def assemble(model, params, switches, rpm):
    """Attach disk, elastomer and ring to the crankshaft (see the module docstring)."""
    f = model.dtype.type
    pi, ro = model.pi, model.mass_density
    p = {key: f(value) for key, value in params.items()}
    listing_geometry = switches["elastomer_geometry"] == "listing"
    omega = f(rpm) * f(2) * pi / f(60)                             # omega = Speed*2*pi/60 [rad/s]
    if switches["elastomer_mu_precedence"]:
        mu = p["Gpp"] / f(2) * pi * f(p["test_frequency"])          # mu = Gpp / 2*pi*100 (left to right)
    else:
        mu = p["Gpp"] / (f(2) * pi * p["test_frequency"])           # mu = G''/ω [lbf·s/in²]

    if listing_geometry:
        model = _listing_web_inertia(model)
    disk_area, _ = circular_section(p["ODD"], f(0), pi)
    disk_mass = p["DL"] * disk_area * ro                            # Mass(19) = L(19)*AREA(19)*RO
    disk_ii = disk_inertia(disk_mass, p["DL"], ro, pi, p["ODD"], f(0))
    ring_area, _ = circular_section(p["ODIR"], p["IDIR"], pi)      # Darea
    ring_length = p["DL"] if listing_geometry else p["LIR"]        # L(20) = DL in the listing
    ring_mass = ring_length * ring_area * ro
    ring_ii = disk_inertia(ring_mass, ring_length, ro, pi, p["ODD"] if listing_geometry else p["ODIR"], p["IDIR"])
    if listing_geometry:
        arm = (p["ODIR"] - p["IDIR"]) / 2 + p["IDIR"]              # arm = (ODIR-IDIR)/2 + IDIR
        voigt = (f(0.25) * ring_area * arm, p["Gp"], arm / p["thick"], mu * arm / p["thick"])
    else:
        arm = (p["ODIR"] + p["IDIR"]) / 4                          # mean radius of the layer
        outer, inner = p["ODIR"] / 2, p["IDIR"] / 2
        second_moment = pi * (outer ** 4 - inner ** 4) / 4          # I_a of the annulus [in⁴]
        voigt = (second_moment / p["thick"], p["Gp"], f(1), mu)
    n = model.n_points
    disk = n - 1
    if switches["elastomer_joint"] == "listing_beam":
        chain = replace_rear_point(model, disk_mass, disk_ii)
        _, _, _, disk_ei = element_flexibilities(p["DL"], model.youngs_modulus, pi, p["ODD"], f(0))
        chain = append_point(chain, ring_mass, ring_ii, p["DL"], disk_ei)   # L(19) = DL, EI(19) of the disk
        ring_rotation = 2 * (n + 1) - 1                                       # DOF of θ20 in a 20-point chain
        disk_rotation = (n + 1) + disk
        ring = n                                                              # point 20, 0-based
        right, left, left_damper = (chain.moment_right_factor.copy(), chain.moment_left_factor.copy(),
                                    chain.left_damper_factor.copy())
        right[ring] = left[ring] = 0         # ring rotation: -arm*sin(..)*... + elastomer, no ML(20)
        left_damper[ring] = 0                # ring translation: CD(19)*(Y(18)-Y(20)) instead, below
        chain = chain.with_updates(moment_right_factor=right, moment_left_factor=left,
                                   left_damper_factor=left_damper)
        couplings = [Coupling(COUPLING_DAMPER_FORCE, ring, 8, (chain.internal_damping[disk],), dof_c=9)]
        extra = {}
    else:
        chain = replace_rear_point(model, disk_mass + ring_mass, disk_ii)   # rigid in translation
        disk_rotation = n + disk
        ring_rotation = 2 * n                                               # the extra DOF
        couplings = []
        extra = {"extra_dof_names": ("ring_rotation",), "extra_inertia": (ring_ii,)}
    if switches["elastomer_disk_moment"] == "listing":
        right, left = chain.moment_right_factor.copy(), chain.moment_left_factor.copy()
        right[disk], left[disk] = 0, -1      # (ML(19) - ...)/II(19): +ML, no MR
        chain = chain.with_updates(moment_right_factor=right, moment_left_factor=left)
    kind = COUPLING_VOIGT_LISTING if switches["elastomer_ring_damping_sign"] == "listing" else COUPLING_VOIGT
    couplings += [
        Coupling(COUPLING_CENTRIFUGAL, ring_rotation, ring_rotation, (arm * ring_mass, omega * omega)),
        Coupling(kind, disk_rotation, ring_rotation, voigt),
    ]
    return Assembly(chain=chain, couplings=tuple(couplings), **extra)


def _listing_web_inertia(model):
    """The elastomer listing's II(9) = II(11) = (Mass(9)/12)*(2.25**2 + 0.75**2) + Mass(9)*0.5**2."""
    f = model.dtype.type
    a, b, d = (f(LISTING_WEB_INERTIA[k]) for k in ("a", "b", "d"))
    inertia = model.inertia.copy()
    for point in LISTING_WEB_INERTIA["points"]:
        m = model.mass[point - 1]
        inertia[point - 1] = (m / 12) * (a * a + b * b) + m * (d * d)
    return model.with_updates(inertia=np.asarray(inertia, dtype=model.dtype))
