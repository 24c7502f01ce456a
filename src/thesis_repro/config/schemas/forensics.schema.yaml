$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  A declared search space of the forensic search (config/forensics/{block}.yaml): the candidates
  of one unreproduced block, each a product of override values, at the block's speeds and output
  windows. Checked afterwards against the workflow configuration and the runs file
  (thesis_repro.studies.forensics.loading): the block a run, the design defined, the speeds the
  workflow's, the override keys the design's, no candidate twice.
type: object
additionalProperties: false
required: [block, speeds_rpm, design, windows, candidates]
$defs:
  scalar: {type: [number, boolean, string], description: "a scalar value (number, true/false or a name)"}
  values: {type: array, minItems: 1, items: {$ref: "#/$defs/scalar"}, description: a non-empty list of values}
  window:
    type: object
    minProperties: 1
    description: "a window: a mapping of t_skip, window, revolutions to values, e.g. {t_skip: 0.7}"
    propertyNames: {enum: [t_skip, window, revolutions], description: "a window setting: t_skip, window or revolutions"}
    additionalProperties: {$ref: "#/$defs/scalar"}
  windows:
    type: array
    minItems: 1
    items: {$ref: "#/$defs/window"}
    description: "a non-empty list of windows, e.g. [{t_skip: 0.7}]"
properties:
  block: {type: string, description: a run of the runs file}
  speeds_rpm: {type: array, minItems: 1, items: {type: number}, unit: rev/min,
               description: "a non-empty list of the workflow's speeds [rev/min]"}
  design: {type: string, description: an entry of the designs file}
  description: {type: string}
  windows: {$ref: "#/$defs/windows"}
  cases_per_job: {type: integer, minimum: 1, description: cases per job of the search}
  candidates:
    type: array
    minItems: 1
    description: a non-empty list of entries
    items:
      type: object
      additionalProperties: false
      required: [name]
      properties:
        name: {type: string, pattern: "\\S", description: a non-empty text (what the entry varies)}
        set:
          type: [object, "null"]
          description: override keys -> lists of values (one axis each)
          additionalProperties: {$ref: "#/$defs/values"}
        together:
          type: [array, "null"]
          description: "axes, each a non-empty list of mappings KEY: VALUE (alternatives)"
          items:
            type: array
            minItems: 1
            description: "a non-empty list of mappings KEY: VALUE (alternatives)"
            items: {type: object, minProperties: 1, additionalProperties: {$ref: "#/$defs/scalar"}}
        windows: {$ref: "#/$defs/windows"}
