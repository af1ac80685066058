# tests/fuzz: coverage-guided fuzzing with libFuzzer (docs/fuzzing.md). Three targets, each one file with an
# LLVMFuzzerTestOneInput:
#   fuzz_frames  every frame decoder and the receive path (RxChannel, RxDispatcher, the DroneCAN receivers)
#   fuzz_config  every TOML loader (firmware, controller, thrusters, trajectory, scenario)
#   fuzz_node    the controller node as a state machine, the safety invariants checked after every tick
# Two builds of the same sources:
#   AUV_FUZZ=ON (preset fuzz, clang-14): the libFuzzer programs, -fsanitize=fuzzer,address,undefined
#     (the libraries get the coverage instrumentation through the preset's -fsanitize=fuzzer-no-link);
#     `make fuzz` runs them (tests/fuzz/run_fuzz.sh).
#   otherwise (every normal build, GCC): <target>_replay, the same function linked with ReplayMain.cpp,
#     registered with CTest (label unit) to run the committed corpus tests/fuzz/corpus/<target>/ once, so
#     `make test` replays every seed and every kept finding without clang.
set(AUV_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
get_filename_component(AUV_FUZZ_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../config ABSOLUTE)  # the shipped config/

# The replay's main, compiled once for the three replay programs.
if(NOT AUV_FUZZ)
  add_library(auv_fuzz_replay_main OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/ReplayMain.cpp)
  target_link_libraries(auv_fuzz_replay_main PRIVATE auv_warnings)
endif()

# auv_add_fuzz_target(<name> SOURCE <file> LIBS <libs...>)
function(auv_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "SOURCE" "LIBS" ${ARGN})
  if(AUV_FUZZ)
    set(exe ${name})
    add_executable(${exe} ${ARG_SOURCE})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe ${name}_replay)
    add_executable(${exe} ${ARG_SOURCE} $<TARGET_OBJECTS:auv_fuzz_replay_main>)
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS} auv_warnings)
  target_compile_definitions(${exe} PRIVATE AUV_CONFIG_DIR="${AUV_FUZZ_CONFIG_DIR}")
  if(NOT AUV_FUZZ)
    add_test(NAME Fuzz.${name}.ReplayCorpus COMMAND ${exe} ${AUV_FUZZ_CORPUS}/${name})
    set_tests_properties(Fuzz.${name}.ReplayCorpus PROPERTIES LABELS unit TIMEOUT 300)
  endif()
endfunction()

auv_add_fuzz_target(fuzz_frames SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/FuzzFrames.cpp LIBS auv_protocol)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/FuzzConfig.cpp)
  auv_add_fuzz_target(fuzz_config SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/FuzzConfig.cpp
    LIBS auv_config auv_offline_lib)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/FuzzNode.cpp)
  auv_add_fuzz_target(fuzz_node SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/FuzzNode.cpp
    LIBS auv_app auv_config auv_hal_inproc)
endif()

# The seed generator (MakeCorpus.cpp): built on request only (`--target fuzz_make_corpus`).
if(NOT AUV_FUZZ)
  add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/MakeCorpus.cpp)
  target_link_libraries(fuzz_make_corpus PRIVATE auv_protocol auv_warnings)
endif()

# Regular unit tests of the real bugs the targets found (regression/, label unit; docs/fuzzing.md §6).
if(NOT AUV_FUZZ AND COMMAND auv_add_gtests)
  auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/regression LIBS auv_protocol)
endif()
