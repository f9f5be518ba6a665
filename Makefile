# Thin wrapper: every target sets up the machine first (scripts/setup is a fast no-op when done).
BUILD   ?= build
JOBS    ?= 2
WERROR  ?= ON
SSS     := $(BUILD)/apps/sss_slam/sss-slam
DEMO_OUT ?= out/demo

.PHONY: setup build demo test bench sanitize fuzz format clean

setup:
	@scripts/setup

build: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DSSS_WERROR=$(WERROR) > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(SSS) simulate --preset paper --seed 1 --out $(DEMO_OUT)/paper
	$(SSS) run $(DEMO_OUT)/paper --out $(DEMO_OUT)/run
	$(SSS) evaluate $(DEMO_OUT)/run

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	bench/run $(BUILD)

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer.
sanitize: setup
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSSS_SANITIZE=ON \
	  -DSSS_WERROR=$(WERROR) -DSSS_BUILD_BENCH=OFF > /dev/null
	@cmake --build build-asan -j $(JOBS)
	ctest --test-dir build-asan --output-on-failure -j $(JOBS)

# The libFuzzer targets of the XTF and JSF readers (clang), FUZZ_SECONDS each (make test runs 30 s).
FUZZ_SECONDS ?= 300
fuzz: build
	tests/fuzz/run_fuzz.sh $(CURDIR) $(CURDIR)/build-fuzz $(FUZZ_SECONDS) $(BUILD)/tests/write_test_jsf

format:
	@find src apps tests bench -name '*.cc' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD) build-asan build-fuzz
