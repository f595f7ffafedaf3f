# Thin front end over CMake. The two set-up commands of the README:
#   make run    install what is missing, build, run insd on the simulated sensors (Ctrl-C stops)
#   make test   install what is missing, build everything, run the whole suite (ASan+UBSan build,
#               plus the concurrency tests under ThreadSanitizer)
JOBS    ?= $(shell nproc)
CMAKE   ?= cmake
RELEASE := build/release
ASAN    := build/asan
# Sanitizer builds: -O1 keeps the tests quick and the stacks readable; -g1 (line tables only)
# halves the compile time of the template-heavy estimator code against full debug info.
SANFLAGS := -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"
TSAN    := build/tsan
WERROR  ?= $(if $(CI),ON,OFF)
CONFIG  ?= config/default.toml

.PHONY: all deps deps-test release run test test-asan test-tsan bench load soak accuracy clean

all: release

deps:
	@deploy/install-deps.sh run

deps-test:
	@deploy/install-deps.sh test

release: deps
	@$(CMAKE) -S . -B $(RELEASE) -DCMAKE_BUILD_TYPE=Release -DINSD_WERROR=$(WERROR) >/dev/null
	@$(CMAKE) --build $(RELEASE) -j $(JOBS)

run: release
	$(RELEASE)/bin/insd --config $(CONFIG)

test: deps-test test-asan test-tsan

test-asan:
	@$(CMAKE) -S . -B $(ASAN) $(SANFLAGS) -DINSD_SANITIZE=address -DINSD_WERROR=$(WERROR) >/dev/null
	@$(CMAKE) --build $(ASAN) -j $(JOBS)
	cd $(ASAN) && ctest --output-on-failure -j $(JOBS)

test-tsan:
	@$(CMAKE) -S . -B $(TSAN) $(SANFLAGS) -DINSD_SANITIZE=thread -DINSD_CONCURRENCY_ONLY=ON -DINSD_WERROR=$(WERROR) >/dev/null
	@$(CMAKE) --build $(TSAN) -j $(JOBS) --target concurrency_tests
	cd $(TSAN) && ctest --output-on-failure -j $(JOBS) -L concurrency

# Builds only the benchmarks (target benches) and runs each one CMake registered (benches.txt).
bench: deps
	@$(CMAKE) -S . -B $(RELEASE) -DCMAKE_BUILD_TYPE=Release -DINSD_WERROR=$(WERROR) >/dev/null
	@$(CMAKE) --build $(RELEASE) -j $(JOBS) --target benches
	@for b in $$(cat $(RELEASE)/benches.txt); do echo "== $$b"; $$b || exit 1; done

# Load and soak (issue #11, tests/soak/): `make load` runs the real-time pipeline 600 s under
# stress-ng beside cyclictest (DURATION=s to shorten); `make soak` runs 24 simulated hours in
# lockstep on the release build (SIM_HOURS=h), then SOAK_ASAN_HOURS under ASan's leak checker.
# Figures: the printed tables and $(RELEASE)/load.json, $(RELEASE)/soak.json, $(ASAN)/soak.json.
SOAK_ASAN_HOURS ?= 2
SOAK_ASAN_TARGETS := insd insd_plugin_sim insd_plugin_ekf insd_plugin_complementary insd_plugin_recorder insd_plugin_dds
load: release
	tests/soak/load_bench.py --build $(RELEASE) --json $(RELEASE)/load.json

soak: release
	tests/soak/soak.py --build $(RELEASE) --json $(RELEASE)/soak.json
	@$(CMAKE) -S . -B $(ASAN) $(SANFLAGS) -DINSD_SANITIZE=address -DINSD_WERROR=$(WERROR) >/dev/null
	@$(CMAKE) --build $(ASAN) -j $(JOBS) --target $(SOAK_ASAN_TARGETS)
	tests/soak/soak.py --build $(ASAN) --sanitizer address --sim-hours $(SOAK_ASAN_HOURS) --json $(ASAN)/soak.json

# Only what a replay needs is built (the service, its replay/estimator/recorder plugins and the
# scorer), so a fresh clone gets its table in minutes rather than after the whole release tree.
ACCURACY_TARGETS := insd insd-eval insd_plugin_replay insd_plugin_recorder insd_plugin_ekf insd_plugin_complementary
accuracy: deps
	@$(CMAKE) -S . -B $(RELEASE) -DCMAKE_BUILD_TYPE=Release -DINSD_WERROR=$(WERROR) >/dev/null
	@$(CMAKE) --build $(RELEASE) -j $(JOBS) --target $(ACCURACY_TARGETS) uav_flights
	$(RELEASE)/bin/insd-accuracy --build $(RELEASE)
	@echo "== simulated multirotor flights (plugins/sim, target uav_flights): not in ../shared/data"
	$(RELEASE)/bin/insd-accuracy --build $(RELEASE) --data $(RELEASE)/uav-data --json build/accuracy-uav.json

clean:
	rm -rf build

# aarch64 (Raspberry Pi OS 64-bit / Debian arm64): cross build into build/aarch64 with its .deb,
# and its unit tests under qemu-aarch64 user-mode emulation (deploy/README.md).
.PHONY: cross cross-test
cross:
	INSD_WERROR=$(WERROR) JOBS=$(JOBS) deploy/cross-build.sh build/aarch64

cross-test:
	INSD_WERROR=$(WERROR) JOBS=$(JOBS) deploy/cross-test.sh build/aarch64
