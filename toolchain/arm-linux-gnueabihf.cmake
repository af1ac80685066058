# Cross toolchain: 32-bit Armv7-A hard-float Linux vehicle computers (Raspberry Pi 2/3 on Raspberry Pi OS
# 32-bit, Navio2, BeagleBone), Debian's g++-arm-linux-gnueabihf (GCC 12; defaults -march=armv7-a+fp
# -mfloat-abi=hard -mthumb; size_t and long are 32-bit). Binaries run through qemu-arm under CTest;
# docs/vehicle-computer.md has the recipe and pitfalls.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
set(AUV_TARGET_SYSROOT /usr/arm-linux-gnueabihf)
find_program(AUV_QEMU_USER NAMES qemu-arm qemu-arm-static)
if(AUV_QEMU_USER)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${AUV_QEMU_USER} -L ${AUV_TARGET_SYSROOT})
endif()
