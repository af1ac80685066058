# The Monte-Carlo campaign (docs/campaign.md): the mismatch on the models and the draws (unit), the
# [mismatch] scenario table on the closed loop and the auv_campaign command line (closedloop). Host builds
# only, like auv_campaign itself (sim_host/CMakeLists.txt).
if(NOT TARGET auv_campaign_lib)
  return()
endif()
foreach(name PlantMismatchTest CampaignDrawTest MismatchScenarioTest)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE auv_campaign_lib GTest::gtest GTest::gtest_main auv_warnings)
  target_compile_definitions(${name} PRIVATE AUV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endforeach()
gtest_discover_tests(PlantMismatchTest PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(CampaignDrawTest PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(MismatchScenarioTest PROPERTIES LABELS closedloop DISCOVERY_TIMEOUT 60)

# A small campaign end to end (campaign_cli.cmake): run twice → byte-identical campaign.csv; one draw run
# alone → its row of the local run; a bad [mismatch] scenario → exit 1 with file/key/reason.
add_test(NAME CampaignCli.ReproducibleDrawsAndSummary
  COMMAND ${CMAKE_COMMAND} -DCAMPAIGN=$<TARGET_FILE:auv_campaign> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/campaign_cli "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/campaign_cli.cmake)
set_tests_properties(CampaignCli.ReproducibleDrawsAndSummary PROPERTIES LABELS closedloop TIMEOUT 300)
