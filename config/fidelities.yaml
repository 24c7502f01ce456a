# The two fidelities. Every difference between them is a named switch; see
# docs/fidelity-switches.md for what each one means and where it comes from.
thesis:
  description: >-
    The Appendix A listings as they ran: float32 arithmetic in the listing's operation
    order and all of the listing's quirks; output window = first 4096 samples after T > t_skip.
  switches:
    float32: true                 # REAL = 4-byte arithmetic
    time_drift: true              # T accumulated as T = T + D1*.5 in working precision
    integer_moments: true         # ML, MR implicitly INTEGER: truncated toward zero
    listing_pi: true              # pi = 3.14159 and the printed breakpoints
    first_stage_zero_force: true  # the very first RK stage sees Fcrwp = 0
    bdamp_translation: displacement  # the listing's "- bdamp*Y(37)": a spring of bdamp lbf/in
    firing: listing               # phases 0, pi/2, pi, 3pi/2 (90 deg)
    crank_web_masses: code        # Mass(5) = 0.0045781, Mass(9) = 0.00735787
    # absorber switches (docs/fidelity-switches.md, "Absorber switches")
    flywheel_integer_dimensions: true  # IDF, Lf implicitly INTEGER: Lf = 1.25 stores 1, (IDF/2) integer division
    roller_translation: missing   # the rollers' mass is not in point 19's equations (F = ma for 20 commented out)
    roller_petroff_radius: diameter  # friction (viscous/clearen)*2*pi*Lr*ODR**3: the diameter where Petroff has r
    roller_properties: listing    # the listing's excent, II(20), II(19) and one-roller DOF with a factor 2
    elastomer_joint: listing_beam      # ring = point 20 on a beam element with the disk's section
    elastomer_disk_moment: listing     # (ML(19) - ...)/II(19): +ML, no MR
    elastomer_ring_damping_sign: listing  # ring gets mu*arm/thick*(Y(80)-Y(78)): anti-dissipative
    elastomer_mu_precedence: true      # mu = Gpp / 2*pi*100 = 251.3 (left to right)
    elastomer_geometry: listing        # arm = (ODIR-IDIR)/2 + IDIR, L(20) = DL, II(20) with ODD, II(9) with 2.25**2
  solver:
    dt: 1.0e-6                    # s, RK4 step D1
    t_start: 1.0e-6               # s, the listing's T = .000001
    sample_every: 200             # RK4 steps between samples (T8 / D1)
    sample_offset: 1              # first sample at step 1 (T7 = 9E9 prints at once)
    n_samples: 4096               # samples in the output window
    window: after_skip            # first n_samples samples with T > t_skip
    t_skip: 0.7                   # s (drifting listing time T)
    revolutions: 150              # run ends at T9 = revolutions / (rpm / 60)
    amplitude_limit: 1.0          # in or rad; a norm of all positions beyond this stops the run as diverged
corrected:
  description: >-
    The physics done right: float64, exact time t = n dt, real moments, a velocity damper,
    180 deg firing in the text's 4-1-3-2 order; window = last 4096 samples before 150 revolutions.
  switches:
    float32: false
    time_drift: false
    integer_moments: false
    listing_pi: false
    first_stage_zero_force: false
    bdamp_translation: velocity
    firing: text
    crank_web_masses: code
    flywheel_integer_dimensions: false
    roller_translation: with_case
    roller_petroff_radius: radius
    roller_properties: consistent
    elastomer_joint: elastomer_only
    elastomer_disk_moment: beam
    elastomer_ring_damping_sign: dissipative
    elastomer_mu_precedence: false
    elastomer_geometry: exact
  solver:
    dt: 1.0e-6
    t_start: 0.0
    sample_every: 200
    sample_offset: 0
    n_samples: 4096
    window: before_end
    t_skip: 0.0
    revolutions: 150
    amplitude_limit: 1.0
