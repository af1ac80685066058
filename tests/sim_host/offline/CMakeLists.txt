# Closed-loop tests of the offline runner and of auv_sim's loop (label closedloop): the paper comparison,
# the firmware flow (arming, fw/plant CSVs), determinism, bad scenarios, the simulator node's bus rules.
file(GLOB _offline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
foreach(src IN LISTS _offline_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE auv_offline_lib auv_sim_can GTest::gtest GTest::gtest_main auv_warnings)
  target_compile_definitions(${name} PRIVATE AUV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  gtest_discover_tests(${name} PROPERTIES LABELS closedloop DISCOVERY_TIMEOUT 60)
endforeach()
