# spherebody: `make demo` and `make test` set everything up on a fresh machine and run.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMPS := .stamps
export VIRTUAL_ENV := $(CURDIR)/$(VENV)

RUST_SOURCES := $(shell find crates -name '*.rs' -o -name '*.json' -o -name Cargo.toml) Cargo.toml Cargo.lock
PY_SOURCES   := $(shell find python -name '*.py' -o -name '*.pyi') pyproject.toml

.PHONY: demo test build rust-test py-test bench golden model clean

$(STAMPS)/venv: constraints.txt
	@command -v cargo >/dev/null || { echo "cargo not found: install Rust (https://rustup.rs)"; exit 2; }
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --disable-pip-version-check -c constraints.txt maturin numpy pytest hypothesis mujoco python-fcl scipy coal pillow av rich ezc3d
	$(BIN)/pip install -q --disable-pip-version-check --no-deps -c constraints.txt pybvh
	@mkdir -p $(STAMPS) && touch $@

$(STAMPS)/build: $(STAMPS)/venv $(RUST_SOURCES) $(PY_SOURCES)
	$(BIN)/maturin develop --release --locked -q
	@touch $@

build: $(STAMPS)/build

demo: build
	$(BIN)/spherebody demo

rust-test:
	cargo test --release --locked -p spherebody-core

py-test: build
	$(BIN)/python -m pytest -q

test: build rust-test py-test

# Peers for the display benchmark (not needed by the tests).
$(STAMPS)/bench-deps: $(STAMPS)/venv
	$(BIN)/pip install -q --disable-pip-version-check -c constraints.txt skia-python aggdraw moderngl bvhio morphit-rs
	@touch $@

bench: build $(STAMPS)/bench-deps
	$(BIN)/python bench/fk_bench.py
	cd bench && ../$(BIN)/python collide_bench.py
	$(BIN)/python bench/render_bench.py
	$(BIN)/python bench/bvh_bench.py
	$(BIN)/python bench/fit_bench.py

# Refit the reference adults' committed models (crates/spherebody-core/data/default-*.json)
# after a change to the anthropometric data or to the sphere decomposition.
model:
	cargo run --release --locked -q -p spherebody-core --example write_default_models

# Rewrite the golden images of tests/test_golden.py (look at them before committing).
golden: build
	$(BIN)/python tests/test_golden.py --update

clean:
	rm -rf $(VENV) $(STAMPS) target
