# sim_host/can/: auv_sim, the plant simulator on a SocketCAN bus (lock-step and real time). The loop
# (SimLoop) is a library so tests can drive it over the in-process bus; the program adds SocketCAN.
find_package(CLI11 REQUIRED)
auv_glob_library(auv_sim_can
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${PROJECT_SOURCE_DIR}
  PUBLIC_LIBS auv_offline_lib)
add_executable(auv_sim ${CMAKE_CURRENT_SOURCE_DIR}/main/auv_sim.cpp)
target_link_libraries(auv_sim PRIVATE auv_sim_can auv_hal_linux CLI11::CLI11 auv_warnings)
