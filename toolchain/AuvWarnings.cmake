# Strict warnings, as errors, for project code only (third-party headers come in as SYSTEM includes).
add_library(auv_warnings INTERFACE)
target_compile_options(auv_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror
  -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference -Wformat=2
  -Wimplicit-fallthrough -Wmisleading-indentation -Wduplicated-cond -Wlogical-op)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # GCC-only flags are harmless to drop on clang.
  target_compile_options(auv_warnings INTERFACE -Wno-unknown-warning-option)
endif()

# Flags for code that must behave like embedded firmware: no exceptions, no RTTI.
add_library(auv_embedded_flags INTERFACE)
target_compile_options(auv_embedded_flags INTERFACE -fno-exceptions -fno-rtti)
