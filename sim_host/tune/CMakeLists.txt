# sim_host/tune: the gain design of the NN controller (docs/gain-design.md), used by sim_host/tools/auv_tune.
# Host code: pure functions over the core's types (allocation's pseudo-inverse, NnControllerParams); only
# ScenarioNoise reads a file (through auv_config's TOML reader).
auv_glob_library(auv_tune_lib
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${PROJECT_SOURCE_DIR}
  PUBLIC_LIBS auv_core auv_config)
