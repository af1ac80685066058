// NoHeapTest.cpp — "no heap after init" (docs/architecture.md §5), proven: every global allocation path
// (operator new in all forms, and malloc/calloc/realloc outside sanitizer builds) is counted while 10,000
// control-core steps (NN law; computed-torque law with a test model) run with Eigen's own
// EIGEN_RUNTIME_NO_MALLOC switch set to "forbidden". The test
// first proves the counter itself sees an allocation, so it cannot pass vacuously.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "../support/CountingAllocator.hpp"
#include "TestLayouts.hpp"
#include "core/ControlCore.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};  // operator new (tests/support/CountingAllocator.hpp) + malloc family

long g_new_at_start = 0;  // auv::test::allocationCount() when the window opened

/// Allocations seen so far: those already totalled plus the operator new calls of an open window.
long windowCount() {
  const long open = g_counting.load() ? auv::test::allocationCount() - g_new_at_start : 0;
  return g_allocations.load() + open;
}
}  // namespace

#if !AUV_TEST_SANITIZED
namespace {
void noteAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

// glibc: the C allocator is interposable; __libc_* are its real entry points (CountingAllocator.hpp's
// operator new calls __libc_malloc directly, so an operator new is not counted twice). Sanitizers own malloc.
extern "C" {
void* __libc_calloc(std::size_t, std::size_t);  // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void*, std::size_t);       // NOLINT(bugprone-reserved-identifier)
void* malloc(std::size_t n) {                   // NOLINT
  noteAllocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {  // NOLINT
  noteAllocation();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {  // NOLINT
  noteAllocation();
  return __libc_realloc(p, n);
}
}
constexpr bool kMallocCounted = true;
#else
constexpr bool kMallocCounted = false;
#endif

namespace auv::core {
namespace {

/// Counts every allocation while it lives; g_allocations holds the total when it closes.
struct CountingWindow {
  CountingWindow() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_new_at_start = auv::test::allocationCount();
    g_counting = true;
  }
  ~CountingWindow() {
    g_counting = false;
    g_allocations += auv::test::allocationCount() - g_new_at_start;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  CountingWindow(const CountingWindow&) = delete;
  CountingWindow& operator=(const CountingWindow&) = delete;
};

TEST(NoHeapTest, CounterSeesAnAllocation) {
  long seen = 0;
  {
    const CountingWindow window;
    int* volatile p = new int(7);
    delete p;
    if (kMallocCounted) {
      void* volatile q = std::malloc(16);  // NOLINT(cppcoreguidelines-no-malloc)
      std::free(q);                        // NOLINT(cppcoreguidelines-no-malloc)
    }
    seen = windowCount();
  }
  EXPECT_EQ(seen, kMallocCounted ? 2 : 1);
}

/// A model for the computed-torque law: constant M [kg, kg m²], linear damping 20 N s/m.
class DampedModel final : public CtModel {
 public:
  DampedModel() : m_(Matrix6::Identity() * 50.0) {}
  [[nodiscard]] const Matrix6& massMatrix() const override { return m_; }
  [[nodiscard]] Vector6 unforcedAcceleration(const Vector6& /*eta*/, const Vector6& nu) const override {
    return -0.4 * nu;  // −D ν / m [m/s², rad/s²]
  }

 private:
  Matrix6 m_;
};

TEST(NoHeapTest, TenThousandCoreStepsAllocateNothing) {
  CoreParams params{};
  params.reference.mode = ReferenceMode::kSquareWave;
  params.reference.square.amplitude << 1.0, 0.5, 0.3, 0.05, 0.05, 0.2;
  params.reference.square.period_s << 8.0, 10.0, 6.0, 5.0, 7.0, 9.0;
  params.reference.filter.bandwidth_rad_s = Vector6::Constant(2.0);
  params.controller.kv = Vector6::Constant(30.0);
  params.thrusters = test::eightThrusterLayout(40.0, 32.0, 2000.0);
  params.controller.init_v_range = 0.1;
  ControlCore core;
  ASSERT_TRUE(core.init(params, Vector6::Zero()));  // init may allocate (it does not, but it is allowed to)

  Measurement m;
  Scalar checksum = 0.0;
  std::uint32_t fault_ticks = 0U;
  {
    const CountingWindow window;
    for (std::uint64_t tick = 0; tick < 10000U; ++tick) {
      const Scalar t = static_cast<Scalar>(tick) * 1e-3;
      m.eta << 0.2 * std::sin(t), 0.1 * std::cos(t), 0.05 * t, 0.01, -0.02, 3.1 * std::sin(0.5 * t);
      m.nu << 0.1, 0.0, 0.01, 0.0, 0.001, 0.05;
      if (tick == 3000U) {
        core.setThrusterEnabled(2, false);  // run-time thruster failure: rebuilds the allocation
      }
      if (tick == 6000U) {
        core.setThrusterEnabled(2, true);
      }
      if (tick == 7000U) {
        m.eta[kYaw] = std::nan("");  // fault path: zero output
      }
      const CoreOutput& out = core.step(m, tick);
      checksum += out.allocation.command.sum();
      fault_ticks += out.safe_state ? 1U : 0U;
    }
  }
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_EQ(fault_ticks, 1U);  // the NaN tick, and only it, forced the safe state
}

// The same with the computed-torque law (two 6×6 LU solves per step).
TEST(NoHeapTest, ComputedTorqueCoreStepsAllocateNothing) {
  CoreParams params{};
  params.controller.mode = ControllerMode::kComputedTorque;
  params.reference.mode = ReferenceMode::kSquareWave;
  params.reference.square.amplitude << 1.0, 0.5, 0.3, 0.05, 0.05, 0.2;
  params.reference.square.period_s << 8.0, 10.0, 6.0, 5.0, 7.0, 9.0;
  params.thrusters = test::eightThrusterLayout(40.0, 32.0, 2000.0);
  const DampedModel model;
  ControlCore core;
  ASSERT_TRUE(core.init(params, Vector6::Zero(), &model));
  Measurement m;
  Scalar checksum = 0.0;
  {
    const CountingWindow window;
    for (std::uint64_t tick = 0; tick < 10000U; ++tick) {
      const Scalar t = static_cast<Scalar>(tick) * 1e-3;
      m.eta << 0.2 * std::sin(t), 0.1 * std::cos(t), 0.05 * t, 0.01, -0.02, 3.1 * std::sin(0.5 * t);
      m.nu << 0.1, 0.0, 0.01, 0.0, 0.001, 0.05;
      checksum += core.step(m, tick).allocation.command.sum();
    }
  }
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace auv::core
