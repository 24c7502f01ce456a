$schema: "https://json-schema.org/draft/2020-12/schema"
description: Workflow configuration (config/config.yaml, merged over the shipped defaults). Units in `unit` annotations.
type: object
additionalProperties: false
required: [designs, speeds_rpm, fidelities]
properties:
  model_file: {type: string, minLength: 1, description: "a model file replacing the shipped one (relative to the working directory)"}
  fidelities_file: {type: string, minLength: 1, description: "a fidelities file replacing the shipped one"}
  designs_file:
    description: "designs files adding to (or overriding) the shipped designs"
    oneOf:
      - {type: string, minLength: 1}
      - {type: array, minItems: 1, items: {type: string, minLength: 1}}
  designs:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string}
    description: names of entries of the designs file to run
  speeds_rpm:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0, maximum: 20000}
    unit: rev/min
  fidelities:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string}
  results_dir: {type: string}
  forensics_spaces: {type: string}   # directory of forensic search spaces (default: the shipped config/forensics)
  report_file:
    type: string
    minLength: 1
    description: "the HTML report the workflow and `thesis-repro report` write (relative to the working directory; default reports/index.html)"
  report_settings:
    type: string
    minLength: 1
    description: "the report's settings file (what the report computes beyond the workflow; default: the shipped report.yaml)"
  max_cases_per_job:
    type: integer
    minimum: 1
    description: "the simulation jobs hold the cases of one fidelity and speed (every design, variant and ablation case); a group of more cases is split into equal parts of at most this many (outputs stay one file per case). Default 64; the slurm profile sets 24 (docs/cluster.md)"
  design_grid:
    type: object
    additionalProperties: false
    required: [base, name, parameters]
    description: "a parameter study: every combination of the parameter values, each a design {name}_{i}_{j} built from the base design, added to designs (thesis_repro.config.design_grid)"
    properties:
      base: {type: string, minLength: 1, description: "a design of the designs files"}
      name: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_]*$", description: "prefix of the generated design names"}
      parameters:
        type: object
        minProperties: 1
        description: "parameter -> list of values, each in the parameter's unit (in, lbf, s)"
        additionalProperties: {type: array, minItems: 1, uniqueItems: true, items: {type: number}}
      baseline:
        type: string
        minLength: 1
        description: "the design the study page compares every grid design with (one of the workflow's designs; default free_end)"
      speed_ranges_rpm:
        type: array
        minItems: 1
        description: "speed ranges [low, high] (rev/min) of the study page's maps and best designs (default: one range over all speeds)"
        items: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
  robustness:
    type: object
    description: "the robustness and sensitivity study (validated against robustness.schema.yaml; thesis_repro.studies.robustness, docs/robustness.md)"
