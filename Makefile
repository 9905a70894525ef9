# phongkit: the two commands a new user needs.
#   make run   the main job: evaluate the lecture's worked examples
#   make test  formatting, lints and the whole test suite (what CI runs)

CARGO ?= cargo
# Quiet, cache-free lavapipe runs (see shared/toolchain-notes.md).
export NODEVICE_SELECT := 1
export MESA_SHADER_CACHE_DISABLE := true

.PHONY: setup run test

setup:
	bash scripts/setup-system.sh

run: setup
	$(CARGO) run --release --quiet -- eval --scene docs/scenes/lecture.json

test: setup
	$(CARGO) fmt --check
	$(CARGO) clippy --all-targets --quiet -- -D warnings
	$(CARGO) test
