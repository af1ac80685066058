# firmware/targets/m7/: the bare-metal Cortex-M7 image (docs/m7-image.md). Added by the top-level
# CMakeLists.txt only when CMAKE_SYSTEM_NAME is Generic (toolchain/cortex-m7.cmake, preset m7).
#   auv_m7_replay   startup (vector table, FPU, .data/.bss, __libc_init_array) + m7.ld + the OS-free libraries
#                   (auv_core, auv_protocol, auv_app) + the replay; runs under qemu-system-arm -M mps2-an500.
# Tests (ctest --preset m7):
#   m7_replay_qemu   the image under QEMU with -icount shift=0 (run_qemu.cmake): rows vs the host's committed
#                    table, instructions per step, stack; passes on exit status 0 and "PASS: " in the output
#   m7_no_heap_nm    no heap / exception / abort / assert / static-destructor symbol in the linked ELF
#   m7_image_size    arm-none-eabi-size within the budget (256 KiB flash, 128 KiB RAM)
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CMAKE_BUILD_TYPE STREQUAL "MinSizeRel")
  # Asserts pull __assert_func → fiprintf → malloc: the image is built with NDEBUG only.
  message(FATAL_ERROR "firmware/targets/m7: build with CMAKE_BUILD_TYPE=Release (NDEBUG; preset m7)")
endif()

set(AUV_M7_FLASH_BUDGET 262144 CACHE STRING "Flash budget of the M7 image [bytes] (text + data)")
set(AUV_M7_RAM_BUDGET 131072 CACHE STRING "RAM budget of the M7 image [bytes] (data + bss + stack)")

# The link fence: every heap, exception, abort/assert and static-destructor entry point is wrapped and no
# __wrap_* is defined, so any reference to one of them fails the link ("undefined reference to
# `__wrap_malloc'"). Itanium/ARM EABI names: _Znwj/_Znaj operator new/new[] (unsigned int size),
# _ZdlPv*/_ZdaPv* operator delete/delete[] (plain, sized, aligned).
set(AUV_M7_FENCED_SYMBOLS
  malloc _malloc_r free _free_r calloc _calloc_r realloc _realloc_r memalign _memalign_r
  _sbrk _sbrk_r
  _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZnwjSt11align_val_t _ZnajSt11align_val_t
  _ZdlPv _ZdlPvj _ZdaPv _ZdaPvj _ZdlPvSt11align_val_t _ZdlPvjSt11align_val_t _ZdaPvSt11align_val_t
  _ZdaPvjSt11align_val_t
  __cxa_allocate_exception __cxa_free_exception __cxa_throw __cxa_rethrow __cxa_begin_catch
  __cxa_end_catch __gxx_personality_v0 _Unwind_Resume
  abort __assert_func __cxa_atexit __aeabi_atexit atexit __cxa_pure_virtual __cxa_guard_acquire)
set(AUV_M7_FENCE "")
foreach(sym IN LISTS AUV_M7_FENCED_SYMBOLS)
  string(APPEND AUV_M7_FENCE ",--wrap=${sym}")
endforeach()
string(SUBSTRING "${AUV_M7_FENCE}" 1 -1 AUV_M7_FENCE)

add_library(auv_m7_startup OBJECT main/Startup.cpp)
target_include_directories(auv_m7_startup PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(auv_m7_startup PRIVATE auv_warnings auv_embedded_flags)

# The replay (shared with the host test tests/m7/M7ReplayTest.cpp) and the image's main.
add_executable(auv_m7_replay main/ReplayImage.cpp replay/Replay.cpp $<TARGET_OBJECTS:auv_m7_startup>)
set_target_properties(auv_m7_replay PROPERTIES SUFFIX ".elf")
target_include_directories(auv_m7_replay PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(auv_m7_replay PRIVATE auv_app auv_warnings auv_embedded_flags m)
target_link_options(auv_m7_replay PRIVATE
  -nostartfiles -T${CMAKE_CURRENT_SOURCE_DIR}/m7.ld
  "-Wl,${AUV_M7_FENCE}"
  -Wl,--print-memory-usage -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/auv_m7_replay.map)
set_property(TARGET auv_m7_replay APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/m7.ld)
# The expected rows are compiled in: rebuild when they change.
set_property(SOURCE main/ReplayImage.cpp APPEND PROPERTY OBJECT_DEPENDS
  ${PROJECT_SOURCE_DIR}/tests/data/m7/replay_expected.inc)

# Flashable files: raw binary (st-flash write … 0x08000000 after relinking FLASH there, docs/m7-image.md) and
# Intel hex (openocd program … verify reset).
find_program(AUV_ARM_NONE_EABI_OBJCOPY arm-none-eabi-objcopy REQUIRED)
add_custom_command(TARGET auv_m7_replay POST_BUILD
  COMMAND ${AUV_ARM_NONE_EABI_OBJCOPY} -O binary $<TARGET_FILE:auv_m7_replay> ${CMAKE_CURRENT_BINARY_DIR}/auv_m7_replay.bin
  COMMAND ${AUV_ARM_NONE_EABI_OBJCOPY} -O ihex $<TARGET_FILE:auv_m7_replay> ${CMAKE_CURRENT_BINARY_DIR}/auv_m7_replay.hex
  VERBATIM)

if(NOT AUV_QEMU_SYSTEM_ARM)
  message(FATAL_ERROR "firmware/targets/m7: qemu-system-arm not found (Debian package qemu-system-arm)")
endif()
# With AUV_PORTABLE_FLOAT (scalar Eigen on host and target, top-level CMakeLists.txt) the image must equal
# the host's table bit for bit, not only within the tolerances.
if(AUV_PORTABLE_FLOAT)
  set(_m7_expect "PASS: bit-identical")
else()
  set(_m7_expect "PASS: ")
endif()
add_test(NAME m7_replay_qemu
  COMMAND ${CMAKE_COMMAND} -DQEMU=${AUV_QEMU_SYSTEM_ARM} -DELF=$<TARGET_FILE:auv_m7_replay>
          "-DEXPECT=${_m7_expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu.cmake)
set_tests_properties(m7_replay_qemu PROPERTIES TIMEOUT 300 LABELS m7)

add_test(NAME m7_no_heap_nm
  COMMAND ${CMAKE_COMMAND} -DNM=${AUV_ARM_NONE_EABI_NM} -DELF=$<TARGET_FILE:auv_m7_replay>
          "-DSYMBOLS=${AUV_M7_FENCED_SYMBOLS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap.cmake)
set_tests_properties(m7_no_heap_nm PROPERTIES LABELS m7)

add_test(NAME m7_image_size
  COMMAND ${CMAKE_COMMAND} -DSIZE=${AUV_ARM_NONE_EABI_SIZE} -DELF=$<TARGET_FILE:auv_m7_replay>
          -DFLASH_BUDGET=${AUV_M7_FLASH_BUDGET} -DRAM_BUDGET=${AUV_M7_RAM_BUDGET} -DSTACK_BYTES=32768
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_size.cmake)
set_tests_properties(m7_image_size PROPERTIES LABELS m7)
