# auv-nn-firmware: adaptive two-layer NN trajectory-tracking controller firmware for underwater vehicles.
# Targets: auv_core (OS-free control core), auv_config (TOML loader, host/firmware start-up only),
# auv_protocol (OS-free CAN codec), HAL backends, the plant simulator and the tests/benchmarks.
cmake_minimum_required(VERSION 3.25)
project(auv_nn_firmware VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AUV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AUV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(AUV_CORE_ONLY "Build only the OS-free core (bare-metal / cross check)" OFF)

# Same floating-point results on every target: no fused multiply-add contraction. GCC contracts a*b+c into
# one FMA by default in C++ wherever the target has the instruction (aarch64, the Cortex-M7's vfma.f64; not
# x86-64's baseline SSE2), which rounds once instead of twice and makes a cross-built run differ from the
# host's in the last bits. docs/vehicle-computer.md records the cross-vs-host comparison this buys.
# AUV_FP_CONTRACT=ON (the x86-64-v3 benchmark preset only) lets GCC fuse instead: faster where the target has
# FMA, deterministic run to run, but not the committed digests' bits (docs/benchmarks.md §5).
option(AUV_FP_CONTRACT "Allow fused multiply-add contraction (gives up the same bits on every target)" OFF)
if(AUV_FP_CONTRACT)
  add_compile_options(-ffp-contract=fast)
else()
  add_compile_options(-ffp-contract=off)
endif()
# ... and the same order of every sum. Eigen vectorises with the target's SIMD unit: two-lane SSE2 on x86-64,
# NEON on aarch64 (whose multiply-add packets are fused by intrinsic, which -ffp-contract=off cannot reach),
# nothing for doubles on armhf and the M7. The packets change the order of the additions in the NN's
# products and norms, and with it the last bits. Scalar Eigen everywhere gives the same bits on x86-64,
# aarch64 and the Cortex-M7 (tests: CrossIdentity.*, m7_replay_qemu); armhf still differs in the last bits. The price is host
# speed, measured in docs/vehicle-computer.md; AUV_PORTABLE_FLOAT=OFF trades the identity for the SIMD path.
option(AUV_PORTABLE_FLOAT "Same floating-point results on every target (scalar Eigen)" ON)
if(AUV_PORTABLE_FLOAT)
  add_compile_definitions(EIGEN_DONT_VECTORIZE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/toolchain")
include(AuvWarnings)
include(AuvLibrary)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(auv_hal_headers INTERFACE)
target_include_directories(auv_hal_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(firmware)
if(NOT AUV_CORE_ONLY)
  add_subdirectory(hal)
  add_subdirectory(sim_host)
  if(AUV_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()
if(NOT AUV_CORE_ONLY)
  include(packaging/Packaging.cmake)  # the .deb (make deb; docs/packaging.md)
endif()
# Bare-metal Cortex-M7 image (toolchain/cortex-m7.cmake, preset m7): startup, linker script, image, its tests.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  enable_testing()
  add_subdirectory(firmware/targets/m7)
endif()
