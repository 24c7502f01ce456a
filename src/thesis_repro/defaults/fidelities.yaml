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
    firing: listing               # phases 0, pi/2, pi, 3pi/2 (90 deg)
    crank_web_masses: code        # Mass(5) = 0.0045781, Mass(9) = 0.00735787
    # Each absorber type declares its own quirk switches with their thesis and corrected
    # values (SWITCHES in thesis_repro/model/absorbers/<type>.py, listed in
    # docs/fidelity-switches.md); set one here only to change it.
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
  # Numerics chosen from the modal analysis and measured against the exact steady state
  # (docs/corrected-numerics.md): dt is a quarter of every design's RK4 stability limit (4.06 us);
  # 2 us would be stable but the aliased high-frequency response then misses the steady state
  # (134 of 170 cases within 1e-3 against 168); the run length is today's (measured there).
  switches:
    float32: false
    time_drift: false
    integer_moments: false
    listing_pi: false
    first_stage_zero_force: false
    firing: text
    crank_web_masses: code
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
