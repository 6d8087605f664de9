# The README's two commands. Each installs what is missing, builds, then runs.
#   make demo   set-up + the main job (`trajfuse run`, configs/run.yaml) on its built-in default
#   make test   set-up + every test (unit, integration, Python) via ctest, then the
#               regression gate (`trajfuse regress`, configs/regression.yaml)
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# The libFuzzer targets (tests/fuzz/README.md): a clang build without SUMO,
# every library instrumented (coverage, ASan, UBSan), unity-built to keep it short.
FUZZ_BUILD ?= build-fuzz
FUZZ_TIME ?= 600
FUZZ_FLAGS = -DCMAKE_CXX_COMPILER=clang++ -DTRAJFUSE_FUZZ=ON -DTRAJFUSE_WITH_SUMO=OFF \
  -DTRAJFUSE_BUILD_TESTS=OFF -DTRAJFUSE_BUILD_BENCH=OFF -DTRAJFUSE_PYTHON=OFF -DTRAJFUSE_WERROR=OFF \
  -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only" \
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16

.PHONY: deps configure build demo test bench fuzz fuzz-build clean

deps:
	bash scripts/install-deps.sh

# Ninja where the build folder is new (it schedules 2 cores better than make's
# recursive Makefiles); an existing folder keeps the generator it was made with.
configure: deps
	@if [ -f $(BUILD)/CMakeCache.txt ]; then cmake -S . -B $(BUILD) $(CMAKE_FLAGS); \
	else cmake -S . -B $(BUILD) -G Ninja $(CMAKE_FLAGS); fi

build: configure
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	$(BUILD)/apps/trajfuse run --config configs/run.yaml --out results/runs/default

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)
	$(BUILD)/apps/trajfuse regress --suite configs/regression.yaml \
	  --reference results/reference/regression.json --out $(BUILD)/regress

fuzz-build: deps
	@if [ ! -f $(FUZZ_BUILD)/CMakeCache.txt ]; then cmake -S . -B $(FUZZ_BUILD) -G Ninja $(FUZZ_FLAGS); fi
	cmake --build $(FUZZ_BUILD) --target fuzz_targets -j$(JOBS)

fuzz: fuzz-build
	bash scripts/run-fuzz.sh $(FUZZ_BUILD) $(FUZZ_TIME)

bench: build
	@for b in $(BUILD)/bench/bench_*; do echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD)
