// TelemetryCsv.cpp — see TelemetryCsv.hpp.
#include "telemetry/TelemetryCsv.hpp"

#include <algorithm>
#include <array>
#include <charconv>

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
  for (const char* d : kDof) h += std::string(",eta_m_") + d;
  for (const char* d : kNu) h += std::string(",nu_m_") + d;
  for (const char* d : kDof) h += std::string(",eta_d_") + d;
  for (int i = 0; i < 6; ++i) h += ",tau_" + std::to_string(i);
  for (int i = 0; i < 6; ++i) h += ",tau_ach_" + std::to_string(i);
  for (int i = 0; i < n_; ++i) h += ",cmd_" + std::to_string(i);
  h += ",w_norm,v_norm,saturated\n";
  write_error_ = std::fputs(h.c_str(), file_) < 0;
}

TelemetryCsv::~TelemetryCsv() { static_cast<void>(close()); }

void TelemetryCsv::put(double v) {
  line_[len_++] = ',';
  const std::to_chars_result r = std::to_chars(line_ + len_, line_ + sizeof(line_) - 2, v);
  len_ = static_cast<std::size_t>(r.ptr - line_);
}

void TelemetryCsv::put(std::uint64_t v) {
  if (len_ != 0U) {
    line_[len_++] = ',';
  }
  const std::to_chars_result r = std::to_chars(line_ + len_, line_ + sizeof(line_) - 2, v);
  len_ = static_cast<std::size_t>(r.ptr - line_);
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
  len_ = 0U;
  put(r.tick);
  put(static_cast<double>(r.tick) * dt_s_);
  put(static_cast<std::uint64_t>(r.state));
  put(static_cast<std::uint64_t>(r.readiness));
  put(static_cast<std::uint64_t>(r.status_flags));
  for (double v : r.eta_m) put(v);
  for (double v : r.nu_m) put(v);
  for (double v : r.eta_d) put(v);
  for (double v : r.tau) put(v);
  for (double v : r.tau_ach) put(v);
  for (int i = 0; i < n_; ++i) put(r.cmd[static_cast<std::size_t>(i)]);
  put(r.w_norm);
  put(r.v_norm);
  put(static_cast<std::uint64_t>(r.saturated));
  line_[len_++] = '\n';
  if (std::fwrite(line_, 1U, len_, file_) != len_) {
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
