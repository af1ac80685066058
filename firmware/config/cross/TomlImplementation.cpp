// TomlImplementation.cpp — toml++'s compiled part, for cross builds only (firmware/config/CMakeLists.txt).
// Debian's libtomlplusplus-dev ships that part as a shared library for the build machine's architecture; a
// target build compiles it once here instead (TOML_HEADER_ONLY=0 everywhere, TOML_IMPLEMENTATION in this TU).
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
