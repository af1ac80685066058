# The Monte-Carlo campaign over plant mismatch (docs/campaign.md): library (tests reuse it) + auv_campaign.
find_package(CLI11 REQUIRED)
auv_glob_library(auv_campaign_lib
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${PROJECT_SOURCE_DIR}
  PUBLIC_LIBS auv_offline_lib)
add_executable(auv_campaign ${CMAKE_CURRENT_SOURCE_DIR}/main/auv_campaign.cpp)
target_link_libraries(auv_campaign PRIVATE auv_campaign_lib CLI11::CLI11 auv_warnings)
# summary runs the plot script from the source tree unless --plot-script names another.
target_compile_definitions(auv_campaign PRIVATE
  AUV_CAMPAIGN_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/sim_host/scripts/campaign_plots.py")
