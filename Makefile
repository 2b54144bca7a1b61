# The two commands a newcomer needs: `make demo` and `make test`.
# Both install what is missing first (`make setup`, idempotent).
VENV   := .venv
PY     := $(VENV)/bin/python
HIDEM  := $(VENV)/bin/hidem
STAMP  := $(VENV)/.setup-stamp
RUNS   ?= runs

.PHONY: setup demo test test-fast validate bench perf study study-seed clean help

help:
	@echo "make demo      run the demo terminus (configs/demo.toml) into $(RUNS)/demo and post-process it"
	@echo "make test      run the test suite (unit + small-block YADE tests; not the slow ones)"
	@echo "make validate  slow validation suite and docs/validation.md"
	@echo "make bench     benchmarks (packing, per-step cost) -> benchmarks/results/"
	@echo "make perf      make bench, then the speed-accuracy charts (60 runs, ~45 min on 2 cores) -> docs/performance.md"
	@echo "make study     the Bowdoin study runs -> docs/study.md"
	@echo "make study-seed  the seed's findings in ensembles (compute plan: docs/study.md) -> docs/study.md"
	@echo "make setup     install Debian packages, .venv and the project (done by the targets above)"

setup: $(STAMP)

$(STAMP): setup.sh pyproject.toml yade_scripts/model/_bulkref.c yade_scripts/model/plugin/build.sh \
          $(wildcard yade_scripts/model/plugin/src/*) yade_scripts/model/plugin/abi_check.py
	./setup.sh
	@touch $(STAMP)

demo: setup
	$(HIDEM) run configs/demo.toml --out $(RUNS)/demo --force
	$(HIDEM) post $(RUNS)/demo

test: setup
	$(PY) -m pytest -m "not slow" -q

test-fast: setup
	$(PY) -m pytest -m "not slow and not yade" -q

validate: setup
	$(PY) -m pytest -m "slow" -q
	$(PY) -m yade_scripts.validation.report --out docs/validation.md

bench: setup
	$(PY) benchmarks/bench_packing.py
	$(PY) benchmarks/bench_step.py

perf: bench
	$(PY) benchmarks/speed_accuracy.py --runs $(RUNS)/perf --jobs 2
	$(PY) benchmarks/perf_report.py --runs $(RUNS)/perf --out docs/performance.md

study: setup
	$(PY) -m yade_scripts.studies --runs $(RUNS)/study --doc docs/study.md

study-seed: setup
	$(PY) -m yade_scripts.studies --part seed --runs $(RUNS)/seed --doc docs/study.md

clean:
	rm -rf $(RUNS) .pytest_cache
