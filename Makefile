# Two commands: `make run` (set up, build, start the server) and `make test`.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
LISTEN ?= 127.0.0.1:50051
DB ?= var/hyselam.db
# HTTP=127.0.0.1:8080 also serves the web viewer, JSON and /metrics there.
HTTP ?=
CMAKE_FLAGS ?=

.PHONY: all deps configure build run test bench fuzz format clean package

all: build

deps:
	@tools/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	@mkdir -p $(dir $(DB))
	$(BUILD_DIR)/bin/hyselamd --listen $(LISTEN) --db $(DB) $(if $(HTTP),--http $(HTTP))

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

package: build
	cd $(BUILD_DIR) && cpack -G DEB

bench: build
	cmake --build $(BUILD_DIR) -j $(JOBS) --target benchmarks

fuzz:
	@tools/install-deps.sh fuzz
	cmake -S . -B $(BUILD_DIR)-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DHYSELAM_FUZZ=ON
	cmake --build $(BUILD_DIR)-fuzz -j $(JOBS) --target fuzzers

format:
	find server storage clients tests bench -name '*.cc' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) $(BUILD_DIR)-fuzz
