# Tests of the gain design (sim_host/tune, docs/gain-design.md), label unit: the library (loop margin, the
# rule, the controller file it prints, loaded back with the firmware's loader) and auv_tune's command line.
auv_add_gtests(DIR ${CMAKE_CURRENT_SOURCE_DIR} LIBS auv_tune_lib auv_config auv_sim_models)

# auv_tune's exit codes and error messages (tune_cli.cmake).
add_test(NAME TuneCli.ExitCodesAndMessages
  COMMAND ${CMAKE_COMMAND} -DTUNE=$<TARGET_FILE:auv_tune> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tune_cli "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tune_cli.cmake)
set_tests_properties(TuneCli.ExitCodesAndMessages PROPERTIES LABELS unit TIMEOUT 60)

# The shipped vehicle controller is the tool's design and passes the tool's check (vehicle_file.cmake).
add_test(NAME TuneCli.TheShippedVehicleFileIsTheToolsDesign
  COMMAND ${CMAKE_COMMAND} -DTUNE=$<TARGET_FILE:auv_tune> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/vehicle_file "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/vehicle_file.cmake)
set_tests_properties(TuneCli.TheShippedVehicleFileIsTheToolsDesign PROPERTIES LABELS unit TIMEOUT 60)
