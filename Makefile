# The README's two commands: `make run` (the default study, end to end, into results/) and
# `make test` (the test suite). Both create .venv and install the package when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.stochsep-installed
DEVSTAMP := $(VENV)/.stochsep-dev-installed
CORES  ?= $(shell nproc 2>/dev/null || echo 2)
CONFIG ?= config/config.yaml
SNAKE  := $(BIN)/snakemake --snakefile Snakefile --configfile $(CONFIG)
# The study named in the config (its outputs live under results/<study>/).
STUDY   = $(shell $(BIN)/python -c "import sys, yaml; c = {}; [c.update(yaml.safe_load(open(f)) or {}) for f in sys.argv[1:]]; print(c.get('study', 'default'))" $(CONFIG))

.PHONY: run test report lint docs bench bench-scale clean-results

# `make run` installs the package and what it runs on; `make test` adds the dev tools
# (test runner, linters, type checker, CF checker, Slurm plugin) and the docs extra (Sphinx,
# for `make docs`, which the lint runs) on top: pip
# byte-compiles no installed module (a minute of the install here); Python writes the .pyc of
# the modules a run imports on first import instead.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e .
	touch $(STAMP)

$(DEVSTAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,docs]"
	touch $(STAMP) $(DEVSTAMP)

run: $(STAMP)
	$(SNAKE) --cores $(CORES) --workflow-profile workflow/profiles/default
	$(SNAKE) --cores 1 --report results/$(STUDY)/report.html
	@echo "results: results/$(STUDY)/summary.md, results/$(STUDY)/report.html"

# The lint gate runs first: `make test` fails on any lint finding.
# In CI (CI=true) the Slurm test must not skip: a broken cluster setup is a failure.
test: $(DEVSTAMP)
	$(MAKE) lint
	STOCHSEP_REQUIRE_SLURM="$${STOCHSEP_REQUIRE_SLURM:-$${CI:+1}}" $(BIN)/pytest

lint: $(DEVSTAMP)
	$(BIN)/ruff check stochsep tests workflow benchmarks docs
	$(BIN)/ruff format --check stochsep tests workflow benchmarks docs
	$(BIN)/mypy stochsep
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(SNAKE) --lint
	$(MAKE) docs

# The documentation site into docs/_build/html: every warning an error (-W, reported together
# with --keep-going), every cross-reference checked (-n). No linkcheck: the build runs offline.
docs: $(DEVSTAMP)
	$(BIN)/sphinx-build -W --keep-going -n -q -b html docs docs/_build/html
	@echo "site: docs/_build/html/index.html"

bench: $(STAMP)
	$(BIN)/python benchmarks/engine.py

# The pipeline end to end at 10^7 and 10^8 trajectories (a few minutes on 2 cores).
bench-scale: $(STAMP)
	$(BIN)/python benchmarks/pipeline_scale.py

clean-results:
	rm -rf results/* .snakemake && touch results/.gitkeep
