// Semihosting.hpp — the Arm semihosting calls the image uses to talk to qemu-system-arm (-semihosting-config
// enable=on,target=native): SYS_WRITE0 (print a NUL-terminated string on the host's stdout) and
// SYS_EXIT_EXTENDED (end the emulation with an exit status). "Semihosting for AArch32 and AArch64", Arm
// IHI 0069: operation number in r0, parameter in r1, `bkpt 0xAB` on M-profile. No newlib stdio: printf's
// buffers would pull in malloc, which the image's link fence forbids (docs/m7-image.md). On a real board
// without a debugger attached, bkpt faults: the flight image must not call these (they are the test harness).
#pragma once

#include <cstdint>

namespace auv::m7::semihosting {

inline std::uint32_t call(std::uint32_t op, const void* arg) {
  std::uint32_t result = 0U;
  asm volatile("mov r0, %1\n\tmov r1, %2\n\tbkpt 0xAB\n\tmov %0, r0"
               : "=r"(result)
               : "r"(op), "r"(arg)
               : "r0", "r1", "memory");
  return result;
}

inline void write(const char* text) {
  constexpr std::uint32_t kSysWrite0 = 0x04U;
  static_cast<void>(call(kSysWrite0, text));
}

[[noreturn]] inline void exit(int status) {
  constexpr std::uint32_t kSysExitExtended = 0x20U;
  constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026U;
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
  static_cast<void>(call(kSysExitExtended, block));
  for (;;) {
    asm volatile("wfi");
  }
}

}  // namespace auv::m7::semihosting
