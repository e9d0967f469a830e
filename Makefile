# The two entry points of the README. Both install missing Debian packages first.
#   make bench   build Release and run the benchmark driver on its built-in scene
#   make test    build Release and run the whole ctest suite
# Reliability targets (docs/robustness.md, "Sanitizers, static analysis and fuzzing"):
#   make sanitize  build with ASan + UBSan in build-asan and run the sanitizer test subset
#   make tsan      build the concurrency tests with ThreadSanitizer in build-tsan and run them
#   make lint      clang-tidy (.clang-tidy) on the library and tools sources; fails on any finding
#   make fuzz      build the libFuzzer targets (clang) in build-fuzz and run each FUZZ_SECONDS
#   make fuzz-smoke  the same build, each target only replays its committed seed corpus
#   make vectorization-check  ctest -L vectorization with VECTORIZATION_CXX (default clang++-14)
#   make vectorization-baseline  re-record the instruction-count baseline of g++ and clang++-14
#   make vectorization-report    kernels and traversal per compiler and ISA (docs/vectorization.md)
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: deps configure build test bench clean sanitize tsan lint fuzz-build fuzz fuzz-smoke \
        vectorization-check vectorization-baseline vectorization-report

deps:
	bash cmake/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

bench: build
	bash benchmarks/run-default.sh $(BUILD)

clean:
	rm -rf $(BUILD)

# AddressSanitizer + UndefinedBehaviorSanitizer build (its own directory, no benchmarks or
# examples) running every test except the ones that cannot mean anything under the
# sanitizers: the objdump code checks (instrumentation adds calls to every loop), the gates test
# (ASan makes it exceed its timeout; the watertight scene test covers its kernels), the
# package consumer (a second, uninstrumented build) and the misaligned-packet test (its
# packets are misaligned on purpose, which UBSan's alignment check reports on every access).
# docs/robustness.md has the timing.
ASAN_BUILD ?= build-asan
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
SANITIZE_EXCLUDE ?= ^(vectorization_.*|package_consumer|watertight_gates_test|misaligned_packet_test)$$

sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS=$(SANITIZE_FLAGS)" \
	  -DKDPACK_BUILD_BENCHMARKS=OFF -DKDPACK_BUILD_EXAMPLES=OFF $(CMAKE_FLAGS)
	cmake --build $(ASAN_BUILD) -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j$(JOBS) -LE slow -E '$(SANITIZE_EXCLUDE)'

# ThreadSanitizer build (its own directory, no benchmarks or examples) of the tests labelled
# `concurrency` only (ctest -L concurrency names them; each test is its own target). Debian's
# libtbb is not built with -fsanitize=thread, so TSan cannot see the synchronisation inside
# it: run over TBB's workers it reported hundreds of accesses that TBB orders, in kdpack's
# builder frames and on reused stack memory, which no suppression can single out. The tests
# therefore run pinned to one CPU: TBB sizes its arenas by the affinity mask (arena_threads
# caps kdpack's), so it starts no workers, and TSan checks the std::threads the tests start
# (one Scene queried from several threads, Scenes built on several threads at once). The
# TBB-parallel build is checked by its determinism tests and the ASan run instead.
# From a clean build-tsan: 2 min 36 s wall (126 s user) on the 2-core VM at load average 3
# (docs/robustness.md), so .ci/run runs it after `make sanitize`.
TSAN_BUILD ?= build-tsan
TSAN_FLAGS = -fsanitize=thread -fno-omit-frame-pointer

tsan: deps
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS=$(TSAN_FLAGS)" \
	  -DKDPACK_BUILD_BENCHMARKS=OFF -DKDPACK_BUILD_EXAMPLES=OFF $(CMAKE_FLAGS)
	cmake --build $(TSAN_BUILD) -j$(JOBS) --target \
	  $$(ctest --test-dir $(TSAN_BUILD) -N -L concurrency | sed -n 's/^ *Test *#[0-9]*: //p')
	TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
	  taskset -c 0 ctest --test-dir $(TSAN_BUILD) --output-on-failure -L concurrency

# clang-tidy needs only a configured tree (compile_commands.json), not a build. The files are
# the library's and the tools layer's sources; their headers are checked through them
# (HeaderFilterRegex in .clang-tidy).
LINT_BUILD ?= build-lint
LINT_SOURCES = $(shell git ls-files 'kernels/src/*.cpp' 'accel/src/*.cpp' 'examples/tools/src/*.cpp')

lint:
	bash cmake/install-deps.sh lint
	cmake -S . -B $(LINT_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
	  $(CMAKE_FLAGS) > /dev/null
	run-clang-tidy-14 -p $(LINT_BUILD) -j$(JOBS) -quiet $(addprefix $(CURDIR)/,$(LINT_SOURCES))

# libFuzzer targets (tests/fuzz): everything is compiled by clang with the fuzzer's coverage
# hooks plus ASan + UBSan; the targets link the libFuzzer driver. No tests, benchmarks or
# Embree in this tree. tests/fuzz/run.sh writes new inputs to $(FUZZ_BUILD)/corpus, never to
# the committed seeds, and crash reproducers to $(FUZZ_BUILD)/artifacts.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_CXX ?= clang++-14
FUZZ_FLAGS = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_TARGETS = fuzz_scene_build fuzz_scene_load fuzz_ply fuzz_off fuzz_obj fuzz_gltf fuzz_glb fuzz_gz

fuzz-build:
	bash cmake/install-deps.sh fuzz
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=$(FUZZ_CXX) \
	  "-DCMAKE_CXX_FLAGS=$(FUZZ_FLAGS)" -DKDPACK_BUILD_FUZZERS=ON -DKDPACK_BUILD_TESTS=OFF \
	  -DKDPACK_BUILD_BENCHMARKS=OFF -DKDPACK_BUILD_EXAMPLES=OFF -DKDPACK_WITH_EMBREE=OFF $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target $(FUZZ_TARGETS)

fuzz: fuzz-build
	bash tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

fuzz-smoke: fuzz-build
	bash tests/fuzz/run.sh $(FUZZ_BUILD) 0 $(FUZZ_TARGETS)

# The vectorization label (SIMD == scalar on every ISA, the object-code guard of the kernels and
# the traversal, the instruction counts) with another compiler, in its own tree, building only
# what the label runs:
#   make vectorization-check VECTORIZATION_CXX=clang++-14   (docs/vectorization.md)
VECTORIZATION_CXX ?= clang++-14
VECTORIZATION_BUILD ?= build-vectorization-$(notdir $(VECTORIZATION_CXX))
VECTORIZATION_CONFIGURE = -DCMAKE_BUILD_TYPE=Release -DKDPACK_BUILD_BENCHMARKS=OFF \
  -DKDPACK_BUILD_EXAMPLES=OFF -DKDPACK_WITH_TOOLS=OFF -DKDPACK_WITH_EMBREE=OFF $(CMAKE_FLAGS)

vectorization-check:
	bash cmake/install-deps.sh clang
	cmake -S . -B $(VECTORIZATION_BUILD) -DCMAKE_CXX_COMPILER=$(VECTORIZATION_CXX) \
	  $(VECTORIZATION_CONFIGURE)
	cmake --build $(VECTORIZATION_BUILD) -j$(JOBS) --target kdpack_vectorization_tests
	ctest --test-dir $(VECTORIZATION_BUILD) --output-on-failure -j$(JOBS) -L vectorization

# Re-records tests/vectorization/instruction_baseline.json (the instruction-count guard) for
# every compiler of BASELINE_CXX, each in its vectorization-check tree; review the diff and
# commit it. It fails, rather than skips, where a count cannot be taken (no valgrind, an ISA
# this machine lacks).
BASELINE_CXX ?= g++ clang++-14

vectorization-baseline:
	bash cmake/install-deps.sh clang
	for cxx in $(BASELINE_CXX); do \
	  dir=build-vectorization-$$(basename $$cxx); \
	  cmake -S . -B $$dir -DCMAKE_CXX_COMPILER=$$cxx $(VECTORIZATION_CONFIGURE) && \
	  cmake --build $$dir -j$(JOBS) --target kdpack-count-instructions && \
	  KDPACK_UPDATE_INSTRUCTION_BASELINE=1 ctest --test-dir $$dir --output-on-failure \
	    -L instructions || exit 1; \
	done

# The vectorization report (docs/vectorization.md, "The report"): a Release build per
# compiler of REPORT_CXX in build-report-<compiler>, only the three programs it runs, then
# benchmarks/vectorization_report.py over them into REPORT_DIR (report.md, report.json,
# plots). Times need a quiet machine; REPORT_ARGS=--quick checks that it runs (tiny sizes, one
# repetition), REPORT_ARGS=--instructions-only takes only the load-independent counts.
# python3-matplotlib is a Debian package: the system python3, not one first on PATH.
REPORT_CXX ?= g++ clang++-14
REPORT_DIR ?= out/vectorization-report
REPORT_ARGS ?=
REPORT_PYTHON ?= /usr/bin/python3
REPORT_TARGETS = kdpack-bench-kernels kdpack-traversal-stats kdpack-count-instructions

vectorization-report:
	bash cmake/install-deps.sh clang
	for cxx in $(REPORT_CXX); do \
	  dir=build-report-$$(basename $$cxx); \
	  cmake -S . -B $$dir -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=$$cxx \
	    -DKDPACK_BUILD_EXAMPLES=OFF -DKDPACK_WITH_EMBREE=OFF $(CMAKE_FLAGS) && \
	  cmake --build $$dir -j$(JOBS) --target $(REPORT_TARGETS) || exit 1; \
	done
	$(REPORT_PYTHON) benchmarks/vectorization_report.py --out $(REPORT_DIR) $(REPORT_ARGS) \
	  $(foreach cxx,$(REPORT_CXX),build-report-$(notdir $(cxx)))
