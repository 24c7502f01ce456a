$schema: "https://json-schema.org/draft/2020-12/schema"
description: The crankshaft model (config/model.yaml). Units in `unit` annotations.
type: object
additionalProperties: false
required: [shaft, crank_web_masses, piston_mass_addition, crank_web_inertia, piston_inertia_radius, bearings, excitation]
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
  points:
    type: array
    uniqueItems: true
    items: {type: integer, minimum: 1}
  web_masses:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [points, mass]
      properties:
        points: {$ref: "#/$defs/points"}
        mass: {$ref: "#/$defs/positive", unit: lbf*s^2/in}
properties:
  shaft:
    type: object
    additionalProperties: false
    required: [n_points, outer_diameter, inner_diameter, element_length, youngs_modulus, weight_density, gravity, damping_ratio]
    properties:
      n_points: {type: integer, minimum: 2, maximum: 200, unit: "1"}
      outer_diameter: {$ref: "#/$defs/positive", unit: in}
      inner_diameter: {$ref: "#/$defs/nonnegative", unit: in}
      element_length: {$ref: "#/$defs/positive", unit: in}
      youngs_modulus: {$ref: "#/$defs/positive", unit: lbf/in^2}
      weight_density: {$ref: "#/$defs/positive", unit: lbf/in^3}
      gravity: {$ref: "#/$defs/positive", unit: in/s^2}
      damping_ratio: {$ref: "#/$defs/nonnegative", unit: "1"}
  crank_web_masses:
    type: object
    additionalProperties: false
    required: [code, table2]
    properties:
      code: {$ref: "#/$defs/web_masses"}
      table2: {$ref: "#/$defs/web_masses"}
  piston_mass_addition:
    type: object
    additionalProperties: false
    required: [points, mass]
    properties:
      points: {$ref: "#/$defs/points"}
      mass: {$ref: "#/$defs/nonnegative", unit: lbf*s^2/in}
  crank_web_inertia:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [points, a, b, d]
      properties:
        points: {$ref: "#/$defs/points"}
        a: {$ref: "#/$defs/positive", unit: in}
        b: {$ref: "#/$defs/positive", unit: in}
        d: {$ref: "#/$defs/nonnegative", unit: in}
  piston_inertia_radius: {$ref: "#/$defs/nonnegative", unit: in}
  static_loads:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [point, force]
      properties:
        point: {type: integer, minimum: 1}
        force: {type: number, unit: lbf}
  bearings:
    type: object
    additionalProperties: false
    required: [points, stiffness, damping]
    properties:
      points: {$ref: "#/$defs/points"}
      stiffness: {$ref: "#/$defs/nonnegative", unit: lbf/in}
      damping: {$ref: "#/$defs/nonnegative", unit: lbf*s/in}
  excitation:
    type: object
    additionalProperties: false
    required: [max_torque, crank_radius, rod_length, small_force, exhaust_torque_fraction,
               tail_torque_fraction, cosine_offset, breakpoints_listing, breakpoints_deg, listing_pi, firing]
    properties:
      max_torque: {type: number, unit: lbf*in}
      crank_radius: {$ref: "#/$defs/positive", unit: in}
      rod_length: {$ref: "#/$defs/positive", unit: in}
      small_force: {type: number, unit: lbf}
      exhaust_torque_fraction: {type: number, unit: "1"}
      tail_torque_fraction: {type: number, unit: "1"}
      cosine_offset: {type: number, unit: rad}
      breakpoints_listing: {type: array, minItems: 8, maxItems: 8, items: {type: number}, unit: rad}
      breakpoints_deg: {type: array, minItems: 8, maxItems: 8, items: {type: number}, unit: deg}
      listing_pi: {$ref: "#/$defs/positive", unit: "1"}
      firing:
        type: object
        additionalProperties:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [point, phase]
            properties:
              point: {type: integer, minimum: 1}
              phase: {type: number, unit: pi rad}
