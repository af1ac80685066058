# Benchmarks (Google Benchmark): never part of `make test`; run with `make bench`.
if(NOT AUV_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Bench.cpp)
foreach(src IN LISTS _bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core)
  target_link_libraries(${name} PRIVATE auv_core benchmark::benchmark auv_warnings)
endforeach()
# CoreBench puts the NN's GFLOP/s next to the machine's peak measured by PeakFlops.cpp (docs/benchmarks.md §3).
if(TARGET CoreBench)
  target_sources(CoreBench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/PeakFlops.cpp)
endif()
# The plant and whole-tick benchmark needs the simulator and the offline runner.
if(TARGET PlantBench)
  target_link_libraries(PlantBench PRIVATE auv_offline_lib)
  target_compile_definitions(PlantBench PRIVATE AUV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()
# The loop-jitter benchmark (docs/realtime-and-can.md §9): a plain program (not Google Benchmark) run by
# run.sh next to cyclictest.
find_package(CLI11 REQUIRED)
add_executable(auv_jitter jitter/auv_jitter.cpp)
target_link_libraries(auv_jitter PRIVATE auv_fw_runtime auv_hal_inproc CLI11::CLI11 auv_warnings)
target_compile_definitions(auv_jitter PRIVATE AUV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# The tail of the control-core step in a saturating closed loop (docs/benchmarks.md §2): a plain program,
# every step timed, run by run.sh (with a short callgrind run for instructions per step when valgrind is there).
add_executable(auv_core_tail tail/auv_core_tail.cpp)
target_link_libraries(auv_core_tail PRIVATE auv_offline_lib auv_hal_linux CLI11::CLI11 auv_warnings)
target_compile_definitions(auv_core_tail PRIVATE AUV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
