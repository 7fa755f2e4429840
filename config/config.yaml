# stochsep default study: the paper's three lifeboat bags over the release envelope.
# Every key, its unit and allowed range: config/README.md. Units SI, angles in degrees.
study: paper
seed: 20021

aircraft:                 # C-130H-like transport (theory §2.2) [assumption]
  mass: 45000.0           # kg
  wing_area: 162.1        # m^2
  cl0: 0.84               # lift coefficient at alpha_A = 0, full flap
  cl_alpha: 5.16          # 1/rad
  cl_max: 2.0             # largest trim lift coefficient flown [assumption]; slower envelope airspeeds are not flyable (theory §2.3)
  stall_margin: 1.0       # factor k on the stall speed: flyable where trim C_L <= cl_max / k^2
  pitch_attitude: null    # deg; null = level-flight trim
  tail:                   # chord at the door's lateral station, aircraft axes from the door [assumption]
    # z_A = -0.808 m is what the `calibrate` rule fits on this study's 61 x 181 grid, with the
    # trapezoid rule over the envelope, so that store I without turbulence gives the paper's
    # 19.43 % (theory §6.1; the schema default, -0.85 m, is an earlier unweighted fit on a
    # 31 x 91 grid with a finer step).
    leading_edge: [-10.0, -0.808]   # m (x_A, z_A)
    trailing_edge: [-13.5, -0.808]  # m
    thickness: 0.4                  # m
    height: null                    # m; when set, moves both chord ends (the calibrated key)
  flow_field:             # the aircraft's own flow at the store (theory §4.4)
    model: none           # none (the paper's free stream) | horseshoe | table
    table: null           # CSV/NetCDF survey for model table (format: config/README.md)
  wing:                   # the wing's horseshoe vortex, for model horseshoe [assumption]
    span: 40.41           # m
    quarter_chord: [9.0, 3.0]   # m (x_A, z_A) from the door
    core_radius: 0.5      # m
  door_station: 2.1       # m from the plane of symmetry, where the flow is evaluated [assumption]
  gust_response: none     # none (the paper's undisturbed aircraft) | plunge (it moves in the same gusts; theory §4.5)

atmosphere:
  density: 1.189          # kg/m^3 (the paper's value); null = ISA at altitude/isa_offset
  altitude: 0.0           # m
  isa_offset: 0.0         # K

aero:
  model: hoerner          # hoerner | tabulated | cfd-paper
  k: 1.1
  cd0: 0.02
  delta_cd0: 0.24
  table: null             # CSV/NetCDF table of cl, cd over alpha (deg), for model tabulated
  hold: angle_of_attack   # angle_of_attack | pitch_attitude | free (pitching dynamics, theory §4.2)
  moment:                 # the pitching model of hold: free
    munk_factor: 0.5      # fraction of the potential-flow Munk couple that survives separation [assumption]
    cg_offset: 0.0        # m, CG ahead of the mid-length
    pitch_damping: null   # C_mq; null = crossflow strip theory
    inertia: null         # kg m^2; null = uniform solid cylinder

release:
  offset: [0.0, 0.0]      # m
  velocity: [0.0, 0.0]    # m/s, ejection velocity added to (V, 0)
  pitch_rate: 0.0         # deg/s, nose up (hold: free)

integration:
  dt: 0.2                 # s, RK4 step
  t_max: 5.0              # s
  pitch_dt: 0.02          # s, with hold: free: the RK4 step, or rk45's first step
  pitch_method: rk45      # hold: free: rk45 (adaptive Dormand-Prince 5(4)) or rk4 (fixed steps)
  pitch_tol: 1.0e-6       # rk45's tolerance (rtol = atol, SI units of the state)

turbulence:
  level: none             # used when samples carry no level
  altitude: 150.0         # m above ground, for the Dryden scales
  paper_literal: false
  spacing: 5.0            # m, gust grid (<= min(L_u, L_w) / 15)

stores:                   # the paper's Table 1
  I: {mass: 33.0, length: 0.90, diameter: 0.30}
  II: {mass: 41.5, length: 1.17, diameter: 0.30}
  III: {mass: 57.0, length: 1.00, diameter: 0.40}

envelope:
  airspeed: [50.0, 80.0]  # m/s
  alpha: [0.0, 90.0]      # deg
  design: grid            # grid | lhs | sobol | halton | random
  grid: {airspeed: 61, alpha: 181}
  n_points: 11041         # points per store and level for lhs/sobol/halton/random
  realizations: 10        # turbulence realisations per point at turbulent levels
  levels: [none, weak, moderate, strong]

fields:
  airspeed_bin: 5.0       # m/s
  alpha_bin: 5.0          # deg
  interval: wilson        # wilson | clopper-pearson
  confidence: 0.95

scatter:                  # chunks per run; on a laptop few large chunks, on a cluster many
  evaluate: 2             # envelope runs (override: --set-scatter evaluate=N)
  sensitivity: 1          # each sensitivity design (override: --set-scatter sensitivity=N)

cfd_paper: {store: II, level: strong}   # the Figure 5 run (the default `variants`)

release_limit:            # the release airspeed limit at a target risk (stochsep.release)
  airspeed: [45.0, 80.0]  # m/s; below ~48 m/s the trim needs C_L > cl_max (not flyable)
  step: 1.0               # m/s
  # config/release.yaml adds 1e-4 and 1e-6 (subset simulation; a few minutes more)
  targets: [0.01, 0.001]
  confidence: 0.95
  levels: [none, weak, moderate, strong]
  method: auto            # auto | monte-carlo | subset
  cl_max: null            # null = the aircraft's, aircraft.cl_max / aircraft.stall_margin^2
  monte_carlo: {budget: 200000}
  subset: {n_per_level: 1000, p0: 0.1}

free_pitch:               # the paper's further work: the attitude free (aero.hold: free) vs held
  munk_factor: [0.0, 0.02, 0.05, 0.1, 0.25, 0.5, 1.0]   # fraction of the Munk couple (unknown for a bag)
  pitch_rate: [-30.0, 0.0, 30.0]             # deg/s at release, nose up [assumption]
  grid: {airspeed: 31, alpha: 46}

temperature:              # the paper's temperature claim: calm envelope P against the ISA offset
  isa_offset: [-30.0, 30.0]  # K (ISA density at atmosphere.altitude for each offset)
  step: 5.0               # K

calibrate:
  key: aircraft.tail.height
  target: 0.1943          # the paper's store I without turbulence
  store: I
  level: none
  bracket: [-2.0, 0.5]
  tolerance: 0.0005       # m, bisection stops when the bracket is narrower
  agreement: 0.002        # m, largest accepted |fitted - configured| height
  grid: null              # null = the envelope grid above

aircraft_models:          # the study under each aircraft model, each recalibrated (stochsep.aircraft_models)
  enabled: true
  models: [paper, downwash, plunge, downwash+plunge]   # paper | downwash (aircraft.flow_field.model horseshoe) | plunge (aircraft.gust_response plunge) | both
  grid: null              # null = the envelope grid above (the main run's)
  realizations: null      # null = envelope.realizations
  release:                # the release limits of every model (release_limit's axis and estimators)
    target: 0.01
    levels: [none, strong]
    budget: null          # null = release_limit.monte_carlo.budget

figures:
  examples:
    - {store: II, airspeed: 75.0, alpha: 55.0}
    - {store: II, airspeed: 55.0, alpha: 55.0}
    - {store: III, airspeed: 75.0, alpha: 20.0}
    - {store: I, airspeed: 70.0, alpha: 85.0}

sensitivity:
  enabled: true
  n_base: 1024
  n_resamples: 1000
  pce_order: 4
  pce_samples: null
  level: none
  grid: {airspeed: 11, alpha: 31}
  designs:
    relative: {kind: relative, stores: [I, II, III], spread: 0.10}
    population:
      kind: population
      parameters:
        mass: {distribution: uniform, lower: 33.0, upper: 57.0}
        length: {distribution: uniform, lower: 0.90, upper: 1.17}
        diameter: {distribution: uniform, lower: 0.30, upper: 0.40}
    operational:            # what varies on a real drop day, store II (issue: sensitivity beyond the bag)
      kind: population
      parameters:
        mass: {distribution: uniform, lower: 37.35, upper: 45.65}      # kg, II +-10 %
        length: {distribution: uniform, lower: 1.053, upper: 1.287}    # m
        diameter: {distribution: uniform, lower: 0.27, upper: 0.33}    # m
        aircraft.mass: {distribution: uniform, lower: 35000.0, upper: 70000.0}    # kg
        atmosphere.isa_offset: {distribution: uniform, lower: -20.0, upper: 30.0} # K
        release.velocity.0: {distribution: uniform, lower: -2.0, upper: 0.0}      # m/s, aft
        release.velocity.1: {distribution: uniform, lower: -2.0, upper: 0.0}      # m/s, down
        aircraft.tail.height: {distribution: uniform, lower: -1.008, upper: -0.608} # m, +-0.2 (epistemic)
      overrides: {atmosphere: {density: null}}   # ISA at atmosphere.altitude with the offset
