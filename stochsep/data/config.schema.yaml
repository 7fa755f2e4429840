$schema: "https://json-schema.org/draft/2020-12/schema"
title: stochsep study configuration
description: >
  Every key of a stochsep study. Units are SI except angles (degrees). Defaults are filled
  in by stochsep.load_config (and by Snakemake's validate(set_default=True)).
type: object
additionalProperties: false
properties:
  study:
    type: string
    pattern: "^[A-Za-z0-9_][A-Za-z0-9_.-]*$(?!\\n)"
    maxLength: 64
    default: default
    description: "Name of the study and of its output directory results/<study>/; part of every random stream's key. ASCII letters, digits and _ . -, not starting with . or - (so never . or ..), at most 64 characters (a directory name may have 255 bytes). The (?!\\n): Python's $, as the validator's re.search uses it, also matches before a trailing newline."
  seed:
    type: integer
    minimum: 0
    maximum: 18446744073709551615
    default: 20021
    description: Study seed; every random number derives from it and the sample index.
  aircraft:
    type: object
    default: {}
    additionalProperties: false
    properties:
      mass: {type: number, exclusiveMinimum: 0, maximum: 1000000, default: 45000.0, description: "aircraft mass (kg)"}
      wing_area: {type: number, exclusiveMinimum: 0, maximum: 2000, default: 162.1, description: "reference wing area (m^2)"}
      cl0: {type: number, minimum: -1, maximum: 4, default: 0.84, description: "lift coefficient at zero angle of attack, full flap (1)"}
      cl_alpha: {type: number, exclusiveMinimum: 0, maximum: 10, default: 5.16, description: "lift-curve slope (1/rad)"}
      cl_max: {type: number, exclusiveMinimum: 0, maximum: 5, default: 2.0, description: "largest trim lift coefficient the aircraft flies (at most 5, beyond any flapped wing's maximum lift); an envelope airspeed that needs more is not flyable and is left out of every envelope integral (theory §2.3) [assumption]"}
      stall_margin: {type: number, minimum: 1, maximum: 2, default: 1.0, description: "factor k in [1, 2] on the stall speed that the operators fly at least: flyable where the trim lift coefficient <= cl_max / k^2 (1)"}
      pitch_attitude:
        type: [number, "null"]
        minimum: -30
        maximum: 30
        default: null
        description: "fixed pitch attitude (deg); null = level-flight trim"
      tail:
        type: object
        default: {}
        additionalProperties: false
        properties:
          leading_edge:
            type: array
            items: {type: number, minimum: -100, maximum: 100}
            minItems: 2
            maxItems: 2
            default: [-10.0, -0.85]
            description: "tail chord leading edge (x_A, z_A) from the door (m)"
          trailing_edge:
            type: array
            items: {type: number, minimum: -100, maximum: 100}
            minItems: 2
            maxItems: 2
            default: [-13.5, -0.85]
            description: "tail chord trailing edge (x_A, z_A) from the door (m)"
          thickness: {type: number, minimum: 0, maximum: 5, default: 0.4, description: "tail thickness (m)"}
          height:
            type: [number, "null"]
            minimum: -100
            maximum: 100
            default: null
            description: "when set, the z_A of both chord ends (m); the key the calibration fits"
      flow_field:
        type: object
        default: {}
        additionalProperties: false
        description: "the aircraft's steady flow (the wing's downwash) at the store, added to the air it flies through (theory §4.4)"
        properties:
          model: {enum: [none, horseshoe, table], default: none, description: "none: the free stream (the paper's, bit for bit); horseshoe: one horseshoe vortex of the wing (aircraft.wing, aircraft.door_station); table: a surveyed (u, w)/V over (x_A, z_A), optionally over the aircraft's C_L (aircraft.flow_field.table)"}
          table:
            type: [string, "null"]
            maxLength: 4096
            default: null
            description: "CSV (x_m, z_m, u_over_v, w_over_v, optionally cl) or NetCDF (u_over_v, w_over_v over x, z in m, optionally cl) survey of the flow at the door's station; required by model table; relative paths are tried from the config file's folder"
      wing:
        type: object
        default: {}
        additionalProperties: false
        description: "the wing's horseshoe vortex (aircraft.flow_field.model horseshoe; theory §4.4)"
        properties:
          span: {type: number, exclusiveMinimum: 0, maximum: 100, default: 40.41, description: "wing span b (m); the vortex span is b' = pi b / 4 (elliptic loading)"}
          quarter_chord:
            type: array
            items: {type: number, minimum: -50, maximum: 50}
            minItems: 2
            maxItems: 2
            default: [9.0, 3.0]
            description: "the wing's quarter chord, where the bound vortex lies, (x_A, z_A) from the door (m) [assumption]"
          core_radius: {type: number, minimum: 0, maximum: 10, default: 0.5, description: "vortex core radius r_c (m): the Biot-Savart law regularised within it [assumption]"}
      gust_response: {enum: [none, plunge], default: none, description: "the aircraft's response to the gusts the store flies through (theory §4.5): none (the paper's undisturbed aircraft, bit for bit); plunge (the whole aircraft, door and tail, moves vertically with the lag tau = 2 m_A / (rho S_W V C_L,alpha) on the gust at the wing's quarter chord aircraft.wing.quarter_chord, started from its stationary distribution; the attitude does not change, also with aircraft.pitch_attitude set)"}
      door_station: {type: number, minimum: 0, maximum: 50, default: 2.1, description: "the door's lateral station y_A from the plane of symmetry (m), where the flow field is evaluated; with the horseshoe inboard of its tip, < pi b / 8 [assumption]"}
  atmosphere:
    type: object
    default: {}
    additionalProperties: false
    properties:
      density:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 2
        default: 1.189
        description: "air density (kg/m^3); null = ISA at altitude and isa_offset"
      altitude: {type: number, minimum: -500, maximum: 11000, default: 0.0, description: "pressure altitude for the ISA (m)"}
      isa_offset: {type: number, minimum: -60, maximum: 60, default: 0.0, description: "temperature offset from ISA (K)"}
  aero:
    type: object
    default: {}
    additionalProperties: false
    properties:
      model: {enum: [hoerner, tabulated, cfd-paper], default: hoerner}
      k: {type: number, minimum: 0, maximum: 5, default: 1.1, description: "Hoerner crossflow coefficient (1)"}
      cd0: {type: number, minimum: 0, maximum: 5, default: 0.02, description: "zero-incidence drag coefficient (1)"}
      delta_cd0: {type: number, minimum: 0, maximum: 5, default: 0.24, description: "end-effect drag increment (1)"}
      table:
        type: [string, "null"]
        default: null
        description: "CSV or NetCDF table of cl, cd over alpha (deg); required by model tabulated"
      hold: {enum: [angle_of_attack, pitch_attitude, free], default: angle_of_attack}
      moment:
        type: object
        default: {}
        additionalProperties: false
        description: "the pitching model of aero.hold free (theory §4.2)"
        properties:
          munk_factor: {type: number, minimum: 0, maximum: 1, default: 0.5, description: "fraction of the potential-flow Munk couple that survives separation (1)"}
          cg_offset: {type: number, minimum: -10, maximum: 10, default: 0.0, description: "CG ahead of the store's mid-length (m); |cg_offset| < L/2"}
          pitch_damping: {type: [number, "null"], minimum: -100, maximum: 0, default: null, description: "C_mq (1); null = crossflow strip theory, -k |sin alpha| (1 + 12 (cg_offset/L)^2) / 3"}
          inertia: {type: [number, "null"], exclusiveMinimum: 0, maximum: 100000, default: null, description: "I_yy about the CG (kg m^2); null = uniform solid cylinder m (L^2/12 + D^2/16)"}
          table: {type: [string, "null"], default: null, description: "CSV (alpha_deg, cm) or NetCDF (cm over alpha, degree) table of the static C_m(alpha) about the CG on S = L D and L; replaces the Munk couple and the normal-force arm (munk_factor, and cg_offset except in the default damping)"}
  release:
    type: object
    default: {}
    additionalProperties: false
    properties:
      offset:
        type: array
        items: {type: number, minimum: -10, maximum: 10}
        minItems: 2
        maxItems: 2
        default: [0.0, 0.0]
        description: "store CG offset from the door at release, earth axes (m)"
      velocity:
        type: array
        items: {type: number, minimum: -50, maximum: 50}
        minItems: 2
        maxItems: 2
        default: [0.0, 0.0]
        description: "ejection velocity added to (V, 0), earth axes (m/s)"
      pitch_rate: {type: number, minimum: -1000, maximum: 1000, default: 0.0, description: "initial pitch rate, nose up (deg/s); aero.hold free only"}
  integration:
    type: object
    default: {}
    additionalProperties: false
    properties:
      dt: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.2, description: "RK4 step (s)"}
      t_max: {type: number, exclusiveMinimum: 0, maximum: 60, default: 5.0, description: "longest trajectory (s)"}
      pitch_dt: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.02, description: "with aero.hold free: the RK4 step (pitch_method rk4), or the first adaptive step (rk45) (s); the pitch motion is ~10x faster than the flight (RK4 at 0.02 s: within 1.1e-4 m of DOP853, benchmarks/README.md)"}
      pitch_method: {enum: [rk4, rk45], default: rk45, description: "integrator with aero.hold free: rk45, adaptive Dormand-Prince 5(4) at pitch_tol (steps at most dt); rk4, classical RK4 at the fixed step pitch_dt"}
      pitch_tol: {type: number, minimum: 1.0e-12, maximum: 0.01, default: 1.0e-6, description: "rk45's error tolerance, rtol = atol on the state (x, z in m, v in m/s, theta in rad, q in rad/s), 1e-12 to 0.01 (below 1e-12 the error estimate is below the states' rounding); 1e-6: within 1.4e-4 m of DOP853 on 200 random free releases (benchmarks/README.md)"}
  turbulence:
    type: object
    default: {}
    additionalProperties: false
    properties:
      level: {enum: [none, weak, moderate, strong], default: none}
      altitude: {type: number, minimum: 0, maximum: 20000, default: 150.0, description: "height above ground for the Dryden scales (m)"}
      paper_literal: {type: boolean, default: false}
      spacing: {type: number, exclusiveMinimum: 0, maximum: 50, default: 5.0, description: "gust grid spacing along x (m); at most 1/15 of min(L_u, L_w)"}
  stores:
    type: object
    default:
      I: {mass: 33.0, length: 0.90, diameter: 0.30}
      II: {mass: 41.5, length: 1.17, diameter: 0.30}
      III: {mass: 57.0, length: 1.00, diameter: 0.40}
    minProperties: 1
    description: Named stores (the paper's Table 1 by default).
    propertyNames: {pattern: "^[A-Za-z0-9_.-]+$(?!\\n)", maxLength: 64}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [mass, length, diameter]
      properties:
        mass: {type: number, exclusiveMinimum: 0, maximum: 10000, description: "store mass (kg)"}
        length: {type: number, exclusiveMinimum: 0, maximum: 20, description: "store length (m)"}
        diameter: {type: number, exclusiveMinimum: 0, maximum: 10, description: "store diameter (m)"}
  envelope:
    type: object
    default: {}
    additionalProperties: false
    properties:
      airspeed:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 400}
        minItems: 2
        maxItems: 2
        default: [50.0, 80.0]
        description: "release airspeed range (m/s)"
      alpha:
        type: array
        items: {type: number, minimum: -90, maximum: 90}
        minItems: 2
        maxItems: 2
        default: [0.0, 90.0]
        description: "store angle-of-attack range (degree)"
      design: {enum: [grid, lhs, sobol, halton, random], default: grid}
      grid:
        type: object
        default: {}
        additionalProperties: false
        properties:
          airspeed: {type: integer, minimum: 2, maximum: 100000, default: 61, description: "grid nodes over envelope.airspeed, both ends included; one node would be the lower end alone, not the range the envelope probability integrates over"}
          alpha: {type: integer, minimum: 2, maximum: 100000, default: 181, description: "grid nodes over envelope.alpha, both ends included (at least 2, as envelope.grid.airspeed)"}
      n_points: {type: integer, minimum: 1, maximum: 100000000, default: 11041, description: "points per store for lhs/sobol/halton/random"}
      realizations: {type: integer, minimum: 1, maximum: 100000, default: 10, description: "turbulence realisations per point (turbulent levels)"}
      levels:
        type: array
        items: {enum: [none, weak, moderate, strong]}
        minItems: 1
        uniqueItems: true
        default: [none, weak, moderate, strong]
  fields:
    type: object
    default: {}
    additionalProperties: false
    properties:
      airspeed_bin: {type: number, exclusiveMinimum: 0, default: 5.0, description: "airspeed bin width (m/s)"}
      alpha_bin: {type: number, exclusiveMinimum: 0, default: 5.0, description: "alpha bin width (degree)"}
      interval: {enum: [wilson, clopper-pearson], default: wilson}
      confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.95}
  scatter:
    type: object
    default: {}
    additionalProperties: false
    properties:
      evaluate: {type: integer, minimum: 1, maximum: 100000, default: 4, description: "evaluation chunks per envelope run (override with --set-scatter evaluate=N)"}
      sensitivity: {type: integer, minimum: 1, maximum: 100000, default: 2, description: "evaluation chunks per sensitivity design (override with --set-scatter sensitivity=N)"}
  records:
    type: object
    default: {}
    additionalProperties: false
    description: Per-trajectory records (the evaluations file) kept beside the per-point statistics.
    properties:
      mode:
        enum: [auto, all, every, none]
        default: auto
        description: "auto: every trajectory of a run up to max_trajectories, none beyond; every: realisations 0, k, 2k, ... of each point"
      every: {type: integer, minimum: 1, maximum: 1000000000, default: 100, description: "k of mode every"}
      max_trajectories: {type: integer, minimum: 0, maximum: 100000000, default: 2000000, description: "largest run whose every trajectory mode auto keeps"}
  statistics:
    type: object
    default: {}
    additionalProperties: false
    description: Per-design-point statistics reduced inside each evaluate job.
    properties:
      histogram:
        type: object
        default: {}
        additionalProperties: false
        description: "fixed bins of min_clearance (m): (-inf, lower), [lower, lower + width), ..., [upper, inf)"
        properties:
          lower: {type: number, minimum: -500, maximum: 500, default: -4.0}
          upper: {type: number, minimum: -500, maximum: 500, default: 12.0}
          width: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 0.25}
  variants:
    type: [object, "null"]
    default: null
    description: "extra evaluation runs of the study: name -> {aero, aircraft, ... overrides; stores; levels}; null = the Figure 5 run from cfd_paper"
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$(?!\\n)", maxLength: 64}
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        stores: {type: array, items: {type: string}, minItems: 1}
        levels: {type: array, items: {enum: [none, weak, moderate, strong]}, minItems: 1}
        aircraft: {type: object}
        atmosphere: {type: object}
        aero: {type: object}
        release: {type: object}
        integration: {type: object}
        turbulence: {type: object}
  cfd_paper:
    type: object
    default: {}
    additionalProperties: false
    description: The Figure 5 study (aero.model cfd-paper).
    properties:
      store: {type: string, default: II}
      level: {enum: [none, weak, moderate, strong], default: strong}
  release_limit:
    type: object
    default: {}
    additionalProperties: false
    description: "the release airspeed limit at target risks (rule release_limit, stochsep.release)"
    properties:
      enabled: {type: boolean, default: true, description: "run the release_limit rule"}
      airspeed:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 400}
        minItems: 2
        maxItems: 2
        default: [45.0, 80.0]
        description: "lowest and highest airspeed of the axis (m/s)"
      step: {type: number, exclusiveMinimum: 0, default: 1.0, description: "airspeed step of the axis (m/s)"}
      targets:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        minItems: 1
        default: [0.01, 0.001, 0.0001, 0.000001]
        description: "target probabilities of a tail strike, each in (0, 1)"
      confidence: {type: number, exclusiveMinimum: 0.5, exclusiveMaximum: 1, default: 0.95, description: "two-sided confidence of the intervals; a limit needs ci_upper <= target"}
      levels:
        type: array
        items: {enum: [none, weak, moderate, strong]}
        minItems: 1
        uniqueItems: true
        default: [none, weak, moderate, strong]
      stores:
        type: [array, "null"]
        items: {type: string}
        default: null
        description: "stores of the stage; null = every store of the study"
      alpha:
        type: [object, "null"]
        default: null
        description: "distribution of the store angle of attack (deg), as a sensitivity parameter; null = uniform over envelope.alpha"
      method: {enum: [auto, monte-carlo, subset], default: auto, description: "auto: streamed Monte Carlo while it reaches the needed bound within monte_carlo.budget, subset simulation below it"}
      cl_max: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "largest trim lift coefficient on the release-limit axis; slower airspeeds are marked not flyable; null = the aircraft's, aircraft.cl_max / aircraft.stall_margin^2 [assumption]"}
      monte_carlo:
        type: object
        default: {}
        additionalProperties: false
        properties:
          budget: {type: integer, minimum: 8192, maximum: 33554432, default: 200000, description: "largest number of Monte Carlo trajectories per airspeed cell (streamed in blocks of 8192)"}
      subset:
        type: object
        default: {}
        additionalProperties: false
        properties:
          n_per_level: {type: integer, minimum: 10, default: 1000, description: "samples per subset level"}
          p0: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.1, description: "level probability, in (0, 0.5]"}
          max_levels: {type: [integer, "null"], minimum: 1, default: null, description: "null = enough levels to reach a tenth of the smallest target"}
  free_pitch:
    type: object
    default: {}
    additionalProperties: false
    description: "the envelope with the store's attitude free (aero.hold free) beside the angle of attack held (rule free_pitch)"
    properties:
      enabled: {type: boolean, default: true, description: "run the free_pitch rule"}
      stores:
        type: [array, "null"]
        items: {type: string}
        minItems: 1
        default: null
        description: "stores to evaluate; null = every store"
      level: {enum: [none, weak, moderate, strong], default: none, description: "turbulence level (one realisation per grid point, the same stream in both runs)"}
      munk_factor:
        type: array
        items: {type: number, minimum: 0, maximum: 1}
        minItems: 1
        default: [0.0, 0.25, 0.5, 0.75, 1.0]
        description: "aero.moment.munk_factor values (1)"
      pitch_rate:
        type: array
        items: {type: number, minimum: -1000, maximum: 1000}
        minItems: 1
        default: [-30.0, 0.0, 30.0]
        description: "initial pitch rates, nose up (deg/s)"
      cg_offset: {type: number, minimum: -10, maximum: 10, default: 0.0, description: "CG ahead of mid-length (m), for every case"}
      grid:
        type: object
        default: {}
        additionalProperties: false
        properties:
          airspeed: {type: integer, minimum: 2, maximum: 1001, default: 31}
          alpha: {type: integer, minimum: 2, maximum: 1001, default: 46}
      targets:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 1
        default: [0.01]
        description: "risk targets of the release limits (1)"
  temperature:
    type: object
    default: {}
    additionalProperties: false
    description: "the paper's temperature claim: calm envelope impact probability against the ISA offset (rule temperature)"
    properties:
      enabled: {type: boolean, default: true, description: "run the temperature rule"}
      isa_offset:
        type: array
        items: {type: number, minimum: -100, maximum: 100}
        minItems: 2
        maxItems: 2
        default: [-30.0, 30.0]
        description: "lowest and highest ISA temperature offset (K)"
      step: {type: number, exclusiveMinimum: 0, default: 5.0, description: "offset step (K)"}
  calibrate:
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: true, description: "run the calibrate rule (fit key to the paper's target); off for a study of your own aircraft"}
      key: {type: string, default: aircraft.tail.height, description: "numeric config key to fit; aircraft.tail.height moves both chord ends"}
      target: {type: number, minimum: 0, maximum: 1, default: 0.1943}
      store: {type: string, default: I}
      level: {enum: [none, weak, moderate, strong], default: none}
      bracket:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [-2.0, 0.5]
      tolerance: {type: number, exclusiveMinimum: 0, default: 0.0005, description: "bisection stops when the bracket is narrower (key units)"}
      agreement: {type: number, exclusiveMinimum: 0, default: 0.002, description: "largest accepted difference between the fitted and the configured value (key units)"}
      grid:
        type: [object, "null"]
        default: null
        description: "envelope grid of the calibration; null = the study's envelope.grid"
        additionalProperties: false
        required: [airspeed, alpha]
        properties:
          airspeed: {type: integer, minimum: 2, maximum: 100000}
          alpha: {type: integer, minimum: 2, maximum: 100000}
  aircraft_models:
    type: object
    default: {}
    additionalProperties: false
    description: "the study under each aircraft model, each recalibrated on the calibrate case (rule aircraft_models, stochsep.aircraft_models)"
    properties:
      enabled: {type: boolean, default: false, description: "run the aircraft_models rule: aircraft_models/aircraft_models.nc, figures/aircraft_models.png, a summary section; the default study enables it"}
      models:
        type: array
        items: {type: string}
        minItems: 1
        uniqueItems: true
        default: [paper, downwash, plunge, downwash+plunge]
        description: "aircraft models, each a set of the aircraft's effects beyond the paper (stochsep.aircraft_models.MODELS): paper (none: aircraft.flow_field.model none, aircraft.gust_response none), downwash (the wing's horseshoe vortex: aircraft.flow_field.model horseshoe), plunge (the aircraft moving in the same gusts: aircraft.gust_response plunge), downwash+plunge (both); a model this version does not run is refused"
      grid:
        type: [object, "null"]
        default: null
        description: "envelope grid of every model's calibration and Table 2; null = the study's envelope.grid (the main run's)"
        additionalProperties: false
        required: [airspeed, alpha]
        properties:
          airspeed: {type: integer, minimum: 2, maximum: 100000}
          alpha: {type: integer, minimum: 2, maximum: 100000}
      realizations: {type: [integer, "null"], minimum: 1, maximum: 100000, default: null, description: "turbulence realisations per envelope point; null = envelope.realizations (the main run's)"}
      release:
        type: object
        default: {}
        additionalProperties: false
        description: "the release limits of every model (the release_limit stage's axis, confidence and estimators)"
        properties:
          target: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.01, description: "target probability of a tail strike of the limits"}
          levels:
            type: array
            items: {enum: [none, weak, moderate, strong]}
            minItems: 1
            uniqueItems: true
            default: [none, strong]
            description: "turbulence levels of the limits"
          budget: {type: [integer, "null"], minimum: 8192, maximum: 33554432, default: null, description: "largest Monte Carlo sample of one airspeed cell; null = release_limit.monte_carlo.budget"}
  figures:
    type: object
    default: {}
    additionalProperties: false
    properties:
      examples:
        type: array
        default:
          - {store: II, airspeed: 75.0, alpha: 55.0}
          - {store: II, airspeed: 55.0, alpha: 55.0}
          - {store: III, airspeed: 75.0, alpha: 20.0}
          - {store: I, airspeed: 70.0, alpha: 85.0}
        items:
          type: object
          additionalProperties: false
          required: [store, airspeed, alpha]
          properties:
            store: {type: string}
            airspeed: {type: number, exclusiveMinimum: 0, maximum: 400}
            alpha: {type: number, minimum: -90, maximum: 90}
            turbulence: {enum: [none, weak, moderate, strong], default: none}
  sensitivity:
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: true}
      n_base: {type: integer, minimum: 2, default: 1024, description: "Sobol' base sample size (power of two)"}
      n_resamples: {type: integer, minimum: 10, default: 1000}
      pce_order: {type: integer, minimum: 1, maximum: 12, default: 4}
      pce_samples: {type: [integer, "null"], minimum: 10, default: null}
      level: {enum: [none, weak, moderate, strong], default: none}
      grid:
        type: object
        default: {}
        additionalProperties: false
        description: inner envelope grid evaluated for every sensitivity sample
        properties:
          airspeed: {type: integer, minimum: 2, maximum: 100000, default: 11}
          alpha: {type: integer, minimum: 2, maximum: 100000, default: 31}
      designs:
        type: object
        default:
          relative: {kind: relative, stores: [I, II, III], spread: 0.10}
          population:
            kind: population
            parameters:
              mass: {distribution: uniform, lower: 33.0, upper: 57.0}
              length: {distribution: uniform, lower: 0.90, upper: 1.17}
              diameter: {distribution: uniform, lower: 0.30, upper: 0.40}
        propertyNames: {pattern: "^[A-Za-z0-9_-]+$(?!\\n)", maxLength: 64, description: "a design's name is part of its file names and of the workflow's design wildcard"}
        additionalProperties:
          type: object
          required: [kind]
          additionalProperties: false
          properties:
            kind: {enum: [relative, population]}
            stores: {type: array, items: {type: string}, minItems: 1}
            spread: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
            parameters: {type: object}
            overrides:
              type: object
              description: "config sections (aircraft, atmosphere, aero, release, integration, turbulence) overridden for this design's evaluations, as in variants"
