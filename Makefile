# The two entry points of the README. Both install missing Debian packages first.
#   make bench   build Release and run the benchmark driver on its built-in scene
#   make test    build Release and run the whole ctest suite
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: deps configure build test bench clean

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
