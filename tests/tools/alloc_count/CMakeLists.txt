# The LD_PRELOAD allocation counter (AllocCount.cpp) and its positive control (AllocCountControl.cpp).
# Included from tests/hil/CMakeLists.txt, which registers the tests that use them.
add_library(auv_alloc_count MODULE ${CMAKE_CURRENT_SOURCE_DIR}/AllocCount.cpp)
target_link_libraries(auv_alloc_count PRIVATE auv_warnings)
# The shim must not pull in libstdc++'s allocator or unwinder state of its own.
target_compile_options(auv_alloc_count PRIVATE -fno-exceptions -fno-rtti)
set_target_properties(auv_alloc_count PROPERTIES PREFIX "lib")

add_executable(AllocCountControl ${CMAKE_CURRENT_SOURCE_DIR}/AllocCountControl.cpp)
target_link_libraries(AllocCountControl PRIVATE auv_warnings)
# -fno-builtin: keep every allocation call a real call into the shim.
target_compile_options(AllocCountControl PRIVATE -fno-builtin)
