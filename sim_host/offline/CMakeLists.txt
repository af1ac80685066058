# The offline closed loop: library (tests reuse it) + the auv_offline program.
find_package(CLI11 REQUIRED)
auv_glob_library(auv_offline_lib
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${PROJECT_SOURCE_DIR}
  PUBLIC_LIBS auv_sim_models auv_app auv_config auv_telemetry auv_hal_inproc)
add_executable(auv_offline ${CMAKE_CURRENT_SOURCE_DIR}/main/auv_offline.cpp)
target_link_libraries(auv_offline PRIVATE auv_offline_lib CLI11::CLI11 auv_warnings)
