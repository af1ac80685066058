# sim_host/: plant models, thruster/ESC model, environment, the offline closed-loop runner and tools.
auv_glob_library(auv_sim_models
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/plant ${CMAKE_CURRENT_SOURCE_DIR}/thruster ${CMAKE_CURRENT_SOURCE_DIR}/env
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS auv_core)

# One executable per file in sim_host/tools/ (e.g. auv_plant_eval.cpp → auv_plant_eval).
# Tools may use CLI11 for their command line.
find_package(CLI11 REQUIRED)
file(GLOB AUV_SIM_TOOLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
# The design and campaign tools (auv_tune, auv_campaign) are host tools: nothing on the vehicle computer runs
# them, so the cross builds (whose time is CI's, docs/vehicle-computer.md) leave them out.
if(CMAKE_CROSSCOMPILING)
  list(FILTER AUV_SIM_TOOLS EXCLUDE REGEX "/auv_tune\\.cpp$")
endif()
foreach(tool_src IN LISTS AUV_SIM_TOOLS)
  get_filename_component(tool_name ${tool_src} NAME_WE)
  add_executable(${tool_name} ${tool_src})
  target_link_libraries(${tool_name} PRIVATE auv_sim_models auv_warnings CLI11::CLI11)
endforeach()

# auv_tune (gain design, docs/gain-design.md): its library sim_host/tune and the config loaders it reads the
# thruster and scenario files with.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tune)
  target_link_libraries(auv_tune PRIVATE auv_tune_lib auv_config)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/offline/CMakeLists.txt)
  add_subdirectory(offline)
endif()
add_subdirectory(can)  # auv_sim: the plant on SocketCAN (after offline/: it reuses auv_offline_lib)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(campaign)  # auv_campaign: Monte-Carlo over plant mismatch (docs/campaign.md)
endif()
