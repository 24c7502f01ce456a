# Absorber designs. A design is an entry here: a `type` (one module under
# src/thesis_repro/model/absorbers/) and that type's parameters, with units.
free_end:
  type: theoretical_damper
  title: Free End
  bdamp: 0.0       # lbf*in*s/rad (rotational); the same number is the translational term
ideal_1:
  type: theoretical_damper
  title: Ideal Damper = 1
  bdamp: 1.0       # lbf*in*s/rad
ideal_10:
  type: theoretical_damper
  title: Ideal Damper = 10
  bdamp: 10.0      # lbf*in*s/rad
ideal_100:
  type: theoretical_damper
  title: Ideal Damper = 100
  bdamp: 100.0     # lbf*in*s/rad

# Solid flywheels in place of point 19 (Chapter Four, "Flywheel Test Design Specifications";
# Table 4). The thesis fidelity truncates IDF and Lf to INTEGER as the listing does
# (switch flywheel_integer_dimensions): Design 2 runs as 7.50 x 1 in.
flywheel_1:
  type: flywheel
  title: Flywheel Design 1
  ODF: 7.92        # in, outer diameter
  IDF: 0.0         # in, inner diameter (solid disk)
  Lf: 1.00         # in, thickness
flywheel_2:
  type: flywheel
  title: Flywheel Design 2
  ODF: 7.50        # in
  IDF: 0.0         # in
  Lf: 1.25         # in (the listing's INTEGER Lf stores 1)
flywheel_3:
  type: flywheel
  title: Flywheel Design 3
  ODF: 6.7         # in
  IDF: 0.0         # in
  Lf: 2.0          # in

# Viscous roller dampers in place of point 19 (Chapter Four, "Viscous Roller Test Design
# Specifications" and "Bending Response Code Test Results"; Tables 7-9). Every design shares
# the case of the listing (8 x 1.25 in steel disk, four 0.75 in x 4 in cavities at d = 7 in)
# and varies the fluid and the radial clearance c. The listing computes the clearance from
# the diameters (clearen = ODC/2 - ODR/2), so a design gives ODR = ODC - 2c. Fluids:
# castor oil 145e-6, SAE-AN-06 oil 3.5e-6, water 0.145e-6 reyn. There is no design 3.
roller_1: &roller
  type: roller
  title: Roller Design 1
  ODF: 8.0         # in, case diameter
  Lf: 1.25         # in, case thickness
  d: 7.0           # in, cavity centres from the shaft axis
  ODC: 0.75        # in, cavity diameter
  Lr: 4.0          # in, roller and cavity length
  tube_wall: 0.03125  # in, IDR = ODR - 0.0625
  n_rollers: 4     # cavities and rollers
  viscous: 145.0e-6   # lbf*s/in^2 (reyn), castor oil
  ODR: 0.748       # in, clearance 0.001 in
roller_2:
  <<: *roller
  title: Roller Design 2
  viscous: 145.0e-6   # reyn, castor oil
  ODR: 0.740       # in, clearance 0.005 in
roller_4:
  <<: *roller
  title: Roller Design 4
  viscous: 3.5e-6     # reyn, SAE-AN-06 oil
  ODR: 0.730       # in, clearance 0.01 in
roller_5:
  <<: *roller
  title: Roller Design 5
  viscous: 3.5e-6     # reyn, SAE-AN-06 oil
  ODR: 0.740       # in, clearance 0.005 in
roller_6:
  <<: *roller
  title: Roller Design 6
  viscous: 3.5e-6     # reyn, SAE-AN-06 oil (the listing as printed: viscous = 0.0000035, ODR = 0.748)
  ODR: 0.748       # in, clearance 0.001 in
roller_7:
  <<: *roller
  title: Roller Design 7
  viscous: 0.145e-6   # reyn, water
  ODR: 0.748       # in, clearance 0.001 in
roller_8:
  <<: *roller
  title: Roller Design 8
  viscous: 0.145e-6   # reyn, water
  ODR: 0.650       # in, clearance 0.05 in (Chapter Four; Chapter Five lists 0.005 in)
roller_9:
  <<: *roller
  title: Roller Design 9
  viscous: 0.145e-6   # reyn, water
  ODR: 0.730       # in, clearance 0.01 in

# Elastomer dampers (Chapter Four, "Elastomer Damper Test Design Specifications"; Table 5).
# Disk ODD x DL, elastomer layer `thick`, inertial ring ODIR / IDIR x LIR; Vitron A moduli
# at 100 Hz as printed (G' = 2.00, G'' = 1.60, used by the listing as lbf/in^2).
elastomer_1:
  type: elastomer
  title: Elastomer Design 1
  ODD: 8.0          # in
  DL: 0.5           # in
  ODIR: 8.0         # in
  IDIR: 2.25        # in
  LIR: 0.75         # in
  thick: 0.05       # in
  Gp: 2.0           # lbf/in^2
  Gpp: 1.6          # lbf/in^2
  test_frequency: 100.0   # Hz
elastomer_2:
  type: elastomer
  title: Elastomer Design 2
  description: the text's 0.15 in disk; the printed listing (el260.dat) has DL = 0.75 in
  ODD: 10.0         # in
  DL: 0.15          # in
  ODIR: 10.0        # in
  IDIR: 2.25        # in
  LIR: 1.25         # in
  thick: 0.05       # in
  Gp: 2.0           # lbf/in^2
  Gpp: 1.6          # lbf/in^2
  test_frequency: 100.0   # Hz
