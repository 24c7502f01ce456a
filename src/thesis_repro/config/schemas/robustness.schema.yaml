$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  The robustness study (the `robustness` section of a workflow configuration, e.g.
  config/studies/robustness.yaml; thesis_repro.studies.robustness, docs/robustness.md).
  Every uncertain parameter is a factor on the nominal value of one or more settings, applied
  through the case's dotted-path overrides (`--set model.bearings.stiffness=...`).
type: object
additionalProperties: false
required: [sampler, parameters, rk4_check]
properties:
  fidelity:
    enum: [corrected]
    description: "the fidelity of every evaluation: the exact periodic steady state needs the corrected machine (float64, exact time, window before_end)"
  sampler:
    type: object
    additionalProperties: false
    required: [seed, base_samples]
    properties:
      method:
        enum: [sobol]
        description: "sobol: Saltelli's scheme on a scrambled Sobol' sequence (SALib), N (D + 2) samples for D parameters, which the first-order and total Sobol' indices need"
      seed: {type: integer, minimum: 0, description: "seed of the sequence's scrambling, the RK4 check's choice and the bootstrap"}
      base_samples:
        type: integer
        minimum: 4
        maximum: 65536
        description: "N, a power of two (Sobol' balance): the study evaluates N (D + 2) samples"
  parameters:
    type: object
    minProperties: 1
    description: "name -> an uncertain factor"
    additionalProperties:
      type: object
      additionalProperties: false
      required: [paths, factor, reason]
      properties:
        paths:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: string, pattern: "^(model|absorber)\\.[A-Za-z0-9_.]+$"}
          description: "dotted paths into a case (model.* or absorber.*) whose nominal values the factor multiplies"
        types:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: string}
          description: "absorber types (theoretical_damper, flywheel, elastomer, roller) whose designs the absorber.* paths apply to"
        distribution:
          enum: [uniform, loguniform]
          description: "of the factor between its bounds (default uniform)"
        factor:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number, exclusiveMinimum: 0}
          description: "[low, high] bounds of the factor (dimensionless), low < high"
        reason: {type: string, minLength: 1, description: "why this range (a source or an engineering argument)"}
  rk4_check:
    type: object
    additionalProperties: false
    required: [fraction]
    properties:
      fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        description: "share of the samples also integrated by RK4 (at least one sample)"
      cases_per_sample:
        type: integer
        minimum: 1
        description: "cases (design x speed, drawn with the seed) of each checked sample run by RK4 (default 1)"
      revolutions:
        type: integer
        minimum: 1
        description: "revolutions of each RK4 run from rest (default 300): the fidelity's (150) plus whole 4-stroke cycles, so that the transient from rest has decayed below the agreement tolerance at every speed; the window (the last 4096 samples) then lies a whole number of cycles after the steady state's"
  confidence:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    description: "level of the confidence intervals (default 0.95)"
  jobs:
    type: integer
    minimum: 1
    maximum: 1024
    description: "evaluation jobs the samples are split into (Snakemake jobs; default 2)"
  report_file:
    type: string
    minLength: 1
    description: "the study's page (default robustness.html beside the report)"
