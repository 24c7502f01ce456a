# thesis-repro workflow configuration: what the workflow runs. Units: in, lbf, s.
# The model, fidelities and designs are the shipped files beside this one (model.yaml,
# fidelities.yaml, designs.yaml); a user's configuration (snakemake --configfile mine.yaml,
# thesis-repro --config mine.yaml) is merged over this file and may name its own
# model_file / fidelities_file (replacing the shipped one) and designs_file (adding designs).
# report_file is where the report goes, report_settings its settings file (default: the shipped
# report.yaml): give each configuration its own report_file, so that two configs give two reports.

designs: [free_end, ideal_1, ideal_10, ideal_100,
          flywheel_1, flywheel_2, flywheel_3,
          elastomer_1, elastomer_2,
          roller_1, roller_2, roller_4, roller_5, roller_6, roller_7, roller_8, roller_9]
speeds_rpm: [1500, 2000, 2500, 3000, 3500, 4000, 4500, 5000, 5500, 6000]   # rev/min
fidelities: [thesis, corrected]
results_dir: results
report_file: reports/index.html
