# The README's two commands. Both install what is missing from Debian's packages (idempotent, a no-op
# when all is there), configure, build and run. Everything else is plain CMake presets.
#   make test   — the whole CTest suite on the host (unit, closed loop, HIL over vcan), the aarch64 suite under
#                 qemu-user, the Cortex-M7 image under qemu-system-arm, each libFuzzer target for 10 s
#                 (test-fuzz, docs/fuzzing.md), the threaded programs under TSan (test-tsan), and the Debian
#                 package checks (CI runs this; docs/vehicle-computer.md)
#   make lint   — clang-format 14 over every tracked C/C++ file (lint-format, the first step of make test) and
#                 clang-tidy 14 (.clang-tidy but its static analyzer, every warning an error) over firmware/,
#                 hal/ and sim_host/ (lint-tidy, in make check-all: CI's hour)
#   make check-all — make test, plus lint-tidy, the armhf build and suite under qemu-arm, the cross suites in
#                 full, the clang static analyzer over firmware/, hal/, sim_host/ (lint-analyzer), clang-tidy
#                 over tests/ (lint-tests), the mutation audit, the sanitizer builds, the 10-minute HIL soak
#                 (hil-soak) and the libFuzzer targets (fuzz, FUZZ_SECONDS each)
#   make demo   — the paper's experiment offline and over CAN (auv_sim + auv_fw on vcan), metrics table, plots
#   make bench  — Google Benchmark programs, the control step's tail (auv_core_tail) and the loop-jitter benchmark
#                 interleaved with cyclictest, then the NN/allocation/tick benchmarks again in the x86-64-v3
#                 preset (AVX2 + FMA) where the CPU has it (not part of make test; docs/benchmarks.md)
PRESET ?= release
JOBS ?= $(shell nproc)
BUILD_DIR := build/$(PRESET)

# Debian 12 packages the build, the tests and the demo need.
DEB_PACKAGES := cmake ninja-build g++ make pkg-config \
  libeigen3-dev libtomlplusplus-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev \
  python3 python3-matplotlib python3-numpy \
  git clang-format-14 clang-tidy-14 \
  can-utils iproute2 kmod user-mode-linux rt-tests
# ... and what the vehicle-computer part of `make test` and `make deb` needs on top (about 2.5 GB installed,
# most of it newlib's libstdc++ for the M7): cross compilers, the emulators, GoogleTest's sources for the
# cross builds, and the package tools.
CROSS_PACKAGES := g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user googletest \
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm \
  dpkg-dev file lintian adduser systemd

.PHONY: deps deps-cross configure build lint lint-format lint-tidy lint-analyzer lint-tests test test-host test-aarch64 \
  test-armhf test-m7 build-aarch64 build-armhf build-m7 check-all demo bench clean deb deb-check \
  mutate test-asan test-tsan

# $(call install-missing,<packages>): apt-get install those not installed yet.
define install-missing
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  if [ "$$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi
endef

deps:
	$(call install-missing,$(DEB_PACKAGES))

deps-cross: deps
	$(call install-missing,$(CROSS_PACKAGES))

# AUV_HIL_AARCH64: hil.aarch64 runs build/aarch64's auv_fw in the loop (tests/hil/CMakeLists.txt); make test
# builds that preset before the host suite (test-host). Off in a plain `cmake --preset release`.
configure: deps
	cmake --preset $(PRESET) -DAUV_HIL_AARCH64=ON >/dev/null

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

# Style (make lint, the first step of make test): lint-format fails on any clang-format difference in a
# tracked C/C++ file; lint-tidy runs clang-tidy on the project's own translation units from the release
# build's compile database (configure writes it; nothing needs building) and fails on any warning.
# CI's hour: clang-tidy is the slowest step there is. Without its analyzer, lint-tidy took 2151 s of CPU
# (1401 s wall with TIDY_JOBS=2 on the shared machine) for the 103 translation units of firmware/ (53),
# hal/ (7) and sim_host/ (43), about 21 s each (Eigen-heavy headers); the analyzer (clang-analyzer-*, the
# path-sensitive checks of .clang-tidy) would add about 15 s per unit. On a fresh CI machine that is about
# 18 min of the hour, which the cross suites and the HIL groups need, so make test runs lint-format only and
# make check-all runs lint-tidy, the analyzer over the same files (lint-analyzer) and every check over
# tests/ (lint-tests). Run `make lint` before pushing a change to firmware/, hal/ or sim_host/.
# TIDY_SKIP: files (regex, from the repository root) to leave out, e.g. while a change to them is in
# progress; empty on main.
CLANG_FORMAT ?= clang-format-14
RUN_CLANG_TIDY ?= run-clang-tidy-14
TIDY_JOBS ?= 2
TIDY_SKIP ?=
# The analyzer part of .clang-tidy (its Checks list, with the same exclusions and their reasons).
ANALYZER_CHECKS = $(shell sed -n 's/^ *\(-\?clang-analyzer-[^,]*\),.*/\1/p' .clang-tidy | paste -sd, -)
tidy = $(RUN_CLANG_TIDY) -clang-tidy-binary clang-tidy-14 -p $(BUILD_DIR) -j $(TIDY_JOBS) -quiet \
  '^$(CURDIR)/(?!($(TIDY_SKIP))$$)($(1))/'

lint: lint-format lint-tidy

lint-format: deps
	git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 $(CLANG_FORMAT) --dry-run -Werror

lint-tidy: configure
	$(call tidy,firmware|hal|sim_host) -checks=-clang-analyzer-*

lint-analyzer: configure
	$(call tidy,firmware|hal|sim_host) -checks=-*,$(ANALYZER_CHECKS)

lint-tests: configure
	$(call tidy,tests)

# test-host builds the aarch64 preset first: hil.aarch64 (AUV_HIL_AARCH64=ON) runs that build's auv_fw.
test: lint-format test-host test-aarch64 test-m7 test-fuzz test-tsan deb-check

test-host: build build-aarch64
	ctest --preset $(PRESET) -j $(JOBS)

build-aarch64 build-armhf build-m7: build-%: deps-cross
	cmake --preset $* >/dev/null
	cmake --build --preset $* -j $(JOBS)

test-aarch64 test-armhf test-m7: test-%: build-%
	ctest --preset $* -j $(JOBS)

# What does not fit CI's hour (measured, docs/vehicle-computer.md): the armhf target, whose cross build alone
# takes about 20 min on this 2-core machine (the slowest of the four), and the cross suites in full (the five
# long closed-loop runs under qemu-user, several minutes each; make test covers their scenarios bit for bit
# through CrossIdentity).
check-all: test lint-tidy build-armhf lint-analyzer lint-tests mutate test-asan test-tsan hil-soak fuzz
	ctest --preset armhf -j $(JOBS)
	ctest --preset aarch64-all -j $(JOBS)
	ctest --preset armhf-all -j $(JOBS)

# The mutation audit of the safety logic (tests/mutate/mutants.txt): each mutant alone is written into its
# file, the mutant's test targets are rebuilt in build/mutate (release preset), the file is restored at once
# and the mutant's tests run; fails if any mutant survives. Never commit while it runs: the mutated file is
# in the working tree during each build. Not in make test (CI's hour): 23 mutants, all killed, took 29 min
# wall (14.5 min CPU) at JOBS=1 on the shared machine, 9 of them the unmutated baseline. MUTATE_ARGS e.g.
# --only <id>[,<id>].
MUTATE_ARGS ?=
mutate: deps
	/usr/bin/python3 tests/mutate/run_mutants.py --build-dir build/mutate --jobs $(JOBS) $(MUTATE_ARGS)

# The sanitizer builds. test-tsan is in make test (its build is about 3-4 min on an idle 2-core machine);
# test-asan only in make check-all: its build of the whole tree alone is over CI's spare time. Both
# presets compile at -O1 -g1 instead of RelWithDebInfo's -O2 -g: line tables are all a sanitizer report
# needs, and a test program takes about half the CPU (ThrusterEffectivenessTest.cpp under ASan: 76 s -> 38 s,
# its object 33 MB -> 7 MB). The tests'
# precompiled header (tests/CMakeLists.txt) is used as in every preset (88 of the 144 test translation units;
# the offline, campaign and hal/linux programs have their own rules). Measured on this 2-core machine while it was
# shared (load 6-9, nice 5, -j 2):
#   test-asan: the asan preset (AddressSanitizer + UndefinedBehaviorSanitizer, any finding fatal), every test
#     labelled unit or closedloop but the two below. The whole tree (386 build steps) took 2110 s of CPU (was
#     about an hour at -O2 -g), 67 min wall. Of the 737 tests (739 labelled, less the two left out), 734
#     passed and 3 were skipped (below), no sanitizer report. The long ones: TenMinutesWithCurrentAndNoise
#     659 s, CrossIdentity's two runs 333 s and 349 s (digests equal), the campaign CLI test 240 s. 734 of
#     them (and hil.alloc_count.control) ran at -j 2 in 735 s wall, 1072 s of CPU; the other three ran while
#     the build did. Measured on the tree before the navigation plausibility gate and the fuzz corpus replay
#     landed; their tests (NavPlausibility, NavGateConfig, NavGateClosedLoop, Fuzz.*, FuzzFindings: 31) and
#     the node, supervisor, config and closed-loop safety tests they touch (44) then passed under ASan too,
#     no report (27 programs built at nice 19 beside a CI run; their build time was not measured).
#   test-tsan: the tsan preset, only the programs with threads: the SPSC ring, the telemetry writer, the
#     real-time setup's thread start, the simulator loops and the real firmware loop against the simulator on
#     the shared in-process bus. Their 102 build steps took 311 s of CPU (was 10 min), 9.6 min wall; 21 tests
#     in 18 s, 20 passed, 1 skipped, no race reported. On an idle 2-core machine about 3-4 min (estimated).
# Skipped or left out (each says why; a GTEST_SKIP shows as "Skipped" in ctest's summary, not as a pass):
#   - RealtimeSetup.LockMemoryLocksOrExplains (ASan, TSan; skipped): VmLck is 0 kB after a successful
#     mlockall (the shadow memory); the VmLck check runs in every build without a sanitizer
#     (tests/hal/linux/RealtimeSetupTest.cpp).
#   - ControlAllocatorNoHeap.HooksCountAllocations, .AllocateAndReconfigureDoNotAllocate (ASan; skipped): the
#     sanitizer owns malloc, so the malloc hooks cannot count; NoHeapTest still counts every operator new
#     (tests/core/allocation/ControlAllocatorNoHeapTest.cpp, tests/support/CountingAllocator.hpp).
#   - hil.alloc_count.control (ASan; left out, ASAN_EXCLUDE): the allocation counter is an LD_PRELOAD malloc
#     shim, and ASan refuses to start behind it ("ASan runtime does not come first in initial library
#     list"); two owners of malloc cannot both count. It runs in make test (release).
#   - Soak.OneHourOfTheVehicleScenarioHoldsEveryRule (ASan; left out, ASAN_EXCLUDE): one simulated hour does
#     not finish within its 900 s limit at ASan's speed (timed out); the same loop code runs under ASan in
#     the closed-loop tests, CrossIdentity's runs of every shipped scenario (333 s and 349 s, digests equal)
#     and the campaign CLI test. It runs in make test (release).
#   - FirmwareLoopInProcess (TSan; timing only): its real-time bounds (iterations and steps per period,
#     tracking) are not checked at TSan's speed and the Arm comes at 0.5 s; the threads, the bus and every
#     functional check run (tests/sim_host/offline/FirmwareLoopInProcessTest.cpp). Under ASan it runs whole.
TSAN_TARGETS := SpscRingTest TelemetryWriterTest RealtimeSetupTest SimLoopLockStepTest SimLoopRealtimeTest \
  FirmwareLoopInProcessTest
TSAN_TESTS := ^(SpscRing|SpscRingStress|TelemetryWriter|RealtimeSetup|SimLoopLockStepTest|SimLoopRealtimeTest|FirmwareLoopInProcess)\.
ASAN_EXCLUDE := ^(hil\.alloc_count\.control|Soak\.OneHourOfTheVehicleScenarioHoldsEveryRule)$$
test-asan: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -L 'unit|closedloop' -E '$(ASAN_EXCLUDE)' -j $(JOBS)

test-tsan: deps
	cmake --preset tsan >/dev/null
	cmake --build --preset tsan -j $(JOBS) --target $(TSAN_TARGETS)
	ctest --test-dir build/tsan -R '$(TSAN_TESTS)' -j $(JOBS) --output-on-failure --no-tests=error

demo: build
	./sim_host/scripts/demo.sh $(BUILD_DIR)

bench: build
	./tests/bench/run.sh $(BUILD_DIR)
	JOBS=$(JOBS) ./tests/bench/run_v3.sh

# make fuzz — coverage-guided fuzzing with libFuzzer (docs/fuzzing.md): configures and builds the fuzz preset
# (clang-14, ASan + UBSan, tests/fuzz only) and runs fuzz_frames, fuzz_config and fuzz_node one after the other
# for FUZZ_SECONDS each under nice (tests/fuzz/run_fuzz.sh), printing executions, coverage (cov/ft) and
# crashes per target; findings go to build/fuzz/findings/<target>/ and any finding fails the run. In make
# check-all with FUZZ_SECONDS (120). make test replays the committed corpus with GCC (Fuzz.*.ReplayCorpus,
# label unit) and runs each target for FUZZ_CI_SECONDS (10) through test-fuzz: the clang build of the preset
# is about 3 min on an idle 2-core machine (docs/fuzzing.md §5). FUZZ_PACKAGES: clang-14 and its libFuzzer and
# sanitizer runtimes (libclang_rt.fuzzer-x86_64.a is in libclang-rt-14-dev, only recommended by clang-14),
# llvm-14 for the symbolizer of the reports.
FUZZ_PACKAGES := clang-14 libclang-rt-14-dev llvm-14
FUZZ_SECONDS ?= 120
FUZZ_CI_SECONDS ?= 10
FUZZ_TARGETS ?= fuzz_frames fuzz_config fuzz_node
.PHONY: deps-fuzz fuzz test-fuzz
deps-fuzz: deps
	$(call install-missing,$(FUZZ_PACKAGES))

fuzz: deps-fuzz
	cmake --preset fuzz >/dev/null
	nice -n 10 cmake --build --preset fuzz -j $(JOBS)
	FUZZ_SECONDS=$(FUZZ_SECONDS) tests/fuzz/run_fuzz.sh build/fuzz $(FUZZ_TARGETS)

test-fuzz: deps-fuzz
	cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz -j $(JOBS)
	FUZZ_SECONDS=$(FUZZ_CI_SECONDS) tests/fuzz/run_fuzz.sh build/fuzz $(FUZZ_TARGETS)

# make campaign — Monte-Carlo robustness campaign (docs/campaign.md §7): CAMPAIGN_DRAWS draws of
# CAMPAIGN_SCENARIO shortened to CAMPAIGN_DURATION_S (60 s transient + 90 s measured on the vehicle scenario;
# 200 draws x nn/pd/ct take about a quarter of an hour on two cores), every core, into build/campaign/.
CAMPAIGN_SCENARIO ?= config/scenarios/npsauv_vehicle_current_noise.toml
CAMPAIGN_DRAWS ?= 200
CAMPAIGN_DURATION_S ?= 150
CAMPAIGN_SEED ?= 1
.PHONY: campaign
campaign: configure
	cmake --build --preset $(PRESET) -j $(JOBS) --target auv_campaign
	$(BUILD_DIR)/sim_host/campaign/auv_campaign local --scenario $(CAMPAIGN_SCENARIO) --draws $(CAMPAIGN_DRAWS) \
	  --duration-s $(CAMPAIGN_DURATION_S) --seed $(CAMPAIGN_SEED) --jobs $(JOBS) --out build/campaign

# make soak — the vehicle scenario (config/scenarios/npsauv_vehicle_current_noise.toml) for SOAK_DURATION_S
# simulated (6 h), NN, offline, in windows of SOAK_WINDOW_S (1 h); tests/soak/check_soak.py checks the
# weights (max ‖Ẑ‖_F of the last hour ≤ the first's), no error growth from the first hour to the last, no
# non-finite value, the resident memory flat after the first hour, and no rejected frame or fault. CI runs
# the one-hour version (ctest -R Soak). Wall time measured on this 2-core machine: see the Makefile note in
# tests/soak/CMakeLists.txt and config/scenarios/RESULTS.md.
SOAK_DURATION_S ?= 21600
SOAK_WINDOW_S ?= 3600
.PHONY: soak
soak: configure
	cmake --build --preset $(PRESET) -j $(JOBS) --target auv_offline
	cmake -DOFFLINE=$(BUILD_DIR)/sim_host/offline/auv_offline -DPYTHON=/usr/bin/python3 -DSOURCE=$(CURDIR) \
	  -DWORK=build/soak -DDURATION_S=$(SOAK_DURATION_S) -DWINDOW_S=$(SOAK_WINDOW_S) -P tests/soak/soak.cmake

# make hil-soak — the HIL soak (tests/hil/hil_soak.py, tests/hil/README.md): auv_fw and auv_sim in lock-step
# over vcan (inside User-Mode Linux where the kernel has no CAN) on the soak's scenario for HIL_SOAK_DURATION_S
# simulated (10 min: 600 000 round trips), candump and a kernel-counting peer on the bus; checks every counter
# per CAN ID, the telemetry file (no row lost), the weights and memory (tests/soak/check_soak.py) and the
# telemetry and plant CSV == auv_offline byte for byte. In make check-all, not make test (CI's hour): 1036-1305 s
# wall on this 2-core machine at load 6-8 (1.6-2.1 ms per round trip in UML). Work files (a 157 MB candump
# log among them) in build/hil-soak. The same run is CTest's hil.soak with -DAUV_HIL_SOAK=ON.
HIL_SOAK_DURATION_S ?= 600
.PHONY: hil-soak
hil-soak: configure
	cmake --build --preset $(PRESET) -j $(JOBS) --target auv_fw auv_sim auv_offline
	/usr/bin/python3 tests/hil/hil_soak.py --duration-s $(HIL_SOAK_DURATION_S) \
	  --fw $(CURDIR)/$(BUILD_DIR)/firmware/runtime/auv_fw --sim $(CURDIR)/$(BUILD_DIR)/sim_host/can/auv_sim \
	  --offline $(CURDIR)/$(BUILD_DIR)/sim_host/offline/auv_offline --source $(CURDIR) --work $(CURDIR)/build/hil-soak

# The Debian packages (docs/packaging.md): amd64 from the release preset, arm64 from the aarch64 preset
# (cross build), both left in build/deb/. deb-check runs tests/package/check_deb.py on both.
deb: build build-aarch64
	rm -rf build/deb && mkdir -p build/deb
	for p in release aarch64; do \
	  cpack --config build/$$p/CPackConfig.cmake -B build/deb/stage-$$p >/dev/null && \
	  mv build/deb/stage-$$p/*.deb build/deb/ && rm -rf build/deb/stage-$$p || exit 1; \
	done
	@ls -l build/deb/*.deb

deb-check: deb
	/usr/bin/python3 tests/package/check_deb.py --dir build/deb --require-arch amd64 --require-arch arm64

clean:
	rm -rf build
