// PlantCsv.cpp — see PlantCsv.hpp.
#include "sim_host/offline/PlantCsv.hpp"

#include <algorithm>
#include <array>

namespace auv::sim {

namespace {
constexpr std::array<const char*, 6> kDof{"x", "y", "z", "phi", "theta", "psi"};
constexpr std::array<const char*, 6> kNu{"u", "v", "w", "p", "q", "r"};
}  // namespace

PlantCsv::PlantCsv(const std::string& path, int thruster_count, double dt_s, std::uint32_t every)
    : path_(path),
      n_(std::clamp(thruster_count, 0, core::kMaxThrusters)),
      dt_s_(dt_s),
      every_(std::max<std::uint64_t>(1U, every)) {
  if (path_.empty()) {
    return;
  }
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) {
    failed_ = true;
    return;
  }
  std::string h = "tick,t_s";
  for (const char* d : kDof) {
    h += std::string(",eta_") + d;
  }
  for (const char* d : kNu) {
    h += std::string(",nu_") + d;
  }
  for (int i = 0; i < n_; ++i) {
    h += ",thrust_" + std::to_string(i);
  }
  for (int i = 0; i < n_; ++i) {
    h += ",cmd_" + std::to_string(i);
  }
  h += '\n';
  if (std::fputs(h.c_str(), file_) < 0) {
    failed_ = true;
  }
}

PlantCsv::~PlantCsv() {
  static_cast<void>(close());
}

void PlantCsv::add(std::uint64_t tick, const core::Vector6& eta, const core::Vector6& nu,
                   const core::ThrusterVector& thrust_n, const core::ThrusterVector& command) {
  if (file_ == nullptr || tick % every_ != 0U) {
    return;
  }
  line_.clear();
  line_.put(tick);
  line_.put(static_cast<double>(tick + 1U) * dt_s_);
  for (int i = 0; i < 6; ++i) {
    line_.put(eta[i]);
  }
  for (int i = 0; i < 6; ++i) {
    line_.put(nu[i]);
  }
  for (int i = 0; i < n_; ++i) {
    line_.put(thrust_n[i]);
  }
  for (int i = 0; i < n_; ++i) {
    line_.put(command[i]);
  }
  if (!line_.writeTo(file_)) {
    failed_ = true;
  }
  ++rows_;
}

bool PlantCsv::close() {
  if (file_ != nullptr) {
    if (std::fclose(file_) != 0) {
      failed_ = true;
    }
    file_ = nullptr;
  }
  return ok();
}

}  // namespace auv::sim
