# What the report (reports/index.html, thesis_repro.report) computes beyond the workflow's
# own runs: the extra runs of the quirk ablation, the settings of the analyses beyond the
# thesis, and reference values quoted by the thesis text. Validated by
# thesis_repro.report.settings before any job runs. Units: rev/min, Hz, in.

# Ablation of the thesis quirks (docs/reproduction-notes.md): each switch is turned to the value
# below alone, in the as-run configuration of the named published blocks
# (config/published/runs.yaml), and the table error is computed with thesis_repro.diff.
# Kept small on purpose: the blocks and speeds below, not every table at every speed
# (e.g. Table 3 at all speeds would be about 40 cases per switch).
ablation:
  speeds_rpm: [3000, 4000, 5000]          # rev/min; both core blocks reproduce at these speeds
  groups:
    core:                                  # switches of every listing
      runs: [free_end, ideal_100]          # run names of runs.yaml
      tables: [3]
      switches:
        float32: false
        time_drift: false
        integer_moments: false
        listing_pi: false
        first_stage_zero_force: false
        bdamp_translation: velocity
        firing: text
        crank_web_masses: table2           # the text's Table 2 masses (both fidelities use the code's)
    flywheel:
      runs: [flywheel_2]                   # the design whose thickness the INTEGER Lf truncates
      tables: [4]
      switches:
        flywheel_integer_dimensions: false
    roller:
      runs: [roller_1]
      tables: [7]
      switches:
        roller_translation: with_case
        roller_petroff_radius: radius
        roller_properties: consistent

# Evidence of the elastomer listing's divergence: the printed program at these speeds, and
# the RK4 stability of its linearised machine (float64, real moments) with each elastomer
# quirk alone.
elastomer_divergence:
  speeds_rpm: [1500, 4000, 6000]           # rev/min

# Analyses beyond the thesis (docs/beyond-the-thesis.md), for every design the workflow runs.
beyond:
  modes_rpm: 4000                          # rev/min, speed of the modal table (matters for rollers only)
  n_modes: 6
  campbell_rpm: [1500, 6000, 50]           # rev/min: first, last, step
  sweep_rpm: [1500, 6000, 10]              # rev/min: first, last, step (the dense sweep)
  sweep_max_order: 12.0                    # highest engine order of the order tracking

# Absorber tuning (thesis_repro.frequency.tuning): minimise the mean band sum at point 19 over each
# speed range, inside the thesis's envelope; the winner is checked with RK4 at mid range.
tuning:
  n_speeds: 16
  max_evaluations: 120
  ranges_rpm: [[1500, 3000], [3000, 4500], [4500, 6000], [1500, 6000]]
  designs:                                 # design -> parameter -> [low, high] (the type's units)
    flywheel_1: {ODF: [2.25, 8.0], Lf: [0.25, 1.25]}
    roller_7: {viscous: [0.145e-6, 145.0e-6], ODR: [0.65, 0.748]}
    elastomer_1: {Gp: [0.5, 2000.0], thick: [0.02, 0.25]}

# Values the thesis text quotes without tabulating them (overlaid, never computed from).
reference_values:
  resonance: {rpm: 5400, frequency_hz: 374.53, source: "Chapter Two, Testing: resonant peak at 5400 RPM"}
  half_order_peak_hz: {rpm: 4000, frequency_hz: 31.73, source: "Chapter Four, Free End: half order component at 4000 RPM"}
  free_end_4000_range_in:                  # Chapter Four, Free End: vibrational amplitude at 4000 RPM
    10: {high: 0.000441, low: -0.00172, mean: -0.0005}
    19: {high: 0.000595, low: -0.00144, mean: -0.0002}
  psplot_test_hz: [20, 60, 100, 140, 180]  # Chapter Four, PSplot test (Appendix A signal code)
  literature:                              # Chapter One (frequency Hz, rpm if quoted)
    - {frequency_hz: 315, source: "[1] Kamiya et al.: bending vibration from the first cylinder's combustion"}
    - {frequency_hz: 330, source: "[2] Kinoshita et al.: natural bending frequency (hammering test)"}
    - {frequency_hz: 270, rpm: 5400, source: "[3] Ide et al.: third-order bending stress peak"}
    - {frequency_hz: 255, rpm: 5100, source: "[4] Hodgetts: reverse whirl resonance"}
    - {frequency_hz: 425, source: "[4] Hodgetts: second resonant peak"}
    - {frequency_hz: 210, rpm: 4200, source: "[5] Okamura et al.: third-order bending stress (firing test)"}
