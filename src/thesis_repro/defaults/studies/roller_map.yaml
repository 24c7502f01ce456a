# Roller map: the roller absorber (Roller Design 1, config/designs.yaml) over a grid of radial
# clearance x fluid viscosity, 1500-6000 rev/min every 100 rev/min, both fidelities.
# Units: in, lbf, s. Run it (docs/cluster.md: about 1600 cases, 2.6e9 RK4 steps of each fidelity):
#
#   snakemake --profile workflow/profiles/slurm --configfile config/studies/roller_map.yaml
#
# The grid is config only (thesis_repro.config.design_grid): every combination of the values
# below is a design roller_map_{i}_{j} (i: the ODR value, j: the viscosity value), added to
# `designs`; free_end is the reference without absorber.
designs: [free_end]
design_grid:
  base: roller_1
  name: roller_map
  parameters:
    # roller outer diameter [in] from the radial clearance c [in] in the 0.75 in cavity
    # (ODC of roller_1): ODR = ODC - 2 c, for c = 0.0005, 0.001, 0.002, 0.004 in
    ODR: [0.749, 0.748, 0.746, 0.742]
    # dynamic viscosity [lbf*s/in^2 (reyn)]: light oil, castor oil (roller_1), heavy oils
    viscous: [50.0e-6, 145.0e-6, 400.0e-6, 1000.0e-6]
  # the study page (reports/roller_map/roller_map.html): every grid design against the free end,
  # in each third of the speed range [rev/min]
  baseline: free_end
  speed_ranges_rpm: [[1500, 2900], [3000, 4400], [4500, 6000]]
speeds_rpm: [1500, 1600, 1700, 1800, 1900, 2000, 2100, 2200, 2300, 2400, 2500, 2600, 2700, 2800, 2900,
             3000, 3100, 3200, 3300, 3400, 3500, 3600, 3700, 3800, 3900, 4000, 4100, 4200, 4300, 4400,
             4500, 4600, 4700, 4800, 4900, 5000, 5100, 5200, 5300, 5400, 5500, 5600, 5700, 5800, 5900,
             6000]   # rev/min
fidelities: [thesis, corrected]
results_dir: results/studies/roller_map
report_file: reports/roller_map/index.html   # the study's report; its study page goes beside it
