# tests/ mirrors the source tree. Each *Test.cpp is its own GoogleTest executable (so a crash in one
# cannot hide another); folders pick the libraries they link. Labels: unit, closedloop, hil.
# AUV_FUZZ (preset fuzz, clang-14): only the libFuzzer programs of tests/fuzz are built (docs/fuzzing.md); every
# other build adds tests/fuzz below for the corpus replay (label unit) and its regression tests.
option(AUV_FUZZ "Build the libFuzzer targets of tests/fuzz instead of the test suite (clang)" OFF)
if(AUV_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
# Cross builds (toolchain/*-linux-*.cmake): Debian's libgtest-dev holds host (amd64) archives only, and
# find_package(GTest) does not take them for the target, so GoogleTest is built from the sources Debian ships
# in /usr/src/googletest (package googletest); its CMake creates the GTest::gtest / GTest::gtest_main aliases.
find_package(GTest QUIET)
if(NOT GTest_FOUND)
  set(AUV_GTEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest sources for cross builds")
  if(NOT EXISTS ${AUV_GTEST_SOURCE_DIR}/CMakeLists.txt)
    message(FATAL_ERROR "GoogleTest: no target library found and no sources in ${AUV_GTEST_SOURCE_DIR} "
                        "(Debian package googletest)")
  endif()
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(${AUV_GTEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)
endif()
include(GoogleTest)

set(AUV_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(AUV_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)

# A test that starts one of the project's programs itself (popen) must start it through the emulator in a
# cross build: the build machines have no binfmt_misc handler for target binaries (docs/vehicle-computer.md).
string(JOIN " " AUV_TEST_EMULATOR ${CMAKE_CROSSCOMPILING_EMULATOR})

# One precompiled header for the GoogleTest programs: GoogleTest and Eigen's dense and SVD headers, which
# every test program parses. Compiling a test program is most of the build (68 % of the release preset's
# compile time, CI's hour); the header takes about 28 % off each (ThrusterEffectivenessTest.cpp: 35.8 s →
# 25.7 s of CPU). GCC uses a precompiled header only where the macros it depends on are defined the same, and
# CMake adds -Winvalid-pch, so with -Werror a program that differs (e.g. without the Eigen definitions
# auv_core and auv_protocol give their users) fails to build instead of silently parsing the headers again.
add_library(auv_test_pch STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/TestPch.cpp)
target_link_libraries(auv_test_pch PRIVATE auv_core GTest::gtest auv_warnings)
target_compile_definitions(auv_test_pch PRIVATE
  AUV_TEST_DATA_DIR="${AUV_TEST_DATA_DIR}" AUV_CONFIG_DIR="${AUV_CONFIG_DIR}"
  AUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AUV_TEST_EMULATOR="${AUV_TEST_EMULATOR}")
target_precompile_headers(auv_test_pch PRIVATE <gtest/gtest.h> <Eigen/Dense> <Eigen/SVD>)

# auv_add_gtests(DIR <folder> LIBS <libs...> [LABELS <labels...>])
function(auv_add_gtests)
  cmake_parse_arguments(ARG "" "DIR" "LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  file(GLOB test_sources CONFIGURE_DEPENDS ${ARG_DIR}/*Test.cpp)
  foreach(src IN LISTS test_sources)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main auv_warnings)
    target_compile_definitions(${name} PRIVATE
      AUV_TEST_DATA_DIR="${AUV_TEST_DATA_DIR}" AUV_CONFIG_DIR="${AUV_CONFIG_DIR}"
      AUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AUV_TEST_EMULATOR="${AUV_TEST_EMULATOR}")
    # A program that changes what those headers see before it includes them (#undef NDEBUG for Eigen's
    # asserts, its own EIGEN_ or GTEST_ macros) must parse them itself: the precompiled header comes first,
    # so its #define would be too late (ThrusterEffectivenessDeathTest.NoMallocSwitchIsLive caught this).
    file(STRINGS ${src} own_macros REGEX "^#[ \t]*(undef|define)[ \t]+(NDEBUG|EIGEN_|eigen_|GTEST_)")
    if(NOT own_macros)
      target_precompile_headers(${name} REUSE_FROM auv_test_pch)
    endif()
    # GCC 12 at -O3 reports std::string's inlined memcpy (operator+ on a temporary) as out of bounds
    # (-Warray-bounds, -Wstringop-overflow; a false positive known to GCC's developers). Without a precompiled header the report is in
    # a system header and suppressed; through one it is not. The firmware and simulator keep both warnings.
    target_compile_options(${name} PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
    gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/nn LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/reference LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/allocation LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/config LIBS auv_config)
# docs/config-schema.md is what `auv_fw --print-schema` prints (tests/config/schema_doc.cmake).
if(TARGET auv_fw)
  add_test(NAME ConfigSchema.CommittedDocIsWhatAuvFwPrints
    COMMAND ${CMAKE_COMMAND} -DFW=$<TARGET_FILE:auv_fw> -DDOC=${PROJECT_SOURCE_DIR}/docs/config-schema.md
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/config_schema "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/config/schema_doc.cmake)
  set_tests_properties(ConfigSchema.CommittedDocIsWhatAuvFwPrints PROPERTIES LABELS unit)
endif()
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/protocol LIBS auv_protocol auv_hal)
# GCC 12 with -fsanitize=address (the asan preset) reports -Wmaybe-uninitialized inside libstdc++'s <regex>
# (std::function's move in regex_automaton.h, which tests/protocol/DbcParser.hpp's std::regex instantiates): a
# false positive in the library, not in the tests. DbcConformanceTest.cpp's pragma covers that file only
# (BusLoadTest did not build at -O1), so the three programs that parse the DBC leave that one warning out in
# an ASan build; every other warning stays an error.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  foreach(dbc_user IN ITEMS BusLoadTest DbcConformanceTest RxChannelTest)
    target_compile_options(${dbc_user} PRIVATE -Wno-maybe-uninitialized)
  endforeach()
endif()
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/protocol/dronecan LIBS auv_protocol auv_hal)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/app LIBS auv_app auv_hal_inproc auv_config)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/firmware/runtime LIBS auv_fw_runtime)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/firmware/runtime/console LIBS auv_console)
if(TRUE)
  auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/hal/inproc LIBS auv_hal_inproc auv_protocol)
endif()
if(TRUE)
  # hal/linux tests need AF_CAN: built and registered (through vcan-run) by tests/hil/CMakeLists.txt.
endif()
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/sim_host/plant LIBS auv_sim_models)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/sim_host/thruster LIBS auv_sim_models)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/sim_host/env LIBS auv_sim_models)
if(TARGET auv_tune_lib)  # host builds only (sim_host/CMakeLists.txt)
  add_subdirectory(sim_host/tune)  # gain design (auv_tune): library tests and its command line
endif()
add_subdirectory(m7)  # host half of the bare-metal M7 image comparison (docs/m7-image.md)

# Folders with their own rules (scripts, CLI tests, closed loop) add a CMakeLists.txt.
foreach(sub tools sim_host/offline sim_host/campaign soak bench hil docs fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
