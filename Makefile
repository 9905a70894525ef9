# phongkit: the two commands a new user needs.
#   make run   the main job: the lecture's worked examples, the GLSL export, and a
#              1,000,000-case GPU-vs-CPU conformance run on lavapipe and one on SwiftShader
#              with Tint in headless Chromium (the browser backend)
#   make test  formatting, lints and the whole test suite (what CI runs)
#   make images the pictures in docs/ (phongkit render on lavapipe), checked by tests/render.rs
#   make demo  the live demo's assets, served on http://127.0.0.1:8000/ (docs/web.md)
#   make fuzz  every fuzz target for FUZZ_SECONDS (default 600) each, on stable via
#              RUSTC_BOOTSTRAP=1 (needs `cargo install cargo-fuzz`)
#   make bench the conformance throughput target (10M cases; and 10M on SwiftShader and
#              Tint), the specialisation benchmark (all six scenes, then the two its
#              1.05x goal is set on with 9 rounds), the layout, variant and CPU
#              benchmarks, the stress suite, and the CPU micro-benchmarks

CARGO ?= cargo
PHONGKIT := target/release/phongkit
# Quiet, cache-free lavapipe runs: no device-select layer (it prints a warning per
# instance without XDG_RUNTIME_DIR) and no Mesa shader cache (timings stay honest).
export NODEVICE_SELECT := 1
export MESA_SHADER_CACHE_DISABLE := true

.PHONY: setup run test bench images fuzz demo

setup:
	bash scripts/setup-system.sh

run: setup
	$(CARGO) build --release --quiet -p phongkit-conform
	$(PHONGKIT) eval --scene docs/scenes/lecture.json
	$(PHONGKIT) export --all --out-dir glsl
	$(PHONGKIT) conform --cases 1000000
	$(PHONGKIT) conform --cases 1000000 --driver swiftshader --backends wgsl,spirv,glsl,browser

test: setup
	npm ci --prefix web/test --no-audit --no-fund --silent
	PYTHONDONTWRITEBYTECODE=1 python3 -m unittest discover --start-directory scripts --pattern 'test_*.py' --quiet
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets --all-features --quiet -- -D warnings
	$(CARGO) clippy -p phongkit --all-targets --no-default-features --quiet -- -D warnings
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --lib --no-deps --all-features --quiet
	$(CARGO) test --workspace --all-features

bench: setup
	$(CARGO) build --release --quiet -p phongkit-conform
	$(PHONGKIT) conform --cases 10000000 --backends wgsl,spirv,glsl --report docs/conform-10m.json
	$(PHONGKIT) conform --cases 10000000 --driver swiftshader --backends wgsl,spirv,glsl,browser --report docs/conform-10m-swiftshader-browser.json
	$(PHONGKIT) bench specialisation --report docs/bench-specialisation.md
	$(PHONGKIT) bench specialisation --rounds 9 --repetitions 3 --scene "4 point" --scene "8 mixed" --report docs/bench-specialisation-goal-scenes.md
	$(PHONGKIT) bench layouts --report docs/bench-layouts.md
	$(PHONGKIT) bench variants --report docs/bench-variants.md --plot docs/variants.svg
	$(PHONGKIT) bench cpu --report docs/bench-cpu.md
	$(PHONGKIT) stress --report docs/stress.md
	$(CARGO) bench -p phongkit-conform --bench reference --all-features

images: setup
	$(CARGO) build --release --quiet -p phongkit-conform
	$(PHONGKIT) render --scene docs/scenes/exponents.json --size 1080x160 --out docs/render-exponents.png
	$(PHONGKIT) render --scene docs/scenes/four-lights.json --size 640x480 --out docs/render-four-lights.png --diff docs/render-four-lights-diff.png
	$(PHONGKIT) render --scene docs/scenes/low-shininess.json --size 320x320 --out docs/render-low-shininess-phong.png
	$(PHONGKIT) render --scene docs/scenes/low-shininess.json --size 320x320 --variant blinn-phong --out docs/render-low-shininess-blinn-phong.png

# The live demo (docs/web.md): its assets, then a server on 127.0.0.1 until Ctrl-C.
demo:
	$(CARGO) build --release --quiet -p phongkit-conform
	$(PHONGKIT) export --demo web/demo
	python3 -m http.server --bind 127.0.0.1 --directory web/demo 8000

FUZZ_SECONDS ?= 600
FUZZ_TARGETS := scene_file reference_eval differential export cli_args interval_ops report_merge shards

fuzz:
	cd fuzz && for t in $(FUZZ_TARGETS); do \
	  mkdir -p corpus/$$t && \
	  RUSTC_BOOTSTRAP=1 cargo fuzz run $$t corpus/$$t seeds/$$t -- \
	    -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 || exit 1; \
	done
