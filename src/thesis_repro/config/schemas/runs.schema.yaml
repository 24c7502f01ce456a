$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  The run configurations of the published tables (config/published/runs.yaml): per run an as_run
  and an as_printed spec, per table the run of each printed design heading. Checked afterwards
  against the workflow configuration and the published tables (thesis_repro.reproduction.run_plan):
  the fidelity and designs defined, the overrides applicable, the table numbers and headings
  printed, every mass point named, the runs a table names defined, the block peak increases are
  relative to.
type: object
additionalProperties: false
required: [fidelity, runs, tables]
$defs:
  text: {type: string, pattern: "\\S", description: a non-empty text}
  overrides:
    type: array
    description: "a list of KEY=VALUE overrides, e.g. [t_skip=0.9]; the speed cannot be overridden: per-speed changes go under 'rpm:'"
    items:
      type: string
      pattern: "^(?!\\s*rpm\\s*=)[^=]*[^=\\s][^=]*="
      description: "a KEY=VALUE override (e.g. t_skip=0.9); the speed cannot be overridden: per-speed changes go under 'rpm:'"
  unreproducible:
    description: an unreproducible spec or speed has only 'unreproducible' and 'note'
    if: {type: object, required: [unreproducible]}
    then: {propertyNames: {enum: [unreproducible, note], description: "an unreproducible spec has no design, set, rpm or variant"}}
  spec:
    type: object
    description: "design and set (with per-speed changes under rpm), or unreproducible: REASON"
    additionalProperties: false
    properties:
      design: {$ref: "#/$defs/text", description: an entry of the designs file}
      note: {type: string}
      rpm:
        type: object
        description: "per-speed changes: RPM -> {design, set, unreproducible, note}"
        propertyNames: {type: number, exclusiveMinimum: 0, exclusiveMaximum: .inf, description: "keys of 'rpm' are positive numbers of rev/min"}
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            design: {$ref: "#/$defs/text", description: an entry of the designs file}
            note: {type: string}
            set: {$ref: "#/$defs/overrides"}
            unreproducible: {$ref: "#/$defs/text", description: why no run reproduces this speed}
          $ref: "#/$defs/unreproducible"
      set: {$ref: "#/$defs/overrides"}
      unreproducible: {$ref: "#/$defs/text", description: why no run reproduces this block}
      variant:
        type: string
        pattern: "^(?!plain$)[A-Za-z][A-Za-z0-9_-]*$"
        description: "directory name of the run's files: letters, digits, '_' and '-', starting with a letter, not 'plain'"
    $ref: "#/$defs/unreproducible"
    if: {required: [unreproducible]}
    else: {required: [design]}
properties:
  fidelity: {type: string, description: the fidelity these configurations are meant for}
  runs:
    type: object
    minProperties: 1
    description: run names -> their as_run and as_printed specs
    additionalProperties:
      type: object
      additionalProperties: false
      required: [as_run, as_printed]
      properties:
        title: {type: string}
        requires: {type: [string, "null"], pattern: "\\S", description: the absorber type the run needs (cells pending until it is defined)}
        as_run: {$ref: "#/$defs/spec"}
        as_printed: {$ref: "#/$defs/spec"}
  tables:
    type: object
    minProperties: 1
    description: statistics table numbers -> their blocks
    additionalProperties:
      type: object
      additionalProperties: false
      required: [blocks]
      properties:
        blocks:
          type: object
          minProperties: 1
          description: printed design headings -> a run name, or a mapping of every mass point to a run name
          additionalProperties: {type: [string, object], additionalProperties: {type: string}}
        increase_over: {type: string, description: the block the peak increases are relative to}
        note: {type: string}
