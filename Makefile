# Two commands on a fresh Debian machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
OUT    ?= out

.PHONY: demo test sysdeps install install-test view bench goldens clean

sysdeps:
	@sh .ci/sysdeps.sh

$(VENV)/.installed: pyproject.toml | sysdeps
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e .
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $@

install: $(VENV)/.installed
install-test: $(VENV)/.installed-test

demo: sysdeps install
	$(BIN)/python -m renderer.cli.demo --out $(OUT)

test: install-test
	@OPTIONAL_DEBS="xvfb xdotool" sh .ci/sysdeps.sh
	$(BIN)/python -m pytest -q

view: install
	$(BIN)/hatchrender view

bench: sysdeps install
	$(BIN)/python -m pip install -q -e '.[bench]' && $(BIN)/python -m pip install -q --no-deps 'pyrender==0.1.45'
	$(BIN)/hatchgen bench --out bench/results
	$(BIN)/hatchrender bench --out bench/results

goldens: sysdeps install-test
	HATCHGEN_REGEN_GOLDENS=1 $(BIN)/python -m pytest -q tests/test_golden.py

clean:
	rm -rf $(OUT) .pytest_cache
