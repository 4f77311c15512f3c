# The two entry points on a fresh machine: `make main` (the paper's examples and timing table) and `make test`.
# Both install what they need first: Debian packages (apt-get, as root or through sudo) and a Python venv in .venv.
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
VENV ?= .venv
PY := $(VENV)/bin/python
OUT ?= out
APT_PACKAGES := cmake ninja-build g++ make libeigen3-dev libsundials-dev catch2 libbenchmark-dev \
  xvfb xauth imagemagick chromium doxygen
# The tests' references and optional routes: scipy (identification, timing), toppra (the time-optimal reference),
# playwright driving the system chromium (the viewer), nbclient and ipykernel (the notebook), dask (studies).
PY_PACKAGES := numpy pytest hypothesis matplotlib scikit-build-core pybind11 "dask[distributed]" tqdm scipy toppra \
  playwright nbclient nbformat ipykernel
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps python wheel stubs docs main bench bench-python build-dev test test-cpp test-docs test-asan test-python clean
all: main

deps:  ## Debian packages, installed only when one is missing
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; $(SUDO) apt-get update -qq; \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; fi

$(VENV)/.ready: Makefile
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q $(PY_PACKAGES)
	touch $@

python: deps $(VENV)/.ready  ## the Python package, built by scikit-build-core from the same CMakeLists.txt
	$(PY) -m pip install -q --no-build-isolation .

wheel: deps $(VENV)/.ready  ## the wheel in dist/ (the same build as make python), checked to need no SUNDIALS library
	rm -f dist/nrplanar-*.whl
	$(PY) -m pip wheel -q --no-build-isolation --no-deps -w dist .
	tests/wheel/check_wheel.sh dist/nrplanar-*.whl $(PY)

main: deps wheel  ## the paper's model, its two examples and the timing table (Table 1), into $(OUT)/
	$(PY) -m pip install -q --force-reinstall --no-deps dist/nrplanar-*.whl
	cmake --preset dev >/dev/null
	cmake --build --preset dev --target demo_5r controller_loop sim_line5r user_controller observer_stop sampled_zoh
	build/dev/examples/demo_5r
	$(PY) examples/demo_5r.py
	$(VENV)/bin/nrplanar run --example line5r --html --out $(OUT)
	$(VENV)/bin/nrplanar run --example path4r --html --out $(OUT)
	$(PY) examples/timing4r.py --out $(OUT)
	$(PY) examples/obstacles7r.py --out $(OUT)
	$(PY) examples/wipe4r.py --out $(OUT)
	$(PY) examples/tune_gains.py $(OUT)/tune_gains.png
	build/dev/examples/controller_loop
	build/dev/examples/sim_line5r
	build/dev/examples/user_controller
	build/dev/examples/observer_stop
	build/dev/examples/sampled_zoh
	$(PY) bench/run.py --no-compare --no-callgrind --min-time 0.05 --repetitions 1 --out $(OUT)/bench

bench: deps $(VENV)/.ready  ## the full bench: Table 1, Pinocchio and MuJoCo side by side, callgrind -> bench/results/
	$(SUDO) apt-get install -y -qq --no-install-recommends valgrind
	$(PY) bench/run.py
	$(MAKE) python
	$(PY) -m pip install -q scipy
	cmake --preset bench >/dev/null && cmake --build --preset bench --target sim_loop sim_obstacles sim_snake
	$(PY) bench/sim_compare.py --sim-loop build/bench/bench/sim_loop
	$(PY) bench/sim_obstacles.py --sim-obstacles build/bench/bench/sim_obstacles
	$(PY) bench/sensitivity.py
	build/bench/bench/sim_snake
	build/bench/bench/sim_snake --accuracy

bench-python: deps  ## per-call cost from Python beside Pinocchio's bindings and the Robotics Toolbox
	python3 -m venv build/pybench-venv
	build/pybench-venv/bin/pip install -q pin roboticstoolbox-python scikit-build-core pybind11
	build/pybench-venv/bin/pip install -q --no-build-isolation .
	build/pybench-venv/bin/python bench/python_bench.py

build-dev: deps $(VENV)/.ready  ## one build: the C++ tests, the examples and the Python module (build/dev/python)
	cmake --preset dev -DNRPLANAR_BUILD_PYTHON=ON -DPython_EXECUTABLE=$(abspath $(PY)) >/dev/null
	cmake --build --preset dev

test-cpp: build-dev
	ctest --preset dev

test-asan: deps  ## the C++ tests again under ASan and UBSan (a second full build, so not part of make test)
	cmake --workflow --preset asan

test-python: build-dev  ## the module of that build, under a virtual display so that the window test runs too
	cd tests/python && NRPLANAR_REQUIRE_BROWSER=1 PYTHONPATH=$(abspath build/dev/python) \
	  xvfb-run -a -s "-screen 0 1280x800x24" ../../$(PY) -m pytest

test-docs: deps  ## the C++ reference (build/docs/cpp/html); an undocumented public symbol or a doc error fails it
	mkdir -p build/docs/cpp
	doxygen docs/Doxyfile || { cat build/docs/cpp/warnings.log; echo "docs: undocumented symbols or doc errors above"; exit 1; }

test: test-docs test-cpp test-python  ## everything CI runs

stubs: python  ## regenerate the type stubs and the README's catalog table from the compiled module
	$(PY) -m pip install -q pybind11-stubgen
	$(VENV)/bin/pybind11-stubgen nrplanar._nrplanar -o build/stubs
	$(VENV)/bin/nrplanar catalog --module-stub < build/stubs/nrplanar/_nrplanar.pyi > python/nrplanar/_nrplanar.pyi
	$(VENV)/bin/nrplanar catalog --stub > python/nrplanar/kinds.pyi
	$(VENV)/bin/nrplanar catalog --markdown > build/catalog.md
	$(PY) -c "import re, pathlib; p = pathlib.Path('README.md'); t = pathlib.Path('build/catalog.md').read_text(); \
	  p.write_text(re.sub(r'(<!-- catalog -->\n).*?(<!-- /catalog -->)', lambda m: m.group(1) + t + m.group(2), \
	  p.read_text(), flags=re.S))"

docs: deps python  ## the C++ (build/docs/cpp/html) and Python (build/docs/python) API references
	$(MAKE) test-docs
	$(PY) -m pip install -q pdoc
	$(PY) -m pdoc nrplanar -o build/docs/python

clean:
	rm -rf build $(OUT)
