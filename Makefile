# The README's two commands. Both install what is missing from Debian's packages (idempotent, a no-op
# when all is there), configure, build and run. Everything else is plain CMake presets.
#   make test   — the whole CTest suite (unit, closed loop, HIL over vcan; CI runs this)
#   make demo   — the paper's experiment offline and over CAN (auv_sim + auv_fw on vcan), metrics table, plots
#   make bench  — Google Benchmark programs and the loop-jitter benchmark next to cyclictest (not part of make test)
PRESET ?= release
JOBS ?= $(shell nproc)
BUILD_DIR := build/$(PRESET)

# Debian 12 packages the build, the tests and the demo need.
DEB_PACKAGES := cmake ninja-build g++ make pkg-config \
  libeigen3-dev libtomlplusplus-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev \
  python3 python3-matplotlib python3-numpy \
  can-utils iproute2 kmod user-mode-linux rt-tests

.PHONY: deps configure build test demo bench clean deb deb-check

deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  if [ "$$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

configure: deps
	cmake --preset $(PRESET) >/dev/null

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --preset $(PRESET) -j $(JOBS)

demo: build
	./sim_host/scripts/demo.sh $(BUILD_DIR)

bench: build
	./tests/bench/run.sh $(BUILD_DIR)

# The Debian packages (docs/packaging.md): amd64 from the release preset, arm64 from the aarch64 preset
# (cross build), both left in build/deb/. deb-check runs tests/package/check_deb.py on both.
deb: deps
	cmake --preset release >/dev/null && cmake --build --preset release -j $(JOBS)
	cmake --preset aarch64 >/dev/null && cmake --build --preset aarch64 -j $(JOBS)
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
