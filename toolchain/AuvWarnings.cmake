# Strict warnings, as errors, for project code only (third-party headers come in as SYSTEM includes).
add_library(auv_warnings INTERFACE)
target_compile_options(auv_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror
  -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference -Wformat=2
  -Wimplicit-fallthrough -Wmisleading-indentation -Wduplicated-cond -Wlogical-op)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string operator+ at -O3 (GCC bug 105329 /
# 105651, fixed in GCC 13); the warning is kept on every other compiler.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(auv_warnings INTERFACE -Wno-restrict)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # GCC-only flags are harmless to drop on clang.
  target_compile_options(auv_warnings INTERFACE -Wno-unknown-warning-option)
endif()

# Flags for code that must behave like embedded firmware: no exceptions, no RTTI.
add_library(auv_embedded_flags INTERFACE)
target_compile_options(auv_embedded_flags INTERFACE -fno-exceptions -fno-rtti)
