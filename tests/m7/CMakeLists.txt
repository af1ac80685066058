# tests/m7/: the host half of the bare-metal Cortex-M7 comparison (docs/m7-image.md). The replay source
# (firmware/targets/m7/replay) is compiled here for the host, exactly as the M7 image compiles it;
# M7ReplayTest (label unit) checks that the committed ReplayParams.hpp and tests/data/m7/replay_expected.inc
# are what the host produces now, and auv_m7_replay_gen regenerates them.
add_library(auv_m7_replay_host STATIC
  ${PROJECT_SOURCE_DIR}/firmware/targets/m7/replay/Replay.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ReplayText.cpp)
target_include_directories(auv_m7_replay_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auv_m7_replay_host PUBLIC auv_app auv_config PRIVATE auv_warnings)

add_executable(auv_m7_replay_gen ${CMAKE_CURRENT_SOURCE_DIR}/auv_m7_replay_gen.cpp)
target_link_libraries(auv_m7_replay_gen PRIVATE auv_m7_replay_host auv_warnings)

auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR} LIBS auv_m7_replay_host LABELS unit)
