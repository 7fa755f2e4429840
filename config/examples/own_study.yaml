# "Your own study" (README): a 90 kg cargo bundle from a heavier transport, in moderate
# turbulence. Copied from config/config.yaml and edited; every key: config/README.md.
#   make run CONFIG=config/examples/own_study.yaml      ->  results/bundle/
study: bundle
seed: 1

aircraft:
  mass: 60000.0           # kg: a heavier aircraft flies at a higher trim angle
  wing_area: 162.1        # m^2
  cl0: 0.84
  cl_alpha: 5.16          # 1/rad
  pitch_attitude: null    # deg; null = level-flight trim
  tail:                   # your tail chord at the door's station, aircraft axes from the door
    leading_edge: [-11.0, -1.2]    # m (x_A, z_A)
    trailing_edge: [-14.5, -1.2]   # m
    thickness: 0.45                # m
    height: null

stores:                   # one store (add more under their own names)
  bundle: {mass: 90.0, length: 1.4, diameter: 0.6}

envelope:
  airspeed: [55.0, 75.0]  # m/s
  alpha: [0.0, 90.0]      # deg
  design: grid
  grid: {airspeed: 21, alpha: 45}   # odd node counts: the discretisation estimate halves the grid
  realizations: 20
  levels: [none, moderate]

turbulence:
  altitude: 300.0         # m above ground
  spacing: 5.0            # m

figures:
  examples:
    - {store: bundle, airspeed: 70.0, alpha: 55.0}
    - {store: bundle, airspeed: 70.0, alpha: 55.0, turbulence: moderate}

calibrate:
  enabled: false          # the tail is known: nothing to fit to the paper

sensitivity:
  enabled: true
  n_base: 256
  n_resamples: 200
  pce_order: 3
  grid: {airspeed: 7, alpha: 19}
  designs:
    bundle: {kind: relative, stores: [bundle], spread: 0.10}
