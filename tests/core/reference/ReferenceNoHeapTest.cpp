// ReferenceNoHeapTest.cpp — the reference generator never touches the heap after init: the global
// operator new/delete of this test executable count calls, and init/step/holdAt/input/peek must add none.
#include <gtest/gtest.h>

#include <cmath>

#include "../../support/CountingAllocator.hpp"
#include "core/reference/ReferenceGenerator.hpp"

namespace auv::core {
namespace {

TEST(ReferenceNoHeapTest, InitStepAndHoldAtDoNotAllocate) {
  for (const ReferenceMode mode :
       {ReferenceMode::kSquareWave, ReferenceMode::kWaypoints, ReferenceMode::kHold}) {
    ReferenceParams p = paperSquareWaveDefaults();
    p.mode = mode;
    p.waypoints.count = 2;
    p.waypoints.loop = true;
    p.waypoints.points[0] = {Vector6::Ones(), 1.0};
    p.waypoints.points[1] = {-Vector6::Ones(), 2.0};
    ReferenceGenerator gen;
    const long before = auv::test::allocationCount();
    gen.init(p, Vector6::Zero());
    Scalar sink = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const ReferenceSample s = gen.step();
      sink +=
          s.eta_d.sum() + s.eta_d_dot.sum() + s.eta_d_ddot.sum() + gen.input().sum() + gen.peek().eta_d.sum();
      if (k == 10000) {
        gen.holdAt(Vector6::Constant(0.5));
      }
    }
    EXPECT_EQ(auv::test::allocationCount() - before, 0);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(ReferenceNoHeapTest, TheCounterSeesAnAllocation) {
  // Guard against a counter that silently counts nothing.
  const long before = auv::test::allocationCount();
  int* volatile p = new int(3);
  delete p;
  EXPECT_EQ(auv::test::allocationCount() - before, 1);
}

}  // namespace
}  // namespace auv::core
