# A tiny study for pipeline tests (well under 2 minutes).
study: tiny
seed: 7
envelope:
  design: grid
  grid: {airspeed: 7, alpha: 19}
  realizations: 2
  levels: [none, strong]
scatter: {evaluate: 3}
calibrate:
  grid: {airspeed: 7, alpha: 19}
  tolerance: 0.02
figures:
  examples:
    - {store: II, airspeed: 75.0, alpha: 55.0}
sensitivity:
  n_base: 16
  n_resamples: 50
  pce_order: 2
  grid: {airspeed: 3, alpha: 7}
  designs:
    relative: {kind: relative, stores: [II], spread: 0.10}
