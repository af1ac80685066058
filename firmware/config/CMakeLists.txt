# auv_config: reads and validates the TOML configuration at start-up (never in the loop). Application code:
# it may use the heap and the file system; the core it fills does not.
find_package(tomlplusplus REQUIRED)
auv_glob_library(auv_config
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS auv_core
  PRIVATE_LIBS tomlplusplus::tomlplusplus)
