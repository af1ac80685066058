// ReplayImage.cpp — m7Main(), entered from Startup.cpp's Reset_Handler, of the bare-metal Cortex-M7 image
// auv_m7_replay (docs/m7-image.md): runs
// auv::m7::runReplay (the real ControllerNode, supervisor, CAN codec and control core with the npsauv_paper
// firmware parameters against a small fixed plant), compares every recorded row with the host's committed
// rows (tests/data/m7/replay_expected.inc) and reports, over semihosting:
//   - how many of the compared doubles are bit-identical to x86-64, the largest differences, and whether
//     they are inside the stated tolerances (kTol* below) — exit 1 if not;
//   - instructions per control-core step and per node iteration, measured with SysTick under
//     qemu-system-arm -icount shift=0 (one instruction = 1 ns of virtual time; the SysTick-ticks-to-
//     instructions ratio is calibrated in this run on a loop of known length) — exit 2 if the worst node
//     iteration exceeds kInstructionBudget;
//   - the stack high-water mark (stack painted before the run) — exit 3 if above m7.ld's __stack_size.
#include <array>
#include <cstdint>
#include <cstring>
#include <new>

#include "firmware/targets/m7/main/Semihosting.hpp"
#include "firmware/targets/m7/replay/Replay.hpp"
#include "firmware/targets/m7/replay/ReplayParams.hpp"

extern "C" {
extern std::uint32_t __stack_limit[];  // NOLINT(bugprone-reserved-identifier): m7.ld
extern std::uint32_t __stack_top[];
}

namespace {

using auv::m7::ReplayRow;
namespace sh = auv::m7::semihosting;

// ---- the host's rows -------------------------------------------------------------------------------------
const ReplayRow kExpected[] = {
#include "tests/data/m7/replay_expected.inc"
};
static_assert(
    sizeof(kExpected) / sizeof(kExpected[0]) == static_cast<std::size_t>(auv::m7::kReplayRows),
    "tests/data/m7/replay_expected.inc has the wrong number of rows: regenerate it (docs/m7-image.md)");

// ---- tolerances (docs/m7-image.md, "Bit identity") -------------------------------------------------------
// Both builds compile with -ffp-contract=off (top-level CMakeLists.txt: no vfma.f64 contraction), so + − × ÷
// √ round identically; what differs is Eigen's SSE2 vectorisation on x86-64 (products and norms summed in a
// different order than the M7's scalar loops): a host build with -DEIGEN_DONT_VECTORIZE matches this image
// bit for bit (docs/m7-image.md); newlib's libm could differ from glibc's too, but did not in this run. The
// first armed step already differs in the last bits, and the closed loop (plant → NN adaptation →
// commands) carries that along. Measured over this 2 s run (docs/m7-image.md): |Δ command|
// ≤ 5.5e-11, relative |Δ‖Ŵ‖|, |Δ‖V̂‖| ≤ 4.3e-11, |Δ η| ≤ 6.9e-18 m, every ThrusterCmd field equal. The bounds
// sit two orders of magnitude above that and far below anything the wire (1/32767) or a thruster can show.
constexpr double kTolCommand = 1e-8;  //!< |Δ command| [-] (command ∈ [−1, 1])
constexpr int kTolWireLsb = 1;        //!< |Δ ThrusterCmd field| [1/32767]: one rounding-edge flip at most
constexpr double kTolNormRelative = 1e-8;  //!< |Δ‖Ŵ‖|/‖Ŵ‖, |Δ‖V̂‖|/‖V̂‖ [-]
constexpr double kTolEta =
    1e-12;  //!< |Δ η| [m, rad] (the plant moves up to 0.15 m in 2 s: 1 ulp = 2.8e-17 m)
/// 1 ms at 400 MHz (the slowest STM32H7 / i.MX RT class part in the brief) at one instruction per cycle.
constexpr std::uint64_t kInstructionBudget = 400'000U;

// ---- text out (no stdio) ---------------------------------------------------------------------------------
class Line {
 public:
  Line& operator<<(const char* s) {
    while (*s != '\0' && n_ + 1U < buf_.size()) {
      buf_[n_++] = *s++;
    }
    buf_[n_] = '\0';
    return *this;
  }
  Line& operator<<(std::uint64_t v) {
    std::array<char, 24> d{};
    std::size_t k = 0U;
    do {
      d[k++] = static_cast<char>('0' + static_cast<int>(v % 10U));
      v /= 10U;
    } while (v != 0U && k < d.size());
    while (k > 0U && n_ + 1U < buf_.size()) {
      buf_[n_++] = d[--k];
    }
    buf_[n_] = '\0';
    return *this;
  }
  Line& operator<<(int v) {
    if (v < 0) {
      *this << "-";
      return *this << static_cast<std::uint64_t>(-static_cast<std::int64_t>(v));
    }
    return *this << static_cast<std::uint64_t>(v);
  }
  /// Three significant digits, e.g. 1.23e-12 (for the report only; the comparison uses the bits).
  Line& sci(double v) {
    if (v != v) {
      return *this << "nan";
    }
    if (v < 0.0) {
      *this << "-";
      v = -v;
    }
    if (v == 0.0) {
      return *this << "0";
    }
    int e = 0;
    for (int i = 0; i < 700 && v >= 10.0; ++i, ++e) {
      v /= 10.0;
    }
    for (int i = 0; i < 700 && v < 1.0; ++i, --e) {
      v *= 10.0;
    }
    auto digits = static_cast<std::uint64_t>(v * 100.0 + 0.5);  // 100 … 1000
    if (digits >= 1000U) {
      digits /= 10U;
      ++e;
    }
    *this << digits / 100U << "." << (digits / 10U) % 10U << digits % 10U << "e" << e;
    return *this;
  }
  void print() {
    *this << "\n";
    sh::write(buf_.data());
    n_ = 0U;
    buf_[0] = '\0';
  }

 private:
  std::array<char, 160> buf_{};
  std::size_t n_ = 0U;
};

// ---- SysTick as an instruction counter -------------------------------------------------------------------
// Armv7-M ARM B3.3: SYST_CSR/RVR/CVR. 24-bit down-counter on the processor clock, no interrupt; extended
// to 32 bits in software (calls must be < 2^24 ticks apart: every replay step is far shorter).
constexpr std::uintptr_t kSystCsr = 0xE000E010U;
constexpr std::uintptr_t kSystRvr = 0xE000E014U;
constexpr std::uintptr_t kSystCvr = 0xE000E018U;
constexpr std::uint32_t kSystMask = 0x00FFFFFFU;
std::uint32_t g_tick_last = 0U;
std::uint32_t g_tick_total = 0U;

volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);  // NOLINT: memory-mapped register
}

void sysTickStart() {
  reg(kSystRvr) = kSystMask;
  reg(kSystCvr) = 0U;
  reg(kSystCsr) = 0x5U;  // CLKSOURCE = processor clock, ENABLE; TICKINT off
  g_tick_last = reg(kSystCvr) & kSystMask;
  g_tick_total = 0U;
}

std::uint32_t sysTicks() {
  const std::uint32_t now = reg(kSystCvr) & kSystMask;
  g_tick_total += (g_tick_last - now) & kSystMask;  // down-counter
  g_tick_last = now;
  return g_tick_total;
}

/// SysTick ticks for 2·n instructions (a subs/bne loop: exactly two instructions per iteration).
std::uint32_t ticksForLoop(std::uint32_t n) {
  const std::uint32_t t0 = sysTicks();
  asm volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
  return sysTicks() - t0;
}

// ---- stack high-water mark -------------------------------------------------------------------------------
constexpr std::uint32_t kStackPaint = 0xA5C3A5C3U;

void paintStack() {
  std::uint32_t here = 0U;
  auto* const sp = reinterpret_cast<std::uint32_t*>(&here);  // NOLINT: below our own frame is free
  for (std::uint32_t* p = __stack_limit; p + 64 < sp; ++p) {
    *p = kStackPaint;
  }
}

std::uint32_t stackUsedBytes() {
  const std::uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == kStackPaint) {
    ++p;
  }
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

// ---- comparison ------------------------------------------------------------------------------------------
struct Compare {
  std::size_t rows = 0U;
  bool structure_ok = true;       //!< step, state, readiness equal on every row
  std::uint32_t doubles = 0U;     //!< doubles compared
  std::uint32_t identical = 0U;   //!< … of them bit-identical
  std::uint32_t wire_equal = 0U;  //!< ThrusterCmd fields equal
  std::uint32_t wire_fields = 0U;
  int wire_max = 0;                             //!< largest |Δ field| [LSB]
  double command_max = 0.0;                     //!< largest |Δ command|
  double norm_rel_max = 0.0;                    //!< largest relative |Δ‖Ŵ‖|, |Δ‖V̂‖|
  double eta_max = 0.0;                         //!< largest |Δ η|
  std::uint32_t first_diff_step = 0xFFFFFFFFU;  //!< first step with any non-identical double
};

bool sameBits(double a, double b) {
  std::uint64_t x = 0U;
  std::uint64_t y = 0U;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

double absDiff(double a, double b) {
  return a > b ? a - b : b - a;
}

void note(Compare& c, std::uint32_t step, double got, double want, double& worst, double scale) {
  ++c.doubles;
  if (sameBits(got, want)) {
    ++c.identical;
    return;
  }
  if (step < c.first_diff_step) {
    c.first_diff_step = step;
  }
  const double d = scale > 0.0 ? absDiff(got, want) / scale : absDiff(got, want);
  if (!(d <= worst)) {  // NaN-safe: a NaN becomes the worst difference
    worst = d;
  }
}

void compareRow(const ReplayRow& got, void* context) {
  auto* c = static_cast<Compare*>(context);
  if (c->rows >= sizeof(kExpected) / sizeof(kExpected[0])) {
    c->structure_ok = false;
    return;
  }
  const ReplayRow& want = kExpected[c->rows++];
  if (got.step != want.step || got.state != want.state || got.readiness != want.readiness) {
    c->structure_ok = false;
  }
  for (std::size_t i = 0; i < got.wire.size(); ++i) {
    const int d = got.wire[i] - want.wire[i];
    const int ad = d < 0 ? -d : d;
    ++c->wire_fields;
    c->wire_equal += ad == 0 ? 1U : 0U;
    if (ad > c->wire_max) {
      c->wire_max = ad;
    }
    note(*c, got.step, got.command[i], want.command[i], c->command_max, 0.0);
  }
  const double w_scale = want.w_norm > 0.0 ? want.w_norm : 1.0;
  const double v_scale = want.v_norm > 0.0 ? want.v_norm : 1.0;
  note(*c, got.step, got.w_norm, want.w_norm, c->norm_rel_max, w_scale);
  note(*c, got.step, got.v_norm, want.v_norm, c->norm_rel_max, v_scale);
  for (std::size_t i = 0; i < got.eta.size(); ++i) {
    note(*c, got.step, got.eta[i], want.eta[i], c->eta_max, 0.0);
  }
}

// ---- static storage without destructors (no atexit, no heap) ---------------------------------------------
alignas(auv::m7::ReplayCoreLaw) unsigned char g_law_storage[sizeof(auv::m7::ReplayCoreLaw)];
Compare g_compare{};

std::uint64_t instructions(std::uint64_t ticks, std::uint64_t insn_per_kilotick) {
  return ticks * insn_per_kilotick / 1000U;
}

}  // namespace

extern "C" int m7Main() {
  paintStack();
  sysTickStart();
  constexpr std::uint32_t kCalibrationLoops = 1'000'000U;
  const std::uint32_t cal_ticks = ticksForLoop(kCalibrationLoops);
  // Instructions per 1000 SysTick ticks (2 instructions per loop iteration).
  const std::uint64_t insn_per_kilotick = cal_ticks > 0U ? 2000ULL * kCalibrationLoops / cal_ticks : 0U;

  auto* law = ::new (static_cast<void*>(g_law_storage)) auv::m7::ReplayCoreLaw(&sysTicks);
  const auv::core::CoreParams params = auv::m7::replayCoreParams();
  if (!law->init(params, auv::m7::replayInitialEta())) {
    Line fail;
    fail << "FAIL: the core rejects the replay parameters";
    fail.print();
    return 1;
  }
  const auv::m7::ReplayResult res = auv::m7::runReplay(*law, params.thrusters, auv::m7::replayNodeConfig(),
                                                       &sysTicks, &compareRow, &g_compare);
  const Compare& c = g_compare;
  const auv::m7::ReplayTiming& lt = law->timing();
  const auv::m7::ReplayTiming& nt = res.node_timing;

  Line line;
  line << "m7 replay: " << static_cast<std::uint64_t>(c.rows) << " rows, "
       << static_cast<std::uint64_t>(res.armed_steps) << " armed steps, run " << (res.ok ? "ok" : "FAILED");
  line.print();
  line << "bit-identical doubles: " << static_cast<std::uint64_t>(c.identical) << "/"
       << static_cast<std::uint64_t>(c.doubles)
       << "; ThrusterCmd fields equal: " << static_cast<std::uint64_t>(c.wire_equal) << "/"
       << static_cast<std::uint64_t>(c.wire_fields) << " (max |d| " << c.wire_max << " LSB)";
  line.print();
  line << "max |d command| ";
  line.sci(c.command_max) << ", max rel |d norm| ";
  line.sci(c.norm_rel_max) << ", max |d eta| ";
  line.sci(c.eta_max) << ", first differing step ";
  if (c.first_diff_step == 0xFFFFFFFFU) {
    line << "none";
  } else {
    line << static_cast<std::uint64_t>(c.first_diff_step);
  }
  line.print();
  line << "calibration: " << static_cast<std::uint64_t>(cal_ticks) << " SysTick ticks for "
       << 2ULL * kCalibrationLoops << " instructions (" << insn_per_kilotick
       << " instructions per 1000 ticks)";
  line.print();
  const std::uint64_t law_mean =
      lt.law_steps > 0U ? instructions(lt.law_total, insn_per_kilotick) / lt.law_steps : 0U;
  const std::uint64_t node_mean =
      nt.node_ticks > 0U ? instructions(nt.node_total, insn_per_kilotick) / nt.node_ticks : 0U;
  const std::uint64_t node_max = instructions(nt.node_max, insn_per_kilotick);
  line << "instructions per control-core step: mean " << law_mean << ", max "
       << instructions(lt.law_max, insn_per_kilotick) << " (" << static_cast<std::uint64_t>(lt.law_steps)
       << " steps)";
  line.print();
  line << "instructions per law reset on arming (ControlCore::init): max "
       << instructions(lt.reset_max, insn_per_kilotick) << " (" << static_cast<std::uint64_t>(lt.resets)
       << " resets)";
  line.print();
  line << "instructions per node iteration (decode+supervisor+core+encode): mean " << node_mean << ", max "
       << node_max << " (budget " << kInstructionBudget << ")";
  line.print();
  const std::uint32_t stack_used = stackUsedBytes();
  const auto stack_size = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                                     reinterpret_cast<std::uintptr_t>(__stack_limit));
  line << "stack high-water mark: " << static_cast<std::uint64_t>(stack_used) << " of "
       << static_cast<std::uint64_t>(stack_size) << " bytes";
  line.print();

  const bool within = c.structure_ok && c.rows == sizeof(kExpected) / sizeof(kExpected[0]) &&
                      c.wire_max <= kTolWireLsb && c.command_max <= kTolCommand &&
                      c.norm_rel_max <= kTolNormRelative && c.eta_max <= kTolEta;
  if (!res.ok || !within) {
    line << "FAIL: the M7 rows differ from the host's beyond the tolerances (or the run failed)";
    line.print();
    return 1;
  }
  if (insn_per_kilotick == 0U || node_max > kInstructionBudget) {
    line << "FAIL: instruction budget";
    line.print();
    return 2;
  }
  if (stack_used >= stack_size) {
    line << "FAIL: stack overflow";
    line.print();
    return 3;
  }
  line << (c.identical == c.doubles ? "PASS: bit-identical to the host"
                                    : "PASS: within tolerance of the host");
  line.print();
  return 0;
}
