# tests/ mirrors the source tree. Each *Test.cpp is its own GoogleTest executable (so a crash in one
# cannot hide another); folders pick the libraries they link. Labels: unit, closedloop, hil.
find_package(GTest REQUIRED)
include(GoogleTest)

set(AUV_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(AUV_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)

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
      AUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/nn LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/reference LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/allocation LIBS auv_core)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/config LIBS auv_config)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/protocol LIBS auv_protocol auv_hal)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/app LIBS auv_app auv_hal_inproc auv_config)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/firmware/runtime LIBS auv_fw_runtime)
if(TRUE)
  auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/hal/inproc LIBS auv_hal_inproc auv_protocol)
endif()
if(TRUE)
  # hal/linux tests need AF_CAN: built and registered (through vcan-run) by tests/hil/CMakeLists.txt.
endif()
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/sim_host/plant LIBS auv_sim_models)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/sim_host/thruster LIBS auv_sim_models)
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR}/sim_host/env LIBS auv_sim_models)

# Folders with their own rules (scripts, CLI tests, closed loop) add a CMakeLists.txt.
foreach(sub tools sim_host/offline bench hil)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
