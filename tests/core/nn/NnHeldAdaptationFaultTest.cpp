// NnHeldAdaptationFaultTest.cpp — the NN's own finiteness check on τ (docs/nn-controller.md: non-finite
// guards) while the anti-windup hold is on (NnController::setAdaptationEnabled(false), set by ControlCore
// when the thrusters fell short). With the hold there is no weight update, so the later check on the
// updated weights' norms never runs: a τ that overflows must be caught by the check on τ itself, or ±inf
// goes out with no fault flag.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/nn/NnController.hpp"

namespace auv::core {
namespace {

bool allVectorsZero(const ControllerOutput& o) {
  return o.tau_body.isZero(0.0) && o.tau_earth.isZero(0.0) && o.error.isZero(0.0) &&
         o.filtered_error.isZero(0.0) && o.nn_output.isZero(0.0);
}

TEST(NnHeldAdaptationFault, OverflowingTauWhileHeldIsAFaultWithZeroOutput) {
  NnController c;
  c.init(NnControllerParams{});
  const NnWMatrix huge = NnWMatrix::Constant(1e307);  // f̂ = Ŵᵀσ̄ sums 61 terms of ~1e307: +inf
  c.setWeights(huge, c.v());
  c.setAdaptationEnabled(false);
  const ControllerOutput out = c.step(ReferenceSample{}, Measurement{});
  EXPECT_EQ(out.faults, static_cast<std::uint32_t>(kFaultNonFiniteOutput));
  EXPECT_TRUE(out.tau_body.allFinite());
  EXPECT_TRUE(allVectorsZero(out));
  EXPECT_TRUE(c.w() == huge) << "held: the weights are not touched";
}

TEST(NnHeldAdaptationFault, OverflowingErrorWhileHeldIsAFaultWithZeroOutput) {
  NnController c;
  c.init(NnControllerParams{});
  c.setAdaptationEnabled(false);
  const NnWMatrix w_before = c.w();
  ReferenceSample ref;
  ref.eta_d[kX] = 1e308;  // [m], finite
  Measurement meas;
  meas.eta[kX] = -1e308;  // e = ηd − η overflows to +inf: inputs finite, τ not
  const ControllerOutput out = c.step(ref, meas);
  EXPECT_EQ(out.faults, static_cast<std::uint32_t>(kFaultNonFiniteOutput));
  EXPECT_TRUE(allVectorsZero(out));
  EXPECT_TRUE(c.w() == w_before);

  const ControllerOutput ok = c.step(ReferenceSample{}, Measurement{});  // back on the trajectory
  EXPECT_EQ(ok.faults, kFaultNone);
  EXPECT_TRUE(ok.tau_body.allFinite());
}

}  // namespace
}  // namespace auv::core
