// NnControllerNoHeapTest.cpp — "no heap" for the NN controller, checked rather than claimed: this test
// executable replaces the global operator new and counts calls while init/step/reset/setWeights run; the
// weight and work types are proven fixed-size at compile time (Eigen allocates only for Dynamic sizes).
#include <gtest/gtest.h>

#include <cstddef>

#include "../../support/CountingAllocator.hpp"
#include "core/nn/NnController.hpp"

namespace {
long g_start = 0;               // auv::test::allocationCount() when counting started
std::size_t g_allocations = 0;  // operator new calls between startCounting() and stopCounting()

void startCounting() {
  g_allocations = 0;
  g_start = auv::test::allocationCount();
}
void stopCounting() {
  g_allocations = static_cast<std::size_t>(auv::test::allocationCount() - g_start);
}
}  // namespace

namespace auv::core {
namespace {

template <typename M>
constexpr bool kFixed = M::RowsAtCompileTime != Eigen::Dynamic&& M::ColsAtCompileTime != Eigen::Dynamic;
static_assert(kFixed<NnWMatrix> && kFixed<NnVMatrix> && kFixed<NnInputBarVector> &&
              kFixed<NnHiddenBarVector> && kFixed<NnInputVector> && kFixed<NnHiddenVector> &&
              kFixed<Vector6>);

TEST(NnControllerNoHeapTest, CounterSeesAnAllocation) {
  startCounting();
  int* volatile p = new int(3);
  stopCounting();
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

  startCounting();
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
  stopCounting();

  EXPECT_EQ(g_allocations, 0U);
  EXPECT_NE(seen & kFaultWeightNorm, 0U) << "projection path was exercised";
}

}  // namespace
}  // namespace auv::core
