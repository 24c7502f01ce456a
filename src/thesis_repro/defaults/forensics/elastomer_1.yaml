# Forensic search space of Elastomer Design 1 (Table 5, and Table 6, whose tenth-point column
# headed "Free End" holds its peaks). Read by thesis_repro.studies.forensics.
#
# The printed elastomer listing ("Elastomer Damper added ... Code", Appendix A) diverges to
# Inf/NaN within a few steps at every speed (docs/reproduction-notes.md#the-elastomer-program-diverges: the disk-ring beam element is
# far too stiff for dt = 1 us), yet the thesis prints finite, plausible numbers: the program that
# produced them was not the printed one. The candidates are combinations of the listing's
# quirks that the audit found (each a switch of the elastomer type, model/absorbers/elastomer.py,
# docs/fidelity-switches.md), the unit of the moduli and the calculation increment D1. None is
# chosen by looking at the published numbers; a candidate that diverges is a result (ranked last).

block: elastomer_1
speeds_rpm: [1500, 2000, 2500, 3000, 3500, 4000, 4500, 5000, 5500, 6000]
design: elastomer_1
description: >-
  Elastomer Design 1 (8 in disk 0.5 in thick, ring 8 x 2.25 x 0.75 in, 0.05 in of Vitron A):
  every combination of the five quirk switches of the elastomer listing, with the moduli as
  printed (lbf/in^2) and in MPa, then the printed listing with a smaller calculation increment.

windows:
  - {t_skip: 0.7}               # the listing's own skip `If (T.le.0.7)`

candidates:
  - name: listing quirks x moduli unit
    set:
      # The ring as a 20th chain point on a beam element with the disk's section and the ring
      # equations as printed (translation damping on Y(18)-Y(20), no ML(20)), or joined to the disk
      # by the elastomer alone, as Figure 8 draws it.
      elastomer_joint: [listing_beam, elastomer_only]
      # The disk rotation `(ML(19) - ...)/II(19)`: +ML(19) and no MR(19), or eq. (2)'s MR - ML.
      elastomer_disk_moment: [listing, beam]
      # The ring gets `mu*arm/thick*(Y(80)-Y(78))`, the disk's sign (anti-dissipative), or the reaction.
      elastomer_ring_damping_sign: [listing, dissipative]
      # `mu = Gpp / 2*pi*100` is (G''/2)*pi*100 = 251.3 left to right; the text means G''/omega.
      elastomer_mu_precedence: [true, false]
      # arm = (ODIR-IDIR)/2 + IDIR, L(20) = DL, II(20) with ODD, II(9) with 2.25**2 (the listing),
      # or the exact annulus.
      elastomer_geometry: [listing, exact]
    together:
      # The moduli "G' = 2.00 and G'' = 1.60" have no unit in the text and are used as lbf/in^2
      # by the listing; Vitron A's published moduli of that size are in MPa (1 MPa = 145.04 psi).
      - - {Gp: 2.0, Gpp: 1.6}
        - {Gp: 290.08, Gpp: 232.064}
  - name: printed listing, smaller increment
    set:
      # The calculation increment D1 = .000001 is an input line of the listing; the printed
      # program is unstable at it (omega*dt ~ 4.5 > 2.83) and stable below ~6e-7 s. The samples
      # stay every T8 = .0002 s: sample_every = T8/D1 steps.
      dt: [5.0e-7]
      sample_every: [400]
  - name: printed listing, smaller increment (2.5e-7 s)
    set:
      dt: [2.5e-7]
      sample_every: [800]
