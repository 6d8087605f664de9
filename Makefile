# The README's two commands. Each installs what is missing, builds, then runs.
#   make demo   set-up + the main job (`trajfuse run`, configs/run.yaml) on its built-in default
#   make test   set-up + every test (unit, integration, Python) via ctest, the
#               regression gate (`trajfuse regress`, configs/regression.yaml), then the
#               sanitizer build's unit tests and 10 s of every fuzz target
BUILD ?= build
JOBS ?= 2
# Unity build (tests/README.md): a few large translation units, each heavy
# header parsed once per batch; precompiled headers then buy nothing.
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 -DTRAJFUSE_PCH=OFF

# The sanitizer build (tests/fuzz/README.md): clang, no SUMO, every library
# instrumented for ASan, UBSan and libFuzzer's coverage, the libraries
# unity-built as the main build is (precompiled headers off: a batch parses
# each heavy header once anyway). It holds the fuzz targets and the
# unit tests that need no SUMO (test_predictor, test_eval, the CLI they run).
SAN_BUILD ?= build-san
FUZZ_TIME ?= 600
SAN_FLAGS = -DCMAKE_CXX_COMPILER=clang++ -DTRAJFUSE_FUZZ=ON -DTRAJFUSE_WITH_SUMO=OFF \
  -DTRAJFUSE_BUILD_BENCH=OFF -DTRAJFUSE_PYTHON=OFF -DTRAJFUSE_WERROR=OFF \
  -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only" \
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 -DTRAJFUSE_PCH=OFF

.PHONY: deps configure build demo test bench san-build fuzz clean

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

test: build san-build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)
	$(BUILD)/apps/trajfuse regress --suite configs/regression.yaml \
	  --reference results/reference/regression.json --out $(BUILD)/regress
	$(SAN_BUILD)/tests/test_predictor --gtest_brief=1
	$(SAN_BUILD)/tests/test_eval --gtest_brief=1
	bash scripts/run-fuzz.sh $(SAN_BUILD) 10

san-build: deps
	@if [ ! -f $(SAN_BUILD)/CMakeCache.txt ]; then cmake -S . -B $(SAN_BUILD) -G Ninja $(SAN_FLAGS); fi
	cmake --build $(SAN_BUILD) --target fuzz_targets test_predictor test_eval -j$(JOBS)

fuzz: san-build
	bash scripts/run-fuzz.sh $(SAN_BUILD) $(FUZZ_TIME)

bench: build
	cmake --build $(BUILD) --target benches -j$(JOBS)
	@for b in $(BUILD)/bench/bench_*; do [ -x "$$b" ] && [ -f "$$b" ] || continue; echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD) $(SAN_BUILD)
