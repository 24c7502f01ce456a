$schema: "https://json-schema.org/draft/2020-12/schema"
description: Workflow configuration (config/config.yaml). Units in `unit` annotations.
type: object
additionalProperties: false
required: [model_file, fidelities_file, designs_file, designs, speeds_rpm, fidelities]
properties:
  model_file: {type: string, description: path of the model file, relative to the repository}
  fidelities_file: {type: string}
  designs_file: {type: string}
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
  cases_per_job:
    type: integer
    minimum: 1
    description: how many speeds one Snakemake job simulates (outputs stay one file per case)
