# Two commands on a fresh Debian machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
OUT    ?= out

.PHONY: demo test sysdeps engines install install-test install-video install-bench view bench bench-peer goldens readme-shots clean
NPM_DIR := tests/engines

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

# the video extra (imageio-ffmpeg): hatchrender turntable --out *.mp4
$(VENV)/.installed-video: $(VENV)/.installed
	$(BIN)/python -m pip install -q -e '.[video]'
	touch $@

# the benchmark's peer row: the bench extra, then pyrender without its PyOpenGL==3.1.0 pin
$(VENV)/.installed-bench: $(VENV)/.installed
	$(BIN)/python -m pip install -q -e '.[bench]' && $(BIN)/python -m pip install -q --no-deps 'pyrender==0.1.45'
	touch $@

install: $(VENV)/.installed
install-test: $(VENV)/.installed-test
install-video: $(VENV)/.installed-video
install-bench: $(VENV)/.installed-bench

demo: sysdeps install-video
	$(BIN)/python -m renderer.cli.demo --out $(OUT)

# chromium + blender (apt-get as root) and the engine tests' npm packages from the committed lock file
engines:
	@OPTIONAL_DEBS="xvfb xdotool" ENGINE_DEBS="chromium blender" sh .ci/sysdeps.sh
	@[ -f $(NPM_DIR)/node_modules/.package-lock.json ] && cmp -s $(NPM_DIR)/package-lock.json $(NPM_DIR)/.installed-lock \
	  || (cd $(NPM_DIR) && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json .installed-lock)

test: install-test engines
	$(BIN)/python -m pytest -q

# the README's engine screenshots, taken by the engine tests
readme-shots: install-test engines
	HATCHGEN_README_SHOTS=1 $(BIN)/python -m pytest -q tests/test_engine_three.py tests/test_engine_blender.py

view: install
	$(BIN)/hatchrender view

bench: sysdeps install-bench
	$(BIN)/hatchgen bench --out bench/results
	$(BIN)/hatchrender bench --out bench/results

# only the render done-when figures with the pyrender peer row (256² sweep, a few minutes)
bench-peer: sysdeps install-bench
	$(BIN)/hatchrender bench --quick --out bench/results

goldens: sysdeps install-test
	HATCHGEN_REGEN_GOLDENS=1 $(BIN)/python -m pytest -q tests/test_golden.py

clean:
	rm -rf $(OUT) .pytest_cache
