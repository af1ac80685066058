// BlueRov2HeavyLayoutTest.cpp — the default BlueROV2 Heavy thruster layout reproduces the geometry and the
// effectiveness-matrix moment rows of docs/bluerov2-heavy.md §2.5 and the T200 full-command thrust.
#include "sim_host/plant/BlueRov2HeavyLayout.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::sim {
namespace {

TEST(BlueRov2HeavyLayout, GeometryMatchesReferenceMomentRows) {
  const core::ThrusterLayout layout = blueRov2HeavyLayout();
  ASSERT_EQ(layout.count, 8);
  EXPECT_TRUE(core::layoutValid(layout));
  const core::EffectivenessMatrix b = core::buildEffectiveness(layout);
  // docs/bluerov2-heavy.md §2.5: (K, M, N) rows per thruster, rounded to 4 decimals there.
  const Scalar kmn[8][3] = {{0.0601, 0.0601, -0.1888},   {-0.0601, 0.0601, 0.1888}, {0.0601, -0.0601, 0.1888},
                            {-0.0601, -0.0601, -0.1888}, {-0.218, 0.12, 0.0},       {0.218, 0.12, 0.0},
                            {-0.218, -0.12, 0.0},        {0.218, -0.12, 0.0}};
  const Scalar h = 1.0 / std::sqrt(2.0);
  const Scalar xyz[8][3] = {{h, -h, 0.0},     {h, h, 0.0},      {-h, -h, 0.0},    {-h, h, 0.0},
                            {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}};
  for (int i = 0; i < 8; ++i) {
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(b(r, i), xyz[i][r], 1e-15) << "thruster " << i + 1 << " row " << r;
      EXPECT_NEAR(b(3 + r, i), kmn[i][r], 5e-5) << "thruster " << i + 1 << " row " << 3 + r;
    }
  }
  EXPECT_EQ(core::effectivenessRank(b, core::firstThrustersMask(8)), 6);  // fully actuated
}

TEST(BlueRov2HeavyLayout, T200CurveGivesFullThrustAtFullCommand) {
  const core::ThrusterLayout layout = blueRov2HeavyLayout();
  for (int i = 0; i < layout.count; ++i) {
    const core::ThrusterParams& t = layout.thrusters[static_cast<std::size_t>(i)];
    EXPECT_EQ(t.curve, core::ThrustCurveKind::kT200);
    EXPECT_NEAR(core::commandToThrust(t, 1.0), 30.4, 1e-12);
    EXPECT_NEAR(core::commandToThrust(t, -1.0), -30.4, 1e-12);
    EXPECT_EQ(core::commandToThrust(t, 0.0), 0.0);
  }
}

}  // namespace
}  // namespace auv::sim
