# auv_config: reads and validates the TOML configuration at start-up (never in the loop). Application code:
# it may use the heap and the file system; the core it fills does not.
# toml++ is PUBLIC because TomlReader.hpp (reused by other loaders, e.g. the scenario loader) exposes
# toml::table; consumers need its compile definitions (TOML_HEADER_ONLY=0, TOML_SHARED_LIB=1).
# Cross builds: Debian's tomlplusplus config names the host's shared library, so for a target architecture
# the same headers are used with the compiled part built into auv_config (cross/TomlImplementation.cpp).
if(CMAKE_CROSSCOMPILING)
  find_path(AUV_TOMLPLUSPLUS_INCLUDE_DIR toml++/toml.h PATHS /usr/include REQUIRED)  # arch-independent headers
  add_library(auv_tomlplusplus_target INTERFACE)
  target_include_directories(auv_tomlplusplus_target SYSTEM INTERFACE ${AUV_TOMLPLUSPLUS_INCLUDE_DIR})
  target_compile_definitions(auv_tomlplusplus_target INTERFACE TOML_HEADER_ONLY=0)
  add_library(tomlplusplus::tomlplusplus ALIAS auv_tomlplusplus_target)
else()
  find_package(tomlplusplus REQUIRED)
endif()
auv_glob_library(auv_config
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS auv_core auv_app tomlplusplus::tomlplusplus)
if(CMAKE_CROSSCOMPILING)
  target_sources(auv_config PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cross/TomlImplementation.cpp)
endif()
