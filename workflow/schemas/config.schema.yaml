$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the granular-column paper pipeline.
type: object
additionalProperties: false
definitions:
  alpha:
    type: number
    exclusiveMinimum: 1
    description: force-law exponent, F = k delta^alpha; must be > 1
  alphas:
    type: array
    minItems: 1
    items: {$ref: "#/definitions/alpha"}
  method:
    type: string
    enum: [chebyshev, modal, dop853, verlet, rkn4, rk4, gear5]
  n_grains:
    type: integer
    minimum: 3
    description: number of grains in the column; at least 3
  options:
    type: object
    default: {}
    description: options of the method (see granular_column.METHODS)
  positive_numbers:
    type: array
    minItems: 1
    items: {type: number, exclusiveMinimum: 0}
properties:
  results_dir: {type: string, default: results, minLength: 1}
  profiles:
    type: object
    additionalProperties: false
    required: [alpha, n_grains, method, times]
    properties:
      alpha: {$ref: "#/definitions/alpha"}
      n_grains: {$ref: "#/definitions/n_grains"}
      method: {$ref: "#/definitions/method"}
      options: {$ref: "#/definitions/options"}
      times: {$ref: "#/definitions/positive_numbers"}
  decay:
    type: object
    additionalProperties: false
    required: [alpha, n_grains, method, interval, stop_depth, figure_alpha, fit]
    properties:
      alpha: {$ref: "#/definitions/alphas"}
      n_grains: {$ref: "#/definitions/n_grains"}
      method: {$ref: "#/definitions/method"}
      options: {$ref: "#/definitions/options"}
      interval: {type: number, exclusiveMinimum: 0}
      stop_depth: {type: number, exclusiveMinimum: 0}
      figure_alpha: {$ref: "#/definitions/alpha"}
      fit:
        type: object
        additionalProperties: false
        required: [lags, z_min]
        properties:
          lags: {$ref: "#/definitions/positive_numbers"}
          z_min: {$ref: "#/definitions/positive_numbers"}
  collapse:
    type: object
    additionalProperties: false
    required: [alpha, n_grains, method, depths, x_range]
    properties:
      alpha: {$ref: "#/definitions/alphas"}
      n_grains: {$ref: "#/definitions/n_grains"}
      method: {$ref: "#/definitions/method"}
      options: {$ref: "#/definitions/options"}
      depths: {$ref: "#/definitions/positive_numbers"}
      x_range:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number}
  table:
    type: object
    additionalProperties: false
    required: [paper]
    properties:
      paper:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [alpha, beta1, beta2]
          properties:
            alpha: {$ref: "#/definitions/alpha"}
            beta1: {type: number}
            beta2: {type: number}
required: [profiles, decay, collapse, table]
