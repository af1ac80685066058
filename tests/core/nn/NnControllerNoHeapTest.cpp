// NnControllerNoHeapTest.cpp — "no heap" for the NN controller, checked rather than claimed: this test
// executable replaces the global operator new and counts calls while init/step/reset/setWeights run; the
// weight and work types are proven fixed-size at compile time (Eigen allocates only for Dynamic sizes).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <new>

#include "core/nn/NnController.hpp"

namespace {
bool g_counting = false;
std::size_t g_allocations = 0;

void* countedAlloc(std::size_t size) {
  if (g_counting) {
    ++g_allocations;
  }
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

void* operator new(std::size_t size) {
  return countedAlloc(size);
}
void* operator new[](std::size_t size) {
  return countedAlloc(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace auv::core {
namespace {

template <typename M>
constexpr bool kFixed = M::RowsAtCompileTime != Eigen::Dynamic&& M::ColsAtCompileTime != Eigen::Dynamic;
static_assert(kFixed<NnWMatrix> && kFixed<NnVMatrix> && kFixed<NnInputBarVector> &&
              kFixed<NnHiddenBarVector> && kFixed<NnInputVector> && kFixed<NnHiddenVector> &&
              kFixed<Vector6>);

TEST(NnControllerNoHeapTest, CounterSeesAnAllocation) {
  g_allocations = 0;
  g_counting = true;
  int* volatile p = new int(3);
  g_counting = false;
  delete p;
  EXPECT_EQ(g_allocations, 1U);
}

TEST(NnControllerNoHeapTest, InitStepResetAndSetWeightsNeverAllocate) {
  static NnController c;  // ~36 KB: static, as in the firmware
  NnControllerParams p;
  p.init_w_range = 0.1;
  p.weight_norm_limit = 5.0;  // exercise the projection path too
  ReferenceSample ref;
  ref.eta_d << 3.0, -2.0, 1.0, 0.1, -0.1, 3.0;
  ref.eta_d_dot << 0.5, 0.1, 0.0, 0.01, 0.0, -0.02;
  Measurement meas;
  meas.nu << 0.4, 0.0, 0.1, 0.0, 0.01, 0.0;

  g_allocations = 0;
  g_counting = true;
  c.init(p);
  std::uint32_t seen = 0U;
  for (int n = 0; n < 100; ++n) {
    meas.eta[kYaw] = 0.01 * n;
    seen |= c.step(ref, meas).faults;
  }
  const NnWMatrix w = c.w();
  const NnVMatrix v = c.v();
  c.setWeights(w, v);
  c.reset();
  NnControllerParams pd = p;
  pd.mode = ControllerMode::kPd;
  c.init(pd);
  seen |= c.step(ref, meas).faults;
  g_counting = false;

  EXPECT_EQ(g_allocations, 0U);
  EXPECT_NE(seen & kFaultWeightNorm, 0U) << "projection path was exercised";
}

}  // namespace
}  // namespace auv::core
