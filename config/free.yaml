# The pitching-dynamics study (the paper's further work): every input of the default study, plus
# a Sobol'/PCE design in which the unmeasured aerodynamic moment data vary beside the store.
#   make run CONFIG="config/config.yaml config/free.yaml"     (outputs: results/free-pitch/)
# The second file overrides keys of the first. The release-limit and temperature stages and the
# calibration are off here (the default study has them; the tail height stays config.yaml's).
study: free-pitch

calibrate: {enabled: false}
release_limit: {enabled: false}
temperature: {enabled: false}

sensitivity:
  designs:
    free:                 # how much of the risk is decided by data nobody has measured?
      kind: population
      parameters:
        mass: {distribution: uniform, lower: 33.0, upper: 57.0}          # kg
        length: {distribution: uniform, lower: 0.90, upper: 1.17}        # m
        diameter: {distribution: uniform, lower: 0.30, upper: 0.40}      # m
        aero.moment.munk_factor: {distribution: uniform, lower: 0.0, upper: 1.0}  # 1 (epistemic)
        release.pitch_rate: {distribution: uniform, lower: -60.0, upper: 60.0}    # deg/s at release
      overrides: {aero: {hold: free}}
