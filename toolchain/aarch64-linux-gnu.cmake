# Cross toolchain: 64-bit Arm Linux vehicle computers (Raspberry Pi 4/5, Jetson, NXP i.MX8 class), Debian's
# g++-aarch64-linux-gnu (GCC 12). Binaries run on the build machine through qemu-user (CTest prefixes every
# add_test command with CMAKE_CROSSCOMPILING_EMULATOR); docs/vehicle-computer.md has the recipe and pitfalls.
# No CMAKE_FIND_ROOT_PATH: Debian's cross g++ already searches /usr/aarch64-linux-gnu, and the
# architecture-independent header packages (Eigen, CLI11) must still be found under /usr/share.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(AUV_TARGET_SYSROOT /usr/aarch64-linux-gnu)
find_program(AUV_QEMU_USER NAMES qemu-aarch64 qemu-aarch64-static)
if(AUV_QEMU_USER)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${AUV_QEMU_USER} -L ${AUV_TARGET_SYSROOT})
endif()
