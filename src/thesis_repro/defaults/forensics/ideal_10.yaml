# Forensic search space of the Ideal Damper = 10 rows that no run reproduces yet (Table 3;
# runs.yaml: ideal_10 at 1500, 2000, 2500 and 3500 rev/min). Read by thesis_repro.studies.forensics.
#
# Every candidate below is a change to the printed theoretical-damper listing ("Free End ...
# Code" of Appendix A, which has bdamp = 10) motivated by the thesis text or the listing; none
# is chosen by looking at the published numbers. Each candidate runs at every speed of the block
# through the normal case path; its distance to the block's published cells is the diff's.
# A candidate is a product of `set` values (entries of `candidates`), each combined with every
# output window of `windows` (window-only variants of one candidate share its trajectory).

block: ideal_10                 # a run of config/published/runs.yaml
speeds_rpm: [1500, 2000, 2500, 3500]
design: ideal_10                # the theoretical-damper design; bdamp is set by every candidate
description: >-
  The Ideal Damper = 10 rows at 1500-2500 and 3500 rev/min: bdamp = 10 at T_skip = 0.7 s (what
  reproduces the rows at 3000 and 4000-6000 rev/min) misses them by 0.2-16 %. The search crosses
  the damping constant with the translational damper term and the output windows the other
  tables were made with, then tries the listing's other free choices one at a time.

# Output windows (the listing's `If (T.le.0.7)` skip and its edits): 0.7 s is every listing's
# skip and reproduces Ideal 1/10/100 at >= 3000 rev/min, Flywheels and Rollers 1-6; 0.9 s
# reproduces the Free End (run by this same program with bdamp = 0) and Roller 9; 0.8 s is the
# window of Rollers 7 and 8 (another edit of the skip line). A window costs no integration: the
# window-only variants of a candidate share its trajectory in the batched kernel.
windows:
  - {t_skip: 0.7}
  - {t_skip: 0.8}
  - {t_skip: 0.9}

candidates:
  - name: damping constant x damper term
    set:
      # The text: "Damping constants of 1, 10, and 100 were used". The audit found that the Ideal 1
      # rows at 1500-2500 rev/min are bdamp = 10 runs, i.e. the low-speed rows of a column can come
      # from the run of the next decade: so the decade above (1000) is a candidate as well.
      bdamp: [1.0, 10.0, 100.0, 1000.0]
      # The listing's translational term `- bdamp*Y(37)` is a displacement (a spring of bdamp
      # lbf/in); Chapter Three calls both terms velocity dampers; Chapter Four says only the
      # rotational term was added (none).
      bdamp_translation: [displacement, velocity, none]
  - name: text firing
    set:
      bdamp: [10.0, 100.0]
      # The text's 4-1-3-2 order 180 deg apart instead of the code's 90 deg phases.
      firing: [text]
  - name: forces at the first stage
    set:
      bdamp: [10.0, 100.0]
      # The connecting-rod forces are first computed at RK stage 2 (static locals start at 0);
      # a program that computed them before the first stage differs from the first step on.
      first_stage_zero_force: [false]
  - name: real moments
    set:
      bdamp: [10.0, 100.0]
      # ML, MR are implicitly INTEGER (truncated to whole in*lbf); declared REAL they are not.
      integer_moments: [false]
  - name: last window before the end of the run
    set:
      bdamp: [10.0, 100.0]
    # The run length: the listing runs to T9 = 150 revolutions; a program that kept the last
    # 4096 samples (instead of the first after the skip) depends on it. Its own trajectory.
    windows:
      - {window: before_end}
  - name: a later, steady-state window
    set:
      bdamp: [10.0, 100.0]
    # Chapter Four: the 4096 points "were taken from the steady state crankshaft vibration". At
    # the low speeds the run to T9 = 150 revolutions is long (6 s at 1500 rev/min), so a later
    # skip fits; 1.5 s is the latest that fits before T9 at 3500 rev/min (2.57 s).
    windows:
      - {t_skip: 1.5}
