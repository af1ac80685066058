// NavPlausibility.cpp — see NavPlausibility.hpp for the rules and what a rejection does.
#include "app/NavPlausibility.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "core/Kinematics.hpp"
#include "protocol/RxCounters.hpp"

namespace auv::app {

namespace {

constexpr double kNsPerS = 1e9;

/// Bit for bit equal (a frozen solution repeats its bytes; == would also call −0 and +0 equal). O(6).
bool bitEqual(const core::Vector6& a, const core::Vector6& b) {
  for (int i = 0; i < 6; ++i) {
    if (std::bit_cast<std::uint64_t>(a(i)) != std::bit_cast<std::uint64_t>(b(i))) {
      return false;
    }
  }
  return true;
}

/// Largest |wrapped Δφ|, |wrapped Δθ|, |wrapped Δψ| [rad]: (−π, π] per component, so a yaw that goes round
/// from +3.14 to −3.14 is a step of about 0.003 rad. NaN propagates (std::fmax would drop it).
double attitudeStep(const core::Vector6& eta, const core::Vector6& ref) {
  double worst = 0.0;
  for (int i = 3; i < 6; ++i) {
    const double d = std::fabs(core::wrapAngle(eta(i) - ref(i)));
    worst = (d > worst || std::isnan(d)) ? d : worst;
  }
  return worst;
}

}  // namespace

bool NavGateConfig::enabled() const {
  return max_position_step_m != kUnbounded || max_attitude_step_rad != kUnbounded ||
         max_velocity_step_m_s != kUnbounded || max_position_residual_m != kUnbounded || frozen_samples != 0U;
}

bool NavGateConfig::valid() const {
  // Written so that a NaN bound fails its comparison and is therefore invalid.
  return max_position_step_m > 0.0 && max_attitude_step_rad > 0.0 && max_velocity_step_m_s > 0.0 &&
         max_position_residual_m > 0.0 && frozen_samples != 1U;
}

std::uint32_t NavGateCounters::rejected() const {
  // Each counter saturates at 2³²−1, so the sum is taken in 64 bits and saturated once.
  const std::uint64_t sum = static_cast<std::uint64_t>(position_jump) + attitude_jump + velocity_jump +
                            inconsistent + frozen + config;
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(sum, 0xFFFF'FFFFU));
}

NavPlausibility::NavPlausibility(const NavGateConfig& config, std::uint64_t period_ns, std::uint64_t stale_ns)
    : config_(config),
      valid_(config.valid() && period_ns > 0U),
      enabled_(config.enabled()),
      period_s_(static_cast<double>(period_ns) / kNsPerS),
      // The reference is at most stale_ns old when it is compared (the node re-seeds on stale), so at most
      // stale/period + 1 samples lie between it and the sample judged; a larger tick difference (a sender
      // that restarted its count) is clamped to it instead of widening the bounds without limit.
      max_gap_(period_ns > 0U ? static_cast<std::uint32_t>(
                                    std::min<std::uint64_t>(stale_ns / period_ns + 1U, 0xFFFF'FFFFU))
                              : 1U) {}

NavVerdict NavPlausibility::check(const core::Vector6& eta, const core::Vector6& nu, std::uint32_t tick) {
  if (!valid_) {
    protocol::saturatingIncrement(counters_.config);
    return NavVerdict::kRejectedConfig;
  }
  // The frozen detector, on every received sample: a resend of the same tick is not a new sample.
  const bool identical = have_prev_ && bitEqual(eta, prev_eta_) && bitEqual(nu, prev_nu_);
  const bool resend = have_prev_ && tick == prev_tick_ && identical;
  if (!resend) {
    identical_run_ = identical ? identical_run_ + (identical_run_ < 0xFFFF'FFFFU ? 1U : 0U) : 1U;
  }
  have_prev_ = true;
  prev_eta_ = eta;
  prev_nu_ = nu;
  prev_tick_ = tick;
  worst_.identical_run = std::max(worst_.identical_run, identical_run_);
  if (config_.frozen_samples != 0U && identical_run_ >= config_.frozen_samples) {
    protocol::saturatingIncrement(counters_.frozen);
    return NavVerdict::kFrozen;
  }

  // Seed: nothing to compare with (first sample, or navigation went stale: reseed()).
  if (!have_ref_) {
    have_ref_ = true;
    ref_eta_ = eta;
    ref_nu_ = nu;
    ref_tick_ = tick;
    protocol::saturatingIncrement(counters_.seeded);
    return NavVerdict::kSeeded;
  }

  // n samples since the reference (unsigned difference: NavState.Tick wraps at 2³²); 0 is a resend of the
  // reference's tick, compared as one sample.
  const std::uint32_t gap = static_cast<std::uint32_t>(tick - ref_tick_);
  const std::uint32_t clamped = std::min(gap, max_gap_);
  const double n = static_cast<double>(std::max<std::uint32_t>(clamped, 1U));
  const double dt_s = static_cast<double>(clamped) * period_s_;

  const core::Vector3 dp = eta.head<3>() - ref_eta_.head<3>();
  const double position_step = dp.norm();
  const double attitude_step = attitudeStep(eta, ref_eta_);
  const double velocity_step = (nu.head<3>() - ref_nu_.head<3>()).norm();
  // J(η)'s rotation block carries the body velocity into NED; the mean of both ends is the trapezoidal
  // estimate of the displacement over Δt.
  const core::Vector3 v_ned = core::rotationZyx(eta(3), eta(4), eta(5)) * nu.head<3>();
  const core::Vector3 v_ned_ref =
      core::rotationZyx(ref_eta_(3), ref_eta_(4), ref_eta_(5)) * ref_nu_.head<3>();
  const double residual = (dp - 0.5 * (v_ned + v_ned_ref) * dt_s).norm();

  // Each test is written as !(value ≤ bound) so that a NaN value is rejected.
  NavVerdict verdict = NavVerdict::kAccepted;
  if (!(position_step <= n * config_.max_position_step_m)) {
    verdict = NavVerdict::kPositionJump;
    protocol::saturatingIncrement(counters_.position_jump);
  } else if (!(attitude_step <= n * config_.max_attitude_step_rad)) {
    verdict = NavVerdict::kAttitudeJump;
    protocol::saturatingIncrement(counters_.attitude_jump);
  } else if (!(velocity_step <= n * config_.max_velocity_step_m_s)) {
    verdict = NavVerdict::kVelocityJump;
    protocol::saturatingIncrement(counters_.velocity_jump);
  } else if (!(residual <= n * config_.max_position_residual_m)) {
    verdict = NavVerdict::kInconsistent;
    protocol::saturatingIncrement(counters_.inconsistent);
  }
  if (verdict != NavVerdict::kAccepted) {
    return verdict;  // the reference stays: the law never sees this sample
  }
  worst_.position_step_m = std::max(worst_.position_step_m, position_step / n);
  worst_.attitude_step_rad = std::max(worst_.attitude_step_rad, attitude_step / n);
  worst_.velocity_step_m_s = std::max(worst_.velocity_step_m_s, velocity_step / n);
  worst_.position_residual_m = std::max(worst_.position_residual_m, residual / n);
  ref_eta_ = eta;
  ref_nu_ = nu;
  ref_tick_ = tick;
  protocol::saturatingIncrement(counters_.accepted);
  return NavVerdict::kAccepted;
}

}  // namespace auv::app
