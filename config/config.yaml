# thesis-repro workflow configuration (snakemake --configfile config/config.yaml).
# Units: in, lbf, s. Model, fidelities and designs live in their own files.
model_file: config/model.yaml
fidelities_file: config/fidelities.yaml
designs_file: config/designs.yaml

designs: [free_end, ideal_1, ideal_10, ideal_100,
          flywheel_1, flywheel_2, flywheel_3,
          elastomer_1, elastomer_2,
          roller_1, roller_2, roller_4, roller_5, roller_6, roller_7, roller_8, roller_9]
speeds_rpm: [1500, 2000, 2500, 3000, 3500, 4000, 4500, 5000, 5500, 6000]   # rev/min
fidelities: [thesis, corrected]
results_dir: results
