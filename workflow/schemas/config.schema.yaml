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
    uniqueItems: true
    items: {$ref: "#/definitions/alpha"}
  method:
    type: string
    description: a key of granular_column.METHODS (checked by granular_column.pipeline.config.check_config)
  n_grains:
    type: integer
    minimum: 3
    maximum: 10000000
    # at most ten times the deep scene's column: the checks at the start build arrays this long
    description: number of grains in the column, 3 to 10^7
  options:
    type: object
    default: {}
    description: options of the method (see granular_column.METHODS)
  study_method:
    type: object
    additionalProperties: false
    required: [method]
    description: >-
      one method of a study: its fixed options, and for a method without a time step the
      option swept (setting) over values; linked options are set to factor * value
    properties:
      method: {$ref: "#/definitions/method"}
      options: {$ref: "#/definitions/options"}
      setting: {type: string}
      values: {$ref: "#/definitions/positive_numbers"}
      linked:
        type: object
        additionalProperties: {type: number}
  sweep:
    type: object
    additionalProperties: false
    properties:
      repeats: {type: integer, minimum: 1}
      single_run_above_s: {type: number, minimum: 0}
      probe: {type: number, minimum: 0, description: "0: no run above the bound"}
      start: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      ratio: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      target_error: {type: number, exclusiveMinimum: 0}
      max_points: {type: integer, minimum: 1, description: "a fixed-step method's points below its bound"}
      max_run_matvecs: {type: number, exclusiveMinimum: 0, description: "a fixed-step run's most grain matvecs"}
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
  deep:
    type: object
    additionalProperties: false
    description: the deep scene of Fig 8 (snakemake all); peaks tracked while simulating
    required: [alpha, n_grains, interval, stop_depth, ahead, fit, figure]
    properties:
      alpha: {$ref: "#/definitions/alphas"}
      n_grains: {$ref: "#/definitions/n_grains"}
      interval: {type: number, exclusiveMinimum: 0}
      stop_depth: {type: number, exclusiveMinimum: 0}
      ahead:
        type: number
        minimum: 0
        description: pulse lengths ahead of the front at stop_depth that must fit in the column
      options: {$ref: "#/definitions/options"}
      fit:
        type: object
        additionalProperties: false
        required: [lag, models, z_min]
        properties:
          lag: {type: number, exclusiveMinimum: 0}
          models:
            type: array
            minItems: 1
            uniqueItems: true
            items:
              anyOf:
                - {type: string, enum: [free]}
                - {type: number, exclusiveMinimum: 0, maximum: 4}
          p_bounds:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 4}
          z_min:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number, minimum: 1}
      figure:
        type: object
        additionalProperties: false
        required: [z_range]
        properties:
          z_range:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, minimum: 1}
  nonlinear:
    type: object
    additionalProperties: false
    description: the nonlinear Hertz column under gravity against its linearization (issue 10)
    required: [alpha, n_grains, epsilon, interval, stop_depth, samples, method, dt_fraction,
      linear, tolerances, axis_material, speeds, losses, work_precision, sensors, sensor_interval, figure_sensors]
    properties:
      alpha: {$ref: "#/definitions/alpha"}
      n_grains: {$ref: "#/definitions/n_grains"}
      epsilon:
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, minimum: 1.0e-4, maximum: 1.0e+5}
        description: kick strengths V T / Delta_1, increasing; 1e-4 to 1e5 (labels without exponents)
      interval: {type: number, exclusiveMinimum: 0}
      stop_depth: {type: number, exclusiveMinimum: 0}
      samples: {type: integer, minimum: 1, maximum: 1000}
      sensors:
        type: array
        minItems: 2
        items: {type: integer, minimum: 1}
        description: sensor grains (1-based depths), increasing, above stop_depth (scenes.nonlinear.check_sensors)
      sensor_interval: {type: number, exclusiveMinimum: 0, description: the sensors' sample interval; divides interval}
      figure_sensors:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 1.0e-4, maximum: 1.0e+5}
        description: the epsilons of Fig 11, among epsilon
      method: {type: string, enum: [verlet, rkn4, rk4, gear5, dop853]}
      options: {$ref: "#/definitions/options"}
      dt_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      peak_tol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        description: each run's tolerance on its peak track (relative), checked by a rerun at dt/2
      linear:
        type: object
        additionalProperties: false
        required: [method]
        properties:
          method: {type: string, enum: [chebyshev, modal]}
          options: {$ref: "#/definitions/options"}
      tolerances:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      axis_material: {type: string, description: "the beads of Fig 10's impact-speed axis and of nonlinear_deep.speed_runs, an entry of config['materials']"}
      speeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
      losses:
        type: object
        additionalProperties: false
        description: >-
          damped columns of real beads (issue 16): materials among config['materials']
          (granular_column.scenes.losses.check_losses)
        required: [materials, tolerance, stop_change, interval, growth, method, dt_fraction]
        properties:
          materials:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
          restitution_sweep:
            type: object
            additionalProperties: false
            required: [values, speed]
            description: the axis material's loss depths at each e of values, measured at speed (m/s)
            properties:
              values:
                type: array
                minItems: 1
                uniqueItems: true
                items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
              speed: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 10}
          tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          stop_change: {type: number, exclusiveMinimum: 0, description: "> tolerance (check_losses)"}
          interval: {type: number, exclusiveMinimum: 0}
          growth: {type: number, exclusiveMinimum: 0, maximum: 1, description: outputs every growth times the time, once that is longer than interval}
          method: {type: string, enum: [verlet, rkn4, rk4, gear5, dop853]}
          options: {$ref: "#/definitions/options"}
          dt_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          step_tol: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "each material run's loss depth, rerun at dt/2, moves by less"}
      loss_map:
        type: object
        additionalProperties: false
        description: >-
          the loss depth on a grid of (epsilon, tau) (issue 29;
          granular_column.scenes.loss_map.check_loss_map)
        required: [epsilon, tau, tolerances, step_tol, columns]
        properties:
          epsilon:
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, minimum: 1.0e-4, maximum: 1.0e+5}
            description: kick strengths, increasing
          tau:
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0, maximum: 1}
            description: damping tau = A / T, increasing
          tolerances:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          step_tol: {type: number, exclusiveMinimum: 0, maximum: 0.5}
          columns:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [min_tau, n_grains, stop_depth, options]
              properties:
                min_tau: {type: number, exclusiveMinimum: 0}
                n_grains: {$ref: "#/definitions/n_grains"}
                stop_depth: {type: number, exclusiveMinimum: 0}
                options: {$ref: "#/definitions/options"}
      work_precision:
        type: object
        additionalProperties: false
        required: [epsilon, stop_depth, reference_fraction, reference_rtol, sweep, methods]
        properties:
          epsilon:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number, minimum: 1.0e-4, maximum: 1.0e+5}
          stop_depth: {type: number, exclusiveMinimum: 0}
          reference_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.1}
          reference_rtol: {type: number, minimum: 2.3e-14, maximum: 1.0e-10, description: "scipy's floor: 100 x machine epsilon"}
          sweep: {$ref: "#/definitions/sweep"}
          methods:
            type: array
            minItems: 1
            items: {$ref: "#/definitions/study_method"}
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
  studies:
    type: object
    additionalProperties: false
    description: studies beyond the paper (snakemake all); see docs/methods.md
    required: [work_precision, stability]
    properties:
      work_precision:
        type: object
        additionalProperties: false
        required: [alpha, reference, beta_target, sweep, methods]
        properties:
          alpha: {$ref: "#/definitions/alphas"}
          reference:
            type: object
            additionalProperties: false
            required: [method]
            properties:
              method: {type: string, enum: [chebyshev, modal]}
              options: {$ref: "#/definitions/options"}
          beta_target: {type: number, exclusiveMinimum: 0}
          sweep:
            type: object
            additionalProperties: false
            properties:
              repeats: {type: integer, minimum: 1}
              single_run_above_s: {type: number, minimum: 0}
              probe: {type: number, minimum: 0, description: "0: no run above the bound"}
              start: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
              ratio: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
              target_error: {type: number, exclusiveMinimum: 0}
              max_points: {type: integer, minimum: 1, description: "a fixed-step method's points below its bound"}
              max_run_matvecs: {type: number, exclusiveMinimum: 0, description: "a fixed-step run's most grain matvecs"}
          methods:
            type: array
            minItems: 1
            items: {$ref: "#/definitions/study_method"}
      stability:
        type: object
        additionalProperties: false
        required: [alpha, n_grains, test, run_length, methods]
        properties:
          alpha: {$ref: "#/definitions/alphas"}
          n_grains:
            type: array
            minItems: 1
            items: {$ref: "#/definitions/n_grains"}
          test:
            type: object
            additionalProperties: false
            properties:
              periods: {type: number, exclusiveMinimum: 0}
              energy_growth: {type: number, exclusiveMinimum: 1}
              checks: {type: integer, minimum: 1}
              rel_tol: {type: number, exclusiveMinimum: 0}
              seed: {type: integer, minimum: 0}
              power: {type: integer, minimum: 0}
          run_length:
            type: object
            additionalProperties: false
            required: [alpha, n_grains, periods]
            properties:
              alpha: {$ref: "#/definitions/alpha"}
              n_grains: {$ref: "#/definitions/n_grains"}
              periods: {$ref: "#/definitions/positive_numbers"}
          methods:
            type: array
            minItems: 1
            items: {$ref: "#/definitions/study_method"}
  nonlinear_deep:
    type: object
    additionalProperties: false
    description: the nonlinear scene followed to 10^6 grains (issue 15; scenes.nonlinear_deep)
    required: [n_grains, epsilon, stop_depth, sensors]
    properties:
      n_grains: {$ref: "#/definitions/n_grains"}
      epsilon:
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, minimum: 1.0e-4, maximum: 1.0e+5}
        description: kick strengths (a run of the nonlinear scene's column at each gives its opening contacts)
      stop_depth: {type: number, exclusiveMinimum: 0}
      sensors:
        type: array
        minItems: 1
        items: {type: integer, minimum: 1}
        description: sensor grains (1-based), recorded while the pulse passes them
      speed_runs:
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        description: >-
          impact speeds (m/s, each one of nonlinear.speeds) of the axis material's beads, run at
          their own epsilon beside the grid (scenes.nonlinear_deep.speed_epsilons)
      options: {$ref: "#/definitions/options"}
      epsilon_options:
        type: array
        description: >-
          options of single runs, over the scene's, and their step check's route: each names
          one epsilon of the scene's, or one speed of speed_runs, listed once
        items:
          type: object
          additionalProperties: false
          oneOf:
            - required: [epsilon]
            - required: [speed]
          properties:
            epsilon: {type: number}
            speed: {type: number, exclusiveMinimum: 0}
            options: {$ref: "#/definitions/options"}
            step_route:
              enum: [coarse, doubling]
              description: >-
                the route of the run's step check (solvers.step_check; default the scenes'
                coarse): doubling where the coarse estimate is always above peak_tol
  materials:
    type: object
    description: >-
      bead materials, name -> entry, SI units: what handbooks give (E, nu, rho, each with its
      source) and the bead diameter; also checked by granular_column.models.beads.check_materials
    minProperties: 1
    propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [youngs_modulus, poisson_ratio, density, diameter, sources]
      properties:
        youngs_modulus: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 2.0e+12, description: "Pa"}
        poisson_ratio: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5}
        density: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 3.0e+4, description: "kg/m^3"}
        diameter: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "m"}
        sources:
          type: object
          additionalProperties: false
          required: [youngs_modulus, poisson_ratio, density]
          properties:
            youngs_modulus: {type: string, minLength: 1}
            poisson_ratio: {type: string, minLength: 1}
            density: {type: string, minLength: 1}
  restitution:
    type: object
    description: >-
      the user's input: the coefficient of restitution of two beads of each material, the
      relative speed it was measured at, and its source (a citation of a measurement of that
      bead pair, or the word assumed); also checked by granular_column.models.beads.check_restitution
    propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [value, speed, source]
      properties:
        value: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "e"}
        speed: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 10, description: "relative speed, m/s"}
        source: {type: string, minLength: 1, description: "a citation, or: assumed"}
  bead:
    type: object
    additionalProperties: false
    description: >-
      one bead's answer (the bead rule, granular-column bead; granular_column.report.bead):
      given on the command line, snakemake bead --config 'bead={youngs_modulus: 2e11, ...}',
      whose values arrive as text; also checked by granular_column.report.bead.bead_config
    required: [youngs_modulus, poisson_ratio, density, diameter, restitution, restitution_speed, impact_speed]
    properties:
      youngs_modulus: {type: [number, string], exclusiveMinimum: 0, description: "E, Pa"}
      poisson_ratio: {type: [number, string], exclusiveMinimum: -1, exclusiveMaximum: 0.5}
      density: {type: [number, string], exclusiveMinimum: 0, description: "kg/m^3"}
      diameter: {type: [number, string], exclusiveMinimum: 0, description: "m"}
      restitution: {type: [number, string], exclusiveMinimum: 0, exclusiveMaximum: 1, description: "e"}
      restitution_speed: {type: [number, string], exclusiveMinimum: 0, exclusiveMaximum: 10, description: "the relative speed e was measured at, m/s"}
      impact_speed: {type: [number, string], exclusiveMinimum: 0, description: "m/s"}
      tolerance: {type: [number, string], exclusiveMinimum: 0, exclusiveMaximum: 1, description: "the loss depth's, one of the loss map's (default 0.1)"}
      law: {type: string, enum: [kuwabara_kono, dashpot], description: "dashpot: with verify only (no map)"}
      verify: {type: [boolean, string], description: "also run the bead directly (default false)"}
# every block the workflow reads at its start (common.smk); bead only for the bead rule
required: [profiles, decay, collapse, deep, table, studies, nonlinear, nonlinear_deep, materials, restitution]
