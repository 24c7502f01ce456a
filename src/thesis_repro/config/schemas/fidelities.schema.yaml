$schema: "https://json-schema.org/draft/2020-12/schema"
description: Fidelities (config/fidelities.yaml); each is a set of named switches and solver settings.
type: object
minProperties: 1
additionalProperties:
  type: object
  additionalProperties: false
  required: [switches, solver]
  properties:
    description: {type: string}
    switches:
      type: object
      additionalProperties: false
      # the absorber types' own switches are added from the registry when the schema is read
      # (thesis_repro.config.loader.fidelity_schema)
      required: [float32, time_drift, integer_moments, listing_pi, first_stage_zero_force, firing, crank_web_masses]
      properties:
        float32: {type: boolean, description: "REAL = 4-byte arithmetic (else float64)"}
        time_drift: {type: boolean, description: "listing time accumulated as T = T + D1*.5 in working precision"}
        integer_moments: {type: boolean, description: "ML, MR truncated toward zero (implicit INTEGER)"}
        listing_pi: {type: boolean, description: "pi = 3.14159 and the printed breakpoints"}
        first_stage_zero_force: {type: boolean, description: "the very first RK stage sees zero piston forces"}
        firing: {type: string, description: "a firing scheme of model.excitation.firing (listing | text)"}
        crank_web_masses: {enum: [code, table2]}
    solver:
      type: object
      additionalProperties: false
      required: [dt, t_start, sample_every, sample_offset, n_samples, window, t_skip, revolutions, amplitude_limit]
      properties:
        dt: {type: number, exclusiveMinimum: 0, maximum: 2.0e-6, unit: s,
             description: "RK4 step; above 2e-6 s the bearing springs make RK4 unstable (thesis, Testing)"}
        t_start: {type: number, minimum: 0, unit: s}
        sample_every: {type: integer, minimum: 1, unit: steps}
        sample_offset: {type: integer, minimum: 0, unit: steps}
        n_samples: {type: integer, minimum: 2, unit: samples}
        window: {enum: [after_skip, before_end]}
        t_skip: {type: number, minimum: 0, unit: s}
        revolutions: {type: number, exclusiveMinimum: 0, unit: rev}
        amplitude_limit: {type: number, exclusiveMinimum: 0, unit: in or rad}
