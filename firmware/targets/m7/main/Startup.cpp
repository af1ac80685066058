// Startup.cpp — reset and fault vectors of the bare-metal Cortex-M7 image (docs/m7-image.md), no OS, no heap:
//   Reset_Handler: FPU on (CPACR CP10/CP11 full access, before any floating-point instruction), copy .data
//   from flash, zero .bss, run the static constructors (__libc_init_array), m7Main(), then report its
//   result to the host by semihosting (SYS_EXIT_EXTENDED) and stop.
// Every other exception parks in Fault_Handler, which reports exit code 125 (a hard fault under QEMU ends
// the run with that code instead of hanging until the test's timeout).
// Symbols __data_*, __bss_*, __stack_top come from m7.ld.
#include <cstddef>
#include <cstdint>

#include "firmware/targets/m7/main/Semihosting.hpp"

extern "C" {
extern std::uint32_t __data_start[];  // NOLINT(bugprone-reserved-identifier): linker-script names
extern std::uint32_t __data_end[];
extern const std::uint32_t __data_load[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern std::uint32_t __stack_top[];
void __libc_init_array();
int m7Main();  // the image's entry (ReplayImage.cpp); C++ forbids calling ::main
[[noreturn]] void Reset_Handler();
[[noreturn]] void Fault_Handler();
// newlib's __libc_init_array calls _init (crti.o's, which -nostartfiles leaves out): nothing to do here.
void _init() {}
}

namespace {

constexpr std::uintptr_t kCpacr = 0xE000ED88U;  //!< Coprocessor Access Control Register (Armv7-M ARM B3.2.20)
constexpr std::uint32_t kCpacrCp10Cp11Full = 0xFU << 20U;  //!< CP10 and CP11 (the FPU): full access
constexpr int kFaultExitCode = 125;

using Vector = void (*)();
constexpr std::size_t kVectors = 16U;  //!< the Armv7-M system exceptions; no device interrupts are used

}  // namespace

// Vector table (Armv7-M ARM B1.5.3): initial SP, then the handlers. m7.ld places it at the start of flash.
__attribute__((section(".isr_vector"), used)) const Vector kVectorTable[kVectors] = {
    reinterpret_cast<Vector>(__stack_top),  // NOLINT: the table's first word is the initial stack pointer
    Reset_Handler,
    Fault_Handler,  // Reset, NMI
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,  // HardFault, MemManage, BusFault, UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,  // reserved
    Fault_Handler,
    Fault_Handler,  // SVCall, DebugMonitor
    nullptr,
    Fault_Handler,
    Fault_Handler,  // reserved, PendSV, SysTick
};

extern "C" void Reset_Handler() {
  // FPU first: the code below may already use floating-point registers (e.g. for 64-bit copies).
  auto* cpacr = reinterpret_cast<volatile std::uint32_t*>(kCpacr);  // NOLINT: memory-mapped register
  *cpacr = *cpacr | kCpacrCp10Cp11Full;
  asm volatile("dsb\n\tisb" ::: "memory");
  const std::uint32_t* src = __data_load;
  for (std::uint32_t* dst = __data_start; dst < __data_end; ++dst, ++src) {
    *dst = *src;
  }
  for (std::uint32_t* dst = __bss_start; dst < __bss_end; ++dst) {
    *dst = 0U;
  }
  __libc_init_array();
  const int rc = m7Main();
  auv::m7::semihosting::exit(rc);
}

extern "C" void Fault_Handler() {
  auv::m7::semihosting::write("FAULT: exception taken (no handler)\n");
  auv::m7::semihosting::exit(kFaultExitCode);
}
