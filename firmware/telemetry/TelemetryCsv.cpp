// TelemetryCsv.cpp — see TelemetryCsv.hpp.
#include "telemetry/TelemetryCsv.hpp"

#include <algorithm>
#include <array>

namespace auv::telemetry {

namespace {
constexpr std::array<const char*, 6> kDof{"x", "y", "z", "phi", "theta", "psi"};
constexpr std::array<const char*, 6> kNu{"u", "v", "w", "p", "q", "r"};
}  // namespace

TelemetryCsv::TelemetryCsv(const std::string& path, int thruster_count, double dt_s, std::uint32_t every,
                           bool lock_step)
    : n_(std::clamp(thruster_count, 0, core::kMaxThrusters)),
      dt_s_(dt_s),
      every_(std::max<std::uint32_t>(1U, every)),
      lock_step_(lock_step) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    return;
  }
  std::string h = "tick,t_s,state,readiness,status_flags";
  for (const char* d : kDof) {
    h += std::string(",eta_m_") + d;
  }
  for (const char* d : kNu) {
    h += std::string(",nu_m_") + d;
  }
  for (const char* d : kDof) {
    h += std::string(",eta_d_") + d;
  }
  for (int i = 0; i < 6; ++i) {
    h += ",tau_" + std::to_string(i);
  }
  for (int i = 0; i < 6; ++i) {
    h += ",tau_ach_" + std::to_string(i);
  }
  for (int i = 0; i < n_; ++i) {
    h += ",cmd_" + std::to_string(i);
  }
  h += ",w_norm,v_norm,saturated\n";
  write_error_ = std::fputs(h.c_str(), file_) < 0;
}

TelemetryCsv::~TelemetryCsv() {
  static_cast<void>(close());
}

bool TelemetryCsv::add(const app::NodeTelemetry& t) {
  if (file_ == nullptr || !TelemetryRecord::selects(t, every_, lock_step_)) {
    return false;
  }
  write(TelemetryRecord::fromNode(t, lock_step_));
  return true;
}

void TelemetryCsv::write(const TelemetryRecord& r) {
  if (file_ == nullptr) {
    return;
  }
  line_.clear();
  line_.put(r.tick);
  line_.put(static_cast<double>(r.tick) * dt_s_);
  line_.put(static_cast<std::uint64_t>(r.state));
  line_.put(static_cast<std::uint64_t>(r.readiness));
  line_.put(static_cast<std::uint64_t>(r.status_flags));
  for (double v : r.eta_m) {
    line_.put(v);
  }
  for (double v : r.nu_m) {
    line_.put(v);
  }
  for (double v : r.eta_d) {
    line_.put(v);
  }
  for (double v : r.tau) {
    line_.put(v);
  }
  for (double v : r.tau_ach) {
    line_.put(v);
  }
  for (int i = 0; i < n_; ++i) {
    line_.put(r.cmd[static_cast<std::size_t>(i)]);
  }
  line_.put(r.w_norm);
  line_.put(r.v_norm);
  line_.put(static_cast<std::uint64_t>(r.saturated));
  if (!line_.writeTo(file_)) {
    write_error_ = true;
  }
  ++rows_;
}

bool TelemetryCsv::close() {
  if (file_ != nullptr) {
    write_error_ = std::fclose(file_) != 0 || write_error_;
    file_ = nullptr;
  }
  return !write_error_;
}

}  // namespace auv::telemetry
