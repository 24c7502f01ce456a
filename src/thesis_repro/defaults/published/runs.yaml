# Run configurations of the published tables.
#
# For every block of a published table (table x printed design heading) this file names a
# run, and for every run two configurations:
#
#   as_run      the run that reproduces the printed numbers, as established by the
#               reproduction audit (docs/reproduction-notes.md#which-run-produced-which-table);
#   as_printed  the configuration of the Appendix A listing exactly as printed.
#
# Every entry below comes from the audit notes and the listings, never from the published
# values (rule of the project: config/published/table*.csv are reference data only).
#
# A configuration ("spec") is
#   design:  an entry of config/designs.yaml
#   set:     overrides in `thesis-repro simulate --set KEY=VALUE` form (no `rpm`)
#   rpm:     per-speed changes, {RPM: {design: ..., set: [...]} or {unreproducible: REASON}};
#            a per-speed `set` is applied after the spec's `set`
#   unreproducible: REASON  instead of design/set: nothing reproduces this block
#   variant: directory name of the extra runs (default: as_run / as_printed)
#   note:    free text
# A spec whose effective configuration equals a plain workflow run
# (results/runs/{fidelity}/{design}/{rpm}.nc) uses that file; any other is simulated by
# workflow/rules/simulate.smk to results/runs/{fidelity}/{design}/{variant}/{rpm}.nc.
# Runs of absorber types that do not exist yet name them in `requires`; their cells are
# reported as pending until the designs are defined in config/designs.yaml.
# Validated against src/thesis_repro/config/schemas/runs.schema.yaml, then against the workflow
# configuration and the published tables (thesis_repro.reproduction.run_plan), by thesis-repro diff
# and every Snakemake run.

fidelity: thesis          # the fidelity these configurations are meant for

runs:
  free_end:
    title: Free End
    as_run:
      design: free_end
      set: [t_skip=0.9]
      rpm:
        5500: {set: [t_skip=0.8]}
        6000: {unreproducible: "no window reproduces it: the T_skip = 0.9 s window of 4096 samples does not fit before T9 (docs/reproduction-notes.md#which-run-produced-which-table)"}
      note: bdamp = 0, T_skip = 0.9 s (0.8 s at 5500 RPM)
    as_printed:
      design: free_end
      note: >-
        T_skip = 0.7 s as in every listing, bdamp = 0 (the design). The printed "Free End"
        listing itself has bdamp = 10 (it is the theoretical-damper program); that
        configuration is the plain Ideal Damper = 10 run.

  ideal_1:
    title: Ideal Damper = 1
    as_run:
      design: ideal_1
      rpm:
        1500: {design: ideal_10, note: "the Ideal 1 rows at 1500-2500 RPM are bdamp = 10 runs"}
        2000: {design: ideal_10, note: "the Ideal 1 rows at 1500-2500 RPM are bdamp = 10 runs"}
        2500: {design: ideal_10, note: "the Ideal 1 rows at 1500-2500 RPM are bdamp = 10 runs"}
      note: bdamp = 1, T_skip = 0.7 s; at 1500-2500 RPM bdamp = 10
    as_printed: {design: ideal_1, note: "bdamp = 1, T_skip = 0.7 s"}

  ideal_10:
    title: Ideal Damper = 10
    as_run:
      design: ideal_10
      rpm:
        1500: {unreproducible: &ideal_10_searched "not reproduced: the forensic search (config/forensics/ideal_10.yaml: 58 candidates, 232 cases) found no candidate within tolerance; the best ranked (bdamp = 100, forces from the first stage, T_skip 0.7 s) has 13 of 16 cells outside, 16.4 % off at most; the smallest largest error is 15.9 % (bdamp = 1000 without the translational term) (results/forensics/ideal_10.csv)"}
        2000: {unreproducible: *ideal_10_searched}
        2500: {unreproducible: *ideal_10_searched}
        # Our finding, not the audit's: the bit-exact port gives 2.178432, 0.139583, 1.670965,
        # 0.075867 (bdamp 10, T_skip 0.7), up to 0.24 % off; T_skip 0.75-0.9, bdamp 1 or 100 and
        # the none/velocity translational terms are 0.3-16 % off, and the printed max 10th lies
        # outside the range of every bdamp from 1 to 100.
        # At 3500 rev/min three of the four printed cells are within 0.07 % of a bdamp = 100 run (the
        # max 10th 0.67 % off): a row of the bdamp = 100 run printed in the bdamp = 10 table, or a
        # typo, rather than another program.
        3500: {unreproducible: "not reproduced: bdamp 10 at T_skip 0.7 is up to 0.24 % off; the forensic search (config/forensics/ideal_10.yaml: 58 candidates, 232 cases) found no candidate within tolerance (results/forensics/ideal_10.csv); the printed max 10th exceeds the values of both bdamp 1 and 100"}
      note: bdamp = 10, T_skip = 0.7 s (3000 RPM and up, except 3500)
    as_printed: {design: ideal_10, note: "bdamp = 10, T_skip = 0.7 s"}

  ideal_100:
    title: Ideal Damper = 100
    as_run:
      design: ideal_100
      rpm:
        1500: {unreproducible: &ideal_100_searched "not reproduced: the forensic search (config/forensics/ideal_100.yaml: 58 candidates, 174 cases) found no candidate within tolerance; the best ranked (bdamp = 10, the text's firing order, T_skip 0.8 s) has 22 of 24 cells outside, 38.2 % off at most; the smallest largest error is 37.0 % (bdamp = 1000, T_skip 0.8 s) (results/forensics/ideal_100.csv)"}
        2000: {unreproducible: *ideal_100_searched}
        2500: {unreproducible: *ideal_100_searched}
      note: bdamp = 100, T_skip = 0.7 s (3000 RPM and up)
    as_printed: {design: ideal_100, note: "bdamp = 100, T_skip = 0.7 s"}

  # Flywheels: solid disks ODF = 7.92, 7.50, 6.7 in; the listing's thickness is INTEGER
  # (1, 1.25 -> 1, 2 in). The printed flywheel listing itself has ODF = 8, IDF = 4, Lf = 1.
  flywheel_1:
    title: Flywheel Design 1
    requires: flywheel
    as_run: {design: flywheel_1, note: "solid disk 7.92 x 1 in, T_skip = 0.7 s"}
    as_printed: {design: flywheel_1, note: "T_skip = 0.7 s; the printed listing has ODF = 8, IDF = 4, Lf = 1"}
  flywheel_2:
    title: Flywheel Design 2
    requires: flywheel
    as_run: {design: flywheel_2, note: "solid disk 7.50 x 1.25 in, thickness INTEGER (1 in), T_skip = 0.7 s"}
    as_printed: {design: flywheel_2, note: "T_skip = 0.7 s; the printed listing has ODF = 8, IDF = 4, Lf = 1"}
  flywheel_3:
    title: Flywheel Design 3
    requires: flywheel
    as_run: {design: flywheel_3, note: "solid disk 6.7 x 2 in, T_skip = 0.7 s"}
    as_printed: {design: flywheel_3, note: "T_skip = 0.7 s; the printed listing has ODF = 8, IDF = 4, Lf = 1"}

  # Elastomers: the printed program diverges (Table 5 is not reproducible).
  elastomer_1:
    title: Elastomer Design 1
    requires: elastomer
    as_run:
      unreproducible: >-
        the printed elastomer program diverges to Inf/NaN within ~35 steps (docs/reproduction-notes.md#the-elastomer-program-diverges), and
        the forensic search (config/forensics/elastomer_1.yaml: 66 candidates, 660 cases; 62 of them
        diverge) found no candidate within tolerance; the best ranked has 74 of 78 cells outside
        (582 % off at most), the smallest largest error is 546 % (results/forensics/elastomer_1.csv)
    as_printed: &elastomer_diverges
      unreproducible: >-
        the printed elastomer program diverges to Inf/NaN within ~35 steps: the disk-ring
        beam element is far too stiff for dt = 1 us (omega*dt ~ 4.5 > 2.83, the RK4 limit)
        (docs/reproduction-notes.md#the-elastomer-program-diverges)
  elastomer_2:
    title: Elastomer Design 2
    requires: elastomer
    as_run:
      unreproducible: >-
        the printed elastomer program diverges to Inf/NaN within ~35 steps (docs/reproduction-notes.md#the-elastomer-program-diverges), and
        the forensic search (config/forensics/elastomer_2.yaml: 132 candidates, 1320 cases; 124 of
        them diverge) found no candidate within tolerance; the best ranked has 76 of 80 cells outside
        (929 % off at most), the smallest largest error is 30.7 % (the text's DL = 0.15 in, every cell
        outside) (results/forensics/elastomer_2.csv)
    as_printed: *elastomer_diverges

  # Rollers: the roller listing has the `T <= 0.7` skip commented out (window from the
  # first sample); the tables were made with the skip restored.
  roller_1:
    title: Roller Design 1
    requires: roller
    as_run: {design: roller_1, note: "the skip restored at T_skip = 0.7 s"}
    as_printed: &roller_no_skip {design: roller_1, set: [t_skip=0.0], note: "skip commented out: window from the first sample"}
  roller_2:
    title: Roller Design 2
    requires: roller
    as_run: {design: roller_2, note: "the skip restored at T_skip = 0.7 s"}
    as_printed: {<<: *roller_no_skip, design: roller_2}
  roller_4:
    title: Roller Design 4
    requires: roller
    as_run: {design: roller_4, note: "the skip restored at T_skip = 0.7 s"}
    as_printed: {<<: *roller_no_skip, design: roller_4}
  roller_5:
    title: Roller Design 5
    requires: roller
    as_run: {design: roller_5, note: "the skip restored at T_skip = 0.7 s"}
    as_printed: {<<: *roller_no_skip, design: roller_5}
  roller_6:
    title: Roller Design 6
    requires: roller
    as_run: {design: roller_6, note: "the skip restored at T_skip = 0.7 s"}
    as_printed: {<<: *roller_no_skip, design: roller_6}
  roller_7:
    title: Roller Design 7
    requires: roller
    as_run:
      design: roller_7
      set: [t_skip=0.8]
      rpm: &window_late_6000
        6000: {unreproducible: "the T_skip >= 0.8 s window of 4096 samples does not fit before T9 at 6000 RPM (as for the Free End, docs/reproduction-notes.md#which-run-produced-which-table)"}
      note: T_skip = 0.8 s
    as_printed: {<<: *roller_no_skip, design: roller_7}
  roller_8:
    title: Roller Design 8
    requires: roller
    as_run:
      design: roller_8
      set: [t_skip=0.8]
      rpm: *window_late_6000
      note: T_skip = 0.8 s
    as_printed: {<<: *roller_no_skip, design: roller_8}
  roller_9:
    title: Roller Design 9
    requires: roller
    as_run:
      design: roller_9
      set: [t_skip=0.9]
      rpm:
        5500: {set: [t_skip=0.8]}
        6000: {unreproducible: "the T_skip >= 0.8 s window of 4096 samples does not fit before T9 at 6000 RPM (as for the Free End, docs/reproduction-notes.md#which-run-produced-which-table)"}
      note: T_skip = 0.9 s (0.8 s at 5500 RPM)
    as_printed: {<<: *roller_no_skip, design: roller_9}

# Which run each printed block is: table -> {printed design heading: run}, or
# {heading: {10: run, 19: run}} when the columns of the two mass points differ.
# `increase_over` (peak tables): the printed increase of a design is its peak minus the
# peak of this block at the same point and frequency.
tables:
  3: {blocks: {free_end: free_end, ideal_1: ideal_1, ideal_10: ideal_10, ideal_100: ideal_100}}
  4: {blocks: {free_end: free_end, flywheel_1: flywheel_1, flywheel_2: flywheel_2, flywheel_3: flywheel_3}}
  5: {blocks: {free_end: free_end, elastomer_1: elastomer_1, elastomer_2: elastomer_2}}
  6:
    blocks:
      free_end: {10: elastomer_1, 19: free_end}
      elastomer_1: {10: free_end, 19: elastomer_1}
    increase_over: free_end
    note: >-
      the tenth-point column headed "Elastomer Design 1" holds the free-end peaks, so the one
      headed "Free End" holds Elastomer Design 1's (docs/reproduction-notes.md#typing-errors-and-misprinted-headings)
  7: {blocks: {free_end: free_end, roller_1: roller_1, roller_2: roller_2}}
  8: {blocks: {free_end: free_end, roller_4: roller_4, roller_5: roller_5, roller_6: roller_6}}
  9: {blocks: {free_end: free_end, roller_7: roller_7, roller_8: roller_8, roller_9: roller_9}}
  10:
    blocks: {free_end: free_end, roller_9: roller_9}
    increase_over: free_end
  11: {blocks: {free_end: free_end, ideal_100: ideal_100, flywheel_2: flywheel_2, elastomer_2: elastomer_2, roller_9: roller_9}}
