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
  cases_per_job:
    type: integer
    minimum: 1
    description: how many speeds one Snakemake job simulates (outputs stay one file per case)
  report_file:
    type: string
    minLength: 1
    description: "the HTML report the workflow and `thesis-repro report` write (relative to the working directory; default reports/index.html)"
  report_settings:
    type: string
    minLength: 1
    description: "the report's settings file (what the report computes beyond the workflow; default: the shipped report.yaml)"
