# Absorber designs. A design is an entry here: a `type` (one module under
# src/thesis_repro/absorbers/) and that type's parameters, with units.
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
