# auv_config: reads and validates the TOML configuration at start-up (never in the loop). Application code:
# it may use the heap and the file system; the core it fills does not.
# toml++ is PUBLIC because TomlReader.hpp (reused by other loaders, e.g. the scenario loader) exposes
# toml::table; consumers need its compile definitions (TOML_HEADER_ONLY=0, TOML_SHARED_LIB=1).
find_package(tomlplusplus REQUIRED)
auv_glob_library(auv_config
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS auv_core auv_app tomlplusplus::tomlplusplus)
