# Cross toolchain: bare-metal Arm Cortex-M7 with the double-precision FPU (STM32H7, i.MX RT1060/1170,
# SAM E70 class), Debian's gcc-arm-none-eabi 12.2 with newlib (libstdc++-arm-none-eabi-newlib).
#   -mfpu=fpv5-d16 -mfloat-abi=hard  doubles in hardware (multilib thumb/v7e-m+dp/hard); a single-precision
#                                    M7 (fpv5-sp-d16) would do every double in software.
#   -fno-exceptions -fno-rtti        the firmware's rules; -fno-threadsafe-statics: no __cxa_guard_* (one core,
#                                    statics initialised before the loop).
#   -fno-math-errno                  sqrt becomes vsqrt.f64 instead of a libm call that sets errno.
#   -DEIGEN_ALLOCA=__builtin_alloca  with -std=c++20 (no GNU extensions) newlib's headers do not define alloca
#                                    and Eigen would put its small stack temporaries on the heap instead.
# Images run under qemu-system-arm -M mps2-an500 (a Cortex-M7 board model) with semihosting: the emulator
# line ends in -kernel, so add_test(NAME x COMMAND <image>) runs the image; its exit status is the result.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(AUV_M7_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
set(CMAKE_C_FLAGS_INIT "${AUV_M7_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${AUV_M7_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-math-errno -DEIGEN_ALLOCA=__builtin_alloca")
set(CMAKE_ASM_FLAGS_INIT "${AUV_M7_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${AUV_M7_CPU_FLAGS} --specs=nano.specs -Wl,--gc-sections")
find_program(AUV_ARM_NONE_EABI_SIZE arm-none-eabi-size)
find_program(AUV_ARM_NONE_EABI_NM arm-none-eabi-nm)
find_program(AUV_QEMU_SYSTEM_ARM qemu-system-arm)
if(AUV_QEMU_SYSTEM_ARM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${AUV_QEMU_SYSTEM_ARM} -M mps2-an500 -nographic -monitor none
      -serial none -semihosting-config enable=on,target=native -kernel)
endif()
