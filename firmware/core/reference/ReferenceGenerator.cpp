// ReferenceGenerator.cpp — mode selection of the filter input and the per-DOF filter bank.
#include "core/reference/ReferenceGenerator.hpp"

#include <cstddef>

namespace auv::core {

void ReferenceGenerator::init(const ReferenceParams& params, const Vector6& initial_eta) {
  params_ = params;
  params_.dt_s = ThirdOrderFilter::clampStep(params.dt_s);
  initial_eta_ = initial_eta;
  square_.init(params.square);
  params_.square = square_.params();
  waypoints_.init(params.waypoints);
  params_.waypoints.count = waypoints_.count();
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    const int dof = static_cast<int>(i);
    filters_[i].init(params.filter.bandwidth_rad_s(dof), params_.dt_s, initial_eta(dof));
    params_.filter.bandwidth_rad_s(dof) = filters_[i].bandwidthRadS();
  }
  tick_ = 0;
}

Vector6 ReferenceGenerator::input() const {
  const Scalar t_s = timeS();
  switch (params_.mode) {
    case ReferenceMode::kSquareWave:
      return square_.level(t_s);
    case ReferenceMode::kWaypoints:
      return waypoints_.targetAt(t_s, initial_eta_);
    case ReferenceMode::kHold:
      break;
  }
  return params_.hold_eta;  // kHold, and any out-of-range mode value
}

ReferenceSample ReferenceGenerator::peek() const {
  ReferenceSample sample;
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    const int dof = static_cast<int>(i);
    sample.eta_d(dof) = filters_[i].value();
    sample.eta_d_dot(dof) = filters_[i].rate();
    sample.eta_d_ddot(dof) = filters_[i].acceleration();
  }
  return sample;
}

ReferenceSample ReferenceGenerator::step() {
  ReferenceSample sample = peek();  // not const: returned by move
  const Vector6 u = input();
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    filters_[i].step(u(static_cast<int>(i)));
  }
  ++tick_;
  return sample;
}

void ReferenceGenerator::holdAt(const Vector6& eta) {
  params_.mode = ReferenceMode::kHold;
  params_.hold_eta = eta;
}

}  // namespace auv::core
