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
release_limit:
  airspeed: [55.0, 60.0]
  step: 1.0
  targets: [0.01]
  levels: [none, strong]
  stores: [II]
  monte_carlo: {budget: 8192}
free_pitch: {stores: [II], munk_factor: [0.0, 1.0], pitch_rate: [0.0], grid: {airspeed: 5, alpha: 7}}
