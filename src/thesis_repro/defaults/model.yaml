# The 19-point lumped-mass crankshaft of the thesis (Chapter Two, Table 2, and the
# "Free End Crankshaft Bending Response Code" of Appendix A), as data.
# Units: inch (in), pound-force (lbf), second (s); mass in lbf*s^2/in.
# Every field's unit is also declared in src/thesis_repro/config/schemas/model.schema.yaml.

shaft:
  n_points: 19                 # Pts, mass points (1 = pulley end, 19 = rear end)
  outer_diameter: 2.25         # OD, in
  inner_diameter: 0.0          # ID, in
  element_length: 1.025        # Length, in (point spacing = beam element length)
  youngs_modulus: 3.0e+7       # E, lbf/in^2
  weight_density: 0.28         # lbf/in^3 (RO = weight_density / gravity)
  gravity: 386.0               # gr, in/s^2
  damping_ratio: 0.003         # ZETACS, dimensionless (inter-point damping CD)

# Crank-web masses replace the uniform segment mass (listing: "addition of counterweights").
# `code` is what the listing uses (the default); `table2` is Table 2 of the text.
crank_web_masses:
  code:
    - {points: [3, 17], mass: 0.009566}          # lbf*s^2/in
    - {points: [5, 7, 13, 15], mass: 0.0045781}  # lbf*s^2/in
    - {points: [9, 11], mass: 0.00735787}        # lbf*s^2/in
  table2:
    - {points: [3, 17], mass: 0.009566}          # lbf*s^2/in
    - {points: [5, 7, 13, 15], mass: 0.002956}   # lbf*s^2/in
    - {points: [9, 11], mass: 0.004578}          # lbf*s^2/in

# Reciprocating piston/connecting-rod mass added at the crank pins.
piston_mass_addition:
  points: [4, 8, 12, 16]
  mass: 0.00239                # lbf*s^2/in

# Rotary inertia of a crank web: II = m/12 (a^2 + b^2) + m d^2 (listing lines II(3) ...).
crank_web_inertia:
  - {points: [3, 17], a: 3.0, b: 0.75, d: 1.25}         # in, in, in
  - {points: [5, 7, 13, 15], a: 2.25, b: 1.0, d: 0.8}   # in, in, in
  - {points: [9, 11], a: 2.5, b: 0.75, d: 0.5}          # in, in, in

# Piston points carry their mass at the crank radius: II += m r^2.
piston_inertia_radius: 1.6     # in

bearings:
  points: [2, 6, 10, 14, 18]
  stiffness: 1.0e+6            # Ksp, lbf/in
  damping: 0.05                # damp, lbf*s/in

# Constant external forces (none in the crankshaft; the thesis's static beam test uses one).
static_loads: []                # list of {point, force}; force in lbf along +y

excitation:
  max_torque: 2000.0           # Tmax, lbf*in
  crank_radius: 1.6            # Rcr, in
  rod_length: 3.55             # Lcr, in
  small_force: 40.0            # Fsm, lbf (force in the 520-560 deg region)
  exhaust_torque_fraction: -0.1   # dimensionless, torque = fraction * Tmax (190-640 deg)
  tail_torque_fraction: 0.4       # dimensionless, torque = fraction * Tmax * sin(2 angle) (640-720 deg)
  cosine_offset: 1.0e-5        # rad, added inside the connecting-rod cosine
  # Piecewise breakpoints of the Force subroutine over the 4-pi cycle.
  breakpoints_listing: [3.14159, 3.31612, 6.10865, 6.45772, 9.07571, 9.77384, 11.1701, 12.56637]  # rad, as printed
  breakpoints_deg: [180, 190, 350, 370, 520, 560, 640, 720]   # deg, the text's angles
  listing_pi: 3.14159          # dimensionless, the listing's pi
  # Firing schemes: the piston points and the phase (units of pi rad) added to the crank
  # angle of each; the connecting-rod force acts on these points.
  firing:
    listing:                   # the code: 90 deg apart inside the 4-pi cycle
      - {point: 4, phase: 0.0}
      - {point: 16, phase: 0.5}
      - {point: 8, phase: 1.0}
      - {point: 12, phase: 1.5}
    text:                      # the text: order 4-1-3-2, 180 deg apart
      - {point: 16, phase: 0.0}
      - {point: 4, phase: 3.0}
      - {point: 12, phase: 2.0}
      - {point: 8, phase: 1.0}
