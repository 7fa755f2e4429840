# The software every rule runs with: this repository's package and its dependencies
# (version ranges in pyproject.toml). `make run` installs it into .venv with pip; with
# `--software-deployment-method conda` Snakemake builds the same environment.
channels:
  - conda-forge
dependencies:
  - python >=3.11
  - pip
  - pip:
      - -e ../..
