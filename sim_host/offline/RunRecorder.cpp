// RunRecorder.cpp — see RunRecorder.hpp.
#include "sim_host/offline/RunRecorder.hpp"

#include <algorithm>
#include <cmath>

#include "core/Kinematics.hpp"
#include "core/allocation/ThrustCurve.hpp"

namespace auv::sim {

namespace {
constexpr std::array<const char*, 6> kDof{"x", "y", "z", "phi", "theta", "psi"};
constexpr std::array<const char*, 6> kNu{"u", "v", "w", "p", "q", "r"};
}  // namespace

RunRecorder::RunRecorder(const std::string& csv_path, const core::ThrusterLayout& thrusters, double dt_s,
                         double transient_s, double duration_s, double csv_period_s)
    : csv_path_(csv_path),
      n_(std::clamp(thrusters.count, 0, core::kMaxThrusters)),
      dt_s_(dt_s),
      transient_s_(transient_s),
      split_s_(0.5 * (transient_s + duration_s)),
      csv_every_(std::max<std::uint64_t>(1U, static_cast<std::uint64_t>(std::llround(csv_period_s / dt_s)))) {
  for (int i = 0; i < n_; ++i) {
    const core::ThrusterParams& t = thrusters.thrusters[static_cast<std::size_t>(i)];
    min_n_(i) = core::minThrust(t);
    max_n_(i) = core::maxThrust(t);
    step_n_(i) = t.rate_limit_n_per_s * dt_s;
  }
  if (!csv_path_.empty()) {
    file_ = std::fopen(csv_path_.c_str(), "w");
    if (file_ != nullptr) {
      writeHeader();
    }
  }
}

RunRecorder::~RunRecorder() {
  if (file_ != nullptr) {
    static_cast<void>(std::fclose(file_));
  }
}

void RunRecorder::writeHeader() {
  std::string h = "tick,t_s";
  for (const char* d : kDof) {
    h += std::string(",eta_d_") + d;
  }
  for (const char* d : kDof) {
    h += std::string(",eta_") + d;
  }
  for (const char* d : kNu) {
    h += std::string(",nu_") + d;
  }
  for (const char* d : kDof) {
    h += std::string(",e_") + d;
  }
  for (int i = 0; i < 6; ++i) {
    h += ",tau_" + std::to_string(i);
  }
  for (int i = 0; i < 6; ++i) {
    h += ",tau_ach_" + std::to_string(i);
  }
  for (int i = 0; i < n_; ++i) {
    h += ",thrust_" + std::to_string(i);
  }
  for (int i = 0; i < n_; ++i) {
    h += ",cmd_" + std::to_string(i);
  }
  h += ",w_norm,v_norm,saturated,faults\n";
  static_cast<void>(std::fputs(h.c_str(), file_));
}

void RunRecorder::writeRow(std::uint64_t tick, const core::CoreOutput& ctrl, const core::Vector6& eta,
                           const core::Vector6& nu, const core::Vector6& err,
                           const core::ThrusterVector& thrust_n) {
  line_.clear();
  line_.put(tick);
  line_.put(static_cast<double>(tick) * dt_s_);
  for (int i = 0; i < 6; ++i) {
    line_.put(ctrl.reference.eta_d[i]);
  }
  for (int i = 0; i < 6; ++i) {
    line_.put(eta[i]);
  }
  for (int i = 0; i < 6; ++i) {
    line_.put(nu[i]);
  }
  for (int i = 0; i < 6; ++i) {
    line_.put(err[i]);
  }
  for (int i = 0; i < 6; ++i) {
    line_.put(ctrl.control.tau_body[i]);
  }
  for (int i = 0; i < 6; ++i) {
    line_.put(ctrl.allocation.achieved[i]);
  }
  for (int i = 0; i < n_; ++i) {
    line_.put(thrust_n[i]);
  }
  for (int i = 0; i < n_; ++i) {
    line_.put(ctrl.allocation.command[i]);
  }
  line_.put(ctrl.control.w_norm);
  line_.put(ctrl.control.v_norm);
  line_.put(static_cast<std::uint64_t>(ctrl.allocation.saturated ? 1U : 0U));
  line_.put(static_cast<std::uint64_t>(ctrl.faults));
  static_cast<void>(line_.writeTo(file_));
}

void RunRecorder::add(std::uint64_t tick, const core::CoreOutput& ctrl, const core::Vector6& eta,
                      const core::Vector6& nu, const core::ThrusterVector& thrust_n,
                      const core::Vector6& eta_nav) {
  const core::Vector6 err = core::trackingError(ctrl.reference.eta_d, eta);
  if (file_ != nullptr && tick % csv_every_ == 0U) {
    writeRow(tick, ctrl, eta, nu, err, thrust_n);
  }
  m_.fault_ticks += ctrl.safe_state ? 1U : 0U;
  const core::ThrusterVector& f = ctrl.allocation.thrust_n;
  const double t = static_cast<double>(tick) * dt_s_;
  if (t < transient_s_) {
    prev_n_ = f;
    return;
  }
  bool at_thrust = false;
  bool at_rate = false;
  for (int i = 0; i < n_; ++i) {
    const double tol = 1e-6 * (max_n_(i) - min_n_(i));
    at_thrust = at_thrust || f(i) >= max_n_(i) - tol || f(i) <= min_n_(i) + tol;
    const double df = f(i) - prev_n_(i);
    at_rate = at_rate || (step_n_(i) > 0.0 && std::abs(df) >= step_n_(i) * (1.0 - 1e-6));
    thrust_rate_sum_sq_ += (df / dt_s_) * (df / dt_s_);
  }
  prev_n_ = f;
  at_thrust_limit_ += at_thrust ? 1U : 0U;
  at_rate_limit_ += at_rate ? 1U : 0U;
  ++m_.samples;
  const bool first_half = t < split_s_;
  (first_half ? first_ : second_) += 1U;
  const core::Vector6 err_nav = core::trackingError(ctrl.reference.eta_d, eta_nav);
  if (window_s_ > 0.0) {
    addToWindow(t, ctrl, err, err_nav, at_thrust, at_rate);
  }
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double n2 = err_nav[i] * err_nav[i];
    nav_sq_[k] += n2;
    (first_half ? nav_sq_first_ : nav_sq_second_)[k] += n2;
    const double e2 = err[i] * err[i];
    sum_sq_[k] += e2;
    (first_half ? sum_sq_first_ : sum_sq_second_)[k] += e2;
    m_.max_abs[k] = std::max(m_.max_abs[k], std::abs(err[i]));
    m_.max_abs_tau = std::max(m_.max_abs_tau, std::abs(ctrl.control.tau_body[i]));
  }
  effort_sum_sq_ += thrust_n.head(n_).squaredNorm();
  saturated_ += ctrl.allocation.saturated ? 1U : 0U;
  const double z = std::hypot(ctrl.control.w_norm, ctrl.control.v_norm);
  double& zmax = first_half ? m_.z_norm_max_first : m_.z_norm_max_second;
  zmax = std::max(zmax, z);
  m_.w_norm_end = ctrl.control.w_norm;
  m_.v_norm_end = ctrl.control.v_norm;
}

void RunRecorder::addToWindow(double t, const core::CoreOutput& ctrl, const core::Vector6& err,
                              const core::Vector6& err_nav, bool at_thrust, bool at_rate) {
  if (win_.samples == 0U) {
    win_.t_start_s = m_.windows.empty() ? transient_s_ : m_.windows.back().t_start_s + window_s_;
  } else if (t >= win_.t_start_s + window_s_) {
    closeWindow();
    win_.t_start_s = m_.windows.back().t_start_s + window_s_;
  }
  ++win_.samples;
  win_.t_end_s = t;
  win_thrust_ += at_thrust ? 1U : 0U;
  win_rate_ += at_rate ? 1U : 0U;
  bool finite = std::isfinite(ctrl.control.w_norm) && std::isfinite(ctrl.control.v_norm);
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    win_.rms[k] += err[i] * err[i];  // sums until closeWindow
    win_.rms_nav[k] += err_nav[i] * err_nav[i];
    win_.max_abs_tau = std::max(win_.max_abs_tau, std::abs(ctrl.control.tau_body[i]));
    finite = finite && std::isfinite(err[i]) && std::isfinite(ctrl.control.tau_body[i]);
  }
  win_.z_norm_max = std::max(win_.z_norm_max, std::hypot(ctrl.control.w_norm, ctrl.control.v_norm));
  win_.nonfinite += finite ? 0U : 1U;
}

void RunRecorder::setWindow(double window_s, double duration_s) {
  window_s_ = window_s > 0.0 ? window_s : 0.0;
  m_.windows.clear();
  if (window_s_ > 0.0) {
    const double span_s = std::max(duration_s - transient_s_, 0.0);
    m_.windows.reserve(static_cast<std::size_t>(std::ceil(span_s / window_s_)) + 1U);
  }
}

void RunRecorder::closeWindow() {
  WindowMetrics w = win_;
  const double n = static_cast<double>(std::max<std::uint64_t>(w.samples, 1U));
  for (std::size_t k = 0; k < 6; ++k) {
    w.rms[k] = std::sqrt(w.rms[k] / n);
    w.rms_nav[k] = std::sqrt(w.rms_nav[k] / n);
  }
  w.thrust_limit_fraction = static_cast<double>(win_thrust_) / n;
  w.rate_limit_fraction = static_cast<double>(win_rate_) / n;
  w.rss_kib = residentKib();
  m_.windows.push_back(w);
  win_ = WindowMetrics{};
  win_thrust_ = 0U;
  win_rate_ = 0U;
}

long RunRecorder::residentKib() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) {
    return 0;
  }
  long pages_total = 0;
  long pages_resident = 0;
  const int got = std::fscanf(f, "%ld %ld", &pages_total, &pages_resident);
  static_cast<void>(std::fclose(f));
  constexpr long kPageKib = 4;  // the page size of the hosts this tool runs on (x86-64, aarch64 Linux)
  return got == 2 ? pages_resident * kPageKib : 0;
}

RunMetrics RunRecorder::finish() {
  if (window_s_ > 0.0 && win_.samples > 0U) {
    closeWindow();
  }
  if (file_ != nullptr) {
    static_cast<void>(std::fclose(file_));
    file_ = nullptr;
  }
  const auto mean = [](double s, std::uint64_t n) { return n == 0U ? 0.0 : s / static_cast<double>(n); };
  for (std::size_t k = 0; k < 6; ++k) {
    m_.rms[k] = std::sqrt(mean(sum_sq_[k], m_.samples));
    m_.rms_first[k] = std::sqrt(mean(sum_sq_first_[k], first_));
    m_.rms_second[k] = std::sqrt(mean(sum_sq_second_[k], second_));
    m_.rms_nav[k] = std::sqrt(mean(nav_sq_[k], m_.samples));
    m_.rms_nav_first[k] = std::sqrt(mean(nav_sq_first_[k], first_));
    m_.rms_nav_second[k] = std::sqrt(mean(nav_sq_second_[k], second_));
  }
  m_.effort_rms_n = std::sqrt(mean(effort_sum_sq_, m_.samples));
  m_.saturation_fraction = mean(static_cast<double>(saturated_), m_.samples);
  m_.thrust_limit_fraction = mean(static_cast<double>(at_thrust_limit_), m_.samples);
  m_.rate_limit_fraction = mean(static_cast<double>(at_rate_limit_), m_.samples);
  m_.thrust_rate_rms_n_per_s =
      std::sqrt(mean(thrust_rate_sum_sq_, m_.samples * static_cast<std::uint64_t>(std::max(n_, 1))));
  return m_;
}

}  // namespace auv::sim
