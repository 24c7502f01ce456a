$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  The report's settings (config/report.yaml): what the report computes beyond the workflow. Units in
  `unit` annotations. Checked against the workflow configuration and the runs file afterwards
  (thesis_repro.studies.settings): run, switch, design and parameter names, grids, ranges.
type: object
additionalProperties: false
required: [ablation, elastomer_divergence, beyond, tuning, reference_values]
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  count: {type: integer, minimum: 1}
  speeds: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}, unit: rev/min}
  grid: {type: array, minItems: 3, maxItems: 3, items: {$ref: "#/$defs/positive"}, unit: rev/min,
         description: "[first, last, step]"}
  pair: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/positive"}, description: "[low, high]"}
  nonempty: {type: object, minProperties: 1}
properties:
  ablation:
    type: object
    additionalProperties: false
    required: [speeds_rpm, groups]
    properties:
      speeds_rpm: {$ref: "#/$defs/speeds"}
      groups:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [runs, tables, switches]
          properties:
            runs: {type: array, minItems: 1, items: {type: string}, description: run names of the runs file}
            tables: {type: array, minItems: 1, items: {enum: [3, 4, 5, 6, 7, 8, 9, 10, 11]},
                     description: statistics tables of the thesis}
            switches: {$ref: "#/$defs/nonempty", description: switch -> the value it is turned to}
  elastomer_divergence:
    type: object
    additionalProperties: false
    required: [speeds_rpm]
    properties:
      speeds_rpm: {$ref: "#/$defs/speeds"}
  beyond:
    type: object
    additionalProperties: false
    required: [modes_rpm, n_modes, campbell_rpm, sweep_rpm, sweep_max_order]
    properties:
      modes_rpm: {$ref: "#/$defs/positive", unit: rev/min}
      n_modes: {$ref: "#/$defs/count"}
      campbell_rpm: {$ref: "#/$defs/grid"}
      sweep_rpm: {$ref: "#/$defs/grid"}
      sweep_max_order: {$ref: "#/$defs/positive", unit: "1"}
  tuning:
    type: object
    additionalProperties: false
    required: [n_speeds, max_evaluations, ranges_rpm, designs]
    properties:
      n_speeds: {$ref: "#/$defs/count"}
      max_evaluations: {$ref: "#/$defs/count"}
      ranges_rpm: {type: array, minItems: 1, items: {$ref: "#/$defs/pair"}, unit: rev/min}
      designs:
        type: object
        minProperties: 1
        description: design -> parameter -> [low, high] in the parameter's unit
        additionalProperties:
          type: object
          minProperties: 1
          additionalProperties: {$ref: "#/$defs/pair"}
  reference_values:
    type: object
    additionalProperties: false
    required: [resonance, half_order_peak_hz, free_end_4000_range_in, psplot_test_hz, literature]
    description: numbers the thesis text quotes without tabulating them
    properties:
      resonance: {type: object, description: "rpm [rev/min], frequency_hz [Hz] and source of the text's resonance"}
      half_order_peak_hz: {type: object, description: "rpm [rev/min], frequency_hz [Hz], source"}
      free_end_4000_range_in: {type: object, description: "point -> high, low, mean displacement [in]"}
      psplot_test_hz: {type: array, items: {type: number}, unit: Hz}
      literature: {type: array, items: {type: object}, description: "frequency_hz [Hz], rpm [rev/min] if quoted, source"}
