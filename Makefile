# heli3dof: the two README commands (`make derive`, `make test`) set up
# everything themselves: a virtual environment in .venv with the project
# installed in editable mode, then their job.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: help venv derive check test docs bench figures robustness comparison rig-docs sim-docs rig-owner identify-docs unclamped clean-venv

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@

## make venv: create .venv and install the project with every extra (pip install -e '.[test]')
venv: $(STAMP)

## make derive: re-derive the paper, emit generated/ (C, Python, report)
derive: $(STAMP)
	$(PY) -m derive

## make check: fail with a diff when generated/ is stale
check: $(STAMP)
	$(PY) -m derive --check

## make test: the whole test suite; its drift check (tests/test_determinism.py: the suite's
## derivation against generated/, and `python -m derive --check` on it) runs first on its worker
test: $(STAMP)
	$(PY) -m pytest -q -ra -n 2 --dist loadgroup

## make bench: instruction counts (callgrind) of generated vs hand-written C, Python timings
bench: $(STAMP)
	$(PY) -m studies.bench

## make figures: closed-loop simulations of the paper's scenarios into docs/figures/
figures: $(STAMP)
	$(PY) -m studies.figures --out docs/figures

## make unclamped: every law emitted without its clamps (singular-state floors 1e-12) into
## build/unclamped, for the studies' rows "no clamp" (re-emitted when derive/ changes)
UNCLAMPED := build/unclamped
$(UNCLAMPED)/__init__.py: $(STAMP) $(wildcard derive/*.py derive/emit/*.py templates/*.j2)
	$(PY) -m derive --guard-floor 1e-12 --out $(UNCLAMPED)
unclamped: $(UNCLAMPED)/__init__.py

## make robustness: mismatch, sampling, noise (Monte Carlo), region of attraction with and without
## the clamps, thrust limits: docs/robustness.md from docs/robustness.results.json
robustness: unclamped
	$(PY) -m studies.robustness --out docs/robustness.md --unclamped $(UNCLAMPED)

## make comparison: the two-timescale law against integral action (with and without anti-windup), the
## dynamic extension and LQR on an equal footing: docs/comparison.md from docs/comparison.results.json
comparison: unclamped
	$(PY) -m studies.bench.comparison --json build/comparison_cost.json
	$(PY) -m studies.comparison --out docs/comparison.md --cost build/comparison_cost.json \
	  --unclamped $(UNCLAMPED)

## make rig-docs: emit the lab-rig laws into build/quanser_rig and build/quanser_full, measure
## them and the paper's law on the quanser_full rig model
## (docs/quanser_rig.md, its marked blocks, from docs/quanser_rig.results.json)
rig-docs: $(STAMP)
	$(PY) -m derive --plant quanser_rig --prefix rig --out build/quanser_rig
	$(PY) -m derive --plant quanser_full --prefix full --out build/quanser_full
	$(PY) -m studies.rig_docs --rig-law build/quanser_rig --full-law build/quanser_full --out docs/quanser_rig.md

## make sim-docs: the closed-loop figures quoted by the hand-written docs/simulation.md (its marked
## blocks, from docs/simulation.results.json)
sim-docs: $(STAMP)
	$(PY) -m studies.sim_docs --out docs/simulation.md

## make rig-owner: the measured blocks of docs/rig-owner.md (the lab sine and the set-point run
## through encoders, the emitted estimators and the command generator; docs/rig-owner.results.json)
rig-owner: $(STAMP)
	$(PY) -m studies.rig_owner --out docs/rig-owner.md

## make identify-docs: the measured block of docs/identification.md (heli3dof-identify on a 60 s
## log of an independently simulated rig; docs/identification.results.json and its figure)
identify-docs: $(STAMP)
	$(PY) -m studies.identify_docs --out docs/identification.md

## make docs: regenerate every measured page: figures, robustness, comparison, rig-docs, sim-docs,
## rig-owner, identify-docs, bench, and firmware/README.md's tables (firmware-rig-bench, firmware-rig-faults, firmware-worst:
## they need gcc-arm-none-eabi and qemu-system-arm)
docs: figures robustness comparison rig-docs sim-docs rig-owner identify-docs bench firmware-rig-bench firmware-rig-faults firmware-worst

## make firmware-pil: the float controller and plant on an emulated Cortex-M4F against the host
## (firmware/firmware.mk; needs gcc-arm-none-eabi and qemu-system-arm)

## make clean-venv: remove .venv
clean-venv:
	rm -rf $(VENV)

## make help: this list (the `## make TARGET: ...` comments of the makefiles)
help:
	@awk '/^## make [a-z-]+:/ { sub(/^## make /, ""); i = index($$0, ":"); \
	        printf "make %-13s %s\n", substr($$0, 1, i - 1), substr($$0, i + 2); more = 1; next } \
	      more && /^## / { sub(/^## /, ""); printf "%-18s %s\n", "", $$0; next } \
	      { more = 0 }' $(MAKEFILE_LIST)

-include firmware/firmware.mk
-include firmware/rig.mk
