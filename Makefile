# The two commands of the README: `make demo` and `make test`. Both install what is missing first.
BUILD_DIR ?= build
FUZZ_DIR ?= build-fuzz
SANITIZE_DIR ?= build-sanitize
TSAN_DIR ?= build-tsan
JOBS ?= $(shell nproc)
FUZZ_SECONDS ?= 30
FUZZ_SMOKE_SECONDS ?= 5
# Targets to leave out of the smoke run (space-separated), e.g. one with an open finding.
FUZZ_SMOKE_SKIP ?=
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all setup configure build demo test test-fast test-sanitize test-tsan bench cosim fuzz fuzz-build format clean

all: build

setup:
	@scripts/setup-deps.sh

configure: setup
	@cmake -S . -B $(BUILD_DIR) -G Ninja $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@scripts/demo.sh $(BUILD_DIR)

# The whole suite, every label, then every fuzz target for FUZZ_SMOKE_SECONDS (so the clang
# fuzz build cannot break silently). CI runs this.
test: build fuzz-build
	@ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)
	@FUZZ_SKIP="$(FUZZ_SMOKE_SKIP)" scripts/fuzz.sh $(FUZZ_DIR) $(FUZZ_SMOKE_SECONDS)

# Everything but the tests labelled slow.
test-fast: build
	@ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) -LE slow

# The whole suite, every label, on a build of everything (the golden build's run-time kernel
# libraries too) with AddressSanitizer and UndefinedBehaviorSanitizer. Suppressions, each with
# its reason, are in tests/sanitizers/.
SANITIZER_ENV = ASAN_OPTIONS=halt_on_error=1:exitcode=86:detect_leaks=1:abort_on_error=0 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp:print_suppressions=0:exitcode=86 \
  UBSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/ubsan.supp:print_stacktrace=1:halt_on_error=1:exitcode=86 \
  TSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/tsan.supp:halt_on_error=1:exitcode=86:second_deadlock_stack=1
SANITIZE_CMAKE_FLAGS = -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1"

# SANITIZE_EXCLUDE_LABELS: a ctest label regex to leave out (CI: "slow|heavy", see .ci/run).
test-sanitize: setup
	@cmake -S . -B $(SANITIZE_DIR) -G Ninja $(SANITIZE_CMAKE_FLAGS) -DTHREEFOLD_SANITIZE=address,undefined \
	  > $(SANITIZE_DIR).configure.log 2>&1 || (cat $(SANITIZE_DIR).configure.log; exit 1)
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@$(SANITIZER_ENV) ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j $(JOBS) \
	  $(if $(SANITIZE_EXCLUDE_LABELS),-LE '$(SANITIZE_EXCLUDE_LABELS)')

# ThreadSanitizer over the concurrent parts: the thread runtime (golden and ir builds' channels,
# its unit tests and every testbench on golden and ir), the PoCL rings and their host threads
# (the testbenches on pocl, the seed designs on PoCL). The cycle model's host threads are
# SystemC coroutines on one OS thread: nothing there for TSan to see.
test-tsan: setup
	@cmake -S . -B $(TSAN_DIR) -G Ninja $(SANITIZE_CMAKE_FLAGS) -DTHREEFOLD_SANITIZE=thread \
	  > $(TSAN_DIR).configure.log 2>&1 || (cat $(TSAN_DIR).configure.log; exit 1)
	@cmake --build $(TSAN_DIR) -j $(JOBS)
	@$(SANITIZER_ENV) ctest --test-dir $(TSAN_DIR) --output-on-failure -j $(JOBS) -LE slow \
	  -R '^runtime/|^testbench/(sdk|pocl)_|^pocl/'

bench: build
	@scripts/bench.sh $(BUILD_DIR)

# The channels design with its level producer as RTL (Verilator) on the bundled scene, the
# RTL's waveform in waveforms/, and yosys's area beside the estimator's.
cosim: build
	@scripts/cosim.sh $(BUILD_DIR)

# The libFuzzer targets (tests/fuzz), built with clang-15 and the address and undefined-behaviour
# sanitizers.
fuzz-build: setup
	@cmake -S . -B $(FUZZ_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_COMPILER=clang-15 -DCMAKE_CXX_COMPILER=clang++-15 -DTHREEFOLD_FUZZ=ON > $(FUZZ_DIR).configure.log 2>&1 \
	  || (cat $(FUZZ_DIR).configure.log; exit 1)
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target fuzz_targets

# Every fuzz target for FUZZ_SECONDS each.
fuzz: fuzz-build
	@scripts/fuzz.sh $(FUZZ_DIR) $(FUZZ_SECONDS)

format:
	@find host kernels model testbench tests -name '*.cpp' -o -name '*.hpp' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) $(FUZZ_DIR) $(BUILD_DIR).configure.log $(FUZZ_DIR).configure.log
