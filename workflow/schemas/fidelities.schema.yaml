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
      required: [float32, time_drift, integer_moments, listing_pi, first_stage_zero_force, bdamp_translation, firing, crank_web_masses,
                 flywheel_integer_dimensions, roller_translation, roller_petroff_radius, roller_properties,
                 elastomer_joint, elastomer_disk_moment, elastomer_ring_damping_sign, elastomer_mu_precedence,
                 elastomer_geometry]
      properties:
        float32: {type: boolean, description: "REAL = 4-byte arithmetic (else float64)"}
        time_drift: {type: boolean, description: "listing time accumulated as T = T + D1*.5 in working precision"}
        integer_moments: {type: boolean, description: "ML, MR truncated toward zero (implicit INTEGER)"}
        listing_pi: {type: boolean, description: "pi = 3.14159 and the printed breakpoints"}
        first_stage_zero_force: {type: boolean, description: "the very first RK stage sees zero piston forces"}
        bdamp_translation: {enum: [displacement, velocity, none], description: "the theoretical damper's translational term"}
        firing: {type: string, description: "a firing scheme of model.excitation.firing (listing | text)"}
        crank_web_masses: {enum: [code, table2]}
        flywheel_integer_dimensions: {type: boolean, description: "flywheel IDF, Lf implicitly INTEGER (Lf = 1.25 stores 1, IDF/2 integer division)"}
        roller_translation: {enum: [missing, with_case], description: "rollers' mass absent from point 19 (listing) or riding with the case"}
        roller_petroff_radius: {enum: [diameter, radius], description: "Petroff friction torque with ODR**3 (listing) or r**3 (text)"}
        roller_properties: {enum: [listing, consistent], description: "the listing's roller and case mass properties, or consistent ones"}
        elastomer_joint: {enum: [listing_beam, elastomer_only], description: "ring joined to the disk by the listing's beam element (with its ring equations) or by the elastomer alone"}
        elastomer_disk_moment: {enum: [listing, beam], description: "disk rotation with +ML(19) and no MR(19) (listing) or MR - ML"}
        elastomer_ring_damping_sign: {enum: [listing, dissipative], description: "the listing's anti-dissipative ring damping term or action-reaction"}
        elastomer_mu_precedence: {type: boolean, description: "mu = Gpp / 2*pi*100 evaluated left to right (251.3)"}
        elastomer_geometry: {enum: [listing, exact], description: "the listing's arm, ring length, ring inertia and II(9), or the exact annulus"}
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
