# The README's two commands. Each installs what is missing, builds, then runs.
#   make demo   set-up + the main job on its built-in default
#   make test   set-up + every test (unit, integration, Python) via ctest
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: deps configure build demo test bench clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	mkdir -p results/runs/demo
	$(BUILD)/apps/trajfuse candidates --in examples/histories.jsonl \
	  --out results/runs/demo/candidates.jsonl --summary

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

bench: build
	@for b in $(BUILD)/bench/bench_*; do echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD)
