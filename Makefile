# Quick start (README): `make demo` runs the main job on the built-in default scenario,
# `make test` runs the tests. Both install missing Debian packages first.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
TOFIR := $(BUILD)/app/tofir

.PHONY: all deps configure build demo test format clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@$(TOFIR) demo --out out/demo

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 300

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	@rm -rf $(BUILD) out
