// auv_core_tail.cpp — the tail of the control-core step (docs/benchmarks.md §2): core::ControlCore::step
// (reference + NN + allocation) timed one call at a time with a steady clock over ≥ 10⁶ steps of a closed
// loop with the NPS AUV II plant (sim_host/offline/PlantModel.hpp, RK4 at 1 kHz, perfect navigation) and
// the paper firmware configuration (config/firmware/npsauv_paper.toml). Google Benchmark reports the mean
// of many calls; this reports the distribution (p50, p99, p99.9, p99.99, max), which is what a 1 kHz
// deadline sees. Only the step is timed, never the plant.
//
// Four phases of equal length, so the allocator's saturated and degraded paths run as well as the free one:
//   nominal        the paper's square-wave reference, all 8 thrusters
//   thruster_out   thruster 0 out of the allocation (ControlCore::setDisabledThrusters): 7-thruster
//                  pseudo-inverse, redistribution
//   large_step     all thrusters, reference switched to hold a pose 30 m / 30 m / 15 m / 90° away
//                  (ControlCore::holdAt): the thrusters saturate while the reference filter runs
//   step_out       thruster 0 out, hold a pose as far the other way
// On a shared machine the tail is the scheduler's: a step during which the thread was switched out lasts a
// time slice. getrusage(RUSAGE_THREAD) is read just before and just after each timed step (outside the
// timed window); steps with a context switch in between are reported apart ("switched"), and the rows
// "no switch" hold the others. Interrupts and a hypervisor's steal time are not context switches: they
// stay in both. Run with -p 80 on a quiet machine for the figure to quote.
// A benchmark, never a test: it asserts nothing about time. Run through `make bench` (tests/bench/run.sh).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "config/FirmwareConfig.hpp"
#include "core/ControlCore.hpp"
#include "hal/linux/RealtimeSetup.hpp"
#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/plant/Rk4.hpp"

namespace {

namespace lb = auv::hal::linux_backend;
using auv::core::Vector6;
using Clock = std::chrono::steady_clock;
using State12 = Eigen::Matrix<double, 12, 1>;

constexpr std::size_t kPhases = 4U;
constexpr std::array<const char*, kPhases> kPhaseNames{"nominal", "thruster_out", "large_step", "step_out"};

struct PhaseResult {
  std::vector<std::uint32_t> step_ns;     //!< one entry per timed step [ns]
  std::vector<std::uint32_t> unswitched;  //!< the steps without a context switch [ns]
  std::uint64_t saturated = 0U;           //!< steps with an allocation limit active
  std::uint64_t faults = 0U;              //!< steps with any fault bit
  std::uint32_t fault_bits = 0U;  //!< union of the fault bits (Status.hpp); informational ones included
  std::uint64_t safe_state = 0U;  //!< steps forced to zero commands
};

struct TailJob {
  const auv::config::FirmwareConfig* fw = nullptr;
  std::uint64_t steps = 0U;   //!< timed steps, all phases
  std::uint64_t warmup = 0U;  //!< untimed steps before the first phase (caches, branch predictors)
  std::array<PhaseResult, kPhases> phases{};
  std::uint64_t steps_called = 0U;  //!< every ControlCore::step call (for instructions per step)
  bool ok = false;
};

/// Voluntary + involuntary context switches of the calling thread so far.
std::uint64_t contextSwitches() {
  rusage u{};
  static_cast<void>(getrusage(RUSAGE_THREAD, &u));
  return static_cast<std::uint64_t>(u.ru_nvcsw) + static_cast<std::uint64_t>(u.ru_nivcsw);
}

std::uint64_t elapsedNs(Clock::time_point a, Clock::time_point b) {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count());
}

void* tailJob(void* arg) {
  auto* job = static_cast<TailJob*>(arg);
  const std::unique_ptr<auv::sim::PlantModel> plant =
      auv::sim::makeNpsAuvPlant(auv::sim::NpsVariant::kCorrected);
  auv::core::ControlCore core;
  if (!core.init(job->fw->core, job->fw->initial_eta)) {
    std::cerr << "auv_core_tail: core init failed\n";
    return nullptr;
  }
  const double dt_s = job->fw->core.controller.dt_s;  // 1/[loop] rate_hz [s]
  State12 x = State12::Zero();
  x.head<6>() = job->fw->initial_eta;
  Vector6 tau = Vector6::Zero();  // body wrench the thrusters produce [N, N m]
  const auv::sim::CurrentSample still{};
  const auto f = [&](double, const State12& s) -> State12 {
    State12 d;
    d << plant->etaDot(s.head<6>(), s.tail<6>()), plant->nuDot(s.head<6>(), s.tail<6>(), tau, still);
    return d;
  };
  Vector6 far;
  far << 30.0, 30.0, 15.0, 0.0, 0.0, 1.5707963267948966;  // [m, m, m, rad, rad, rad]: ψ 90°
  const std::uint64_t per_phase = job->steps / kPhases;
  std::uint64_t tick = 0U;
  const auto run = [&](PhaseResult* phase, std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) {
      auv::core::Measurement m;
      m.eta = x.head<6>();
      m.nu = x.tail<6>();
      const std::uint64_t switches_before = contextSwitches();
      const Clock::time_point t0 = Clock::now();
      const auv::core::CoreOutput& out = core.step(m, tick);
      const Clock::time_point t1 = Clock::now();
      const bool switched = contextSwitches() != switches_before;
      ++tick;
      tau = out.allocation.achieved;
      if (phase != nullptr) {
        const auto ns = static_cast<std::uint32_t>(std::min<std::uint64_t>(elapsedNs(t0, t1), UINT32_MAX));
        phase->step_ns.push_back(ns);
        if (!switched) {
          phase->unswitched.push_back(ns);
        }
        phase->fault_bits |= out.faults;
        phase->saturated += out.allocation.saturated ? 1U : 0U;
        phase->faults += out.faults != auv::core::kFaultNone ? 1U : 0U;
        phase->safe_state += out.safe_state ? 1U : 0U;
      }
      x = auv::sim::rk4Step(f, static_cast<double>(tick) * dt_s, x, dt_s);
    }
  };
  for (PhaseResult& p : job->phases) {
    p.step_ns.reserve(per_phase);  // no allocation inside the timed loop
    p.unswitched.reserve(per_phase);
  }
  run(nullptr, job->warmup);
  for (std::size_t i = 0; i < kPhases; ++i) {
    if (i == 1U || i == 3U) {
      core.setDisabledThrusters(auv::core::ThrusterMask{1U});
    } else {
      core.setDisabledThrusters(auv::core::ThrusterMask{0U});
    }
    if (i == 2U) {
      core.holdAt(x.head<6>() + far);
    }
    if (i == 3U) {
      core.holdAt(x.head<6>() - far);
    }
    run(&job->phases[i], per_phase);
  }
  job->steps_called = tick;
  job->ok = true;
  return nullptr;
}

struct Summary {
  std::size_t n = 0U;
  double mean_ns = 0.0;
  std::uint32_t min_ns = 0U, p50_ns = 0U, p99_ns = 0U, p999_ns = 0U, p9999_ns = 0U, max_ns = 0U;
};

/// Nearest-rank percentiles of a copy of the samples. O(n log n).
Summary summarise(std::vector<std::uint32_t> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) {
    return s;
  }
  std::sort(v.begin(), v.end());
  const auto rank = [&](double p) {
    const auto r = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(r, 1U, v.size()) - 1U];
  };
  double sum = 0.0;
  for (const std::uint32_t ns : v) {
    sum += static_cast<double>(ns);
  }
  s.mean_ns = sum / static_cast<double>(v.size());
  s.min_ns = v.front();
  s.p50_ns = rank(0.5);
  s.p99_ns = rank(0.99);
  s.p999_ns = rank(0.999);
  s.p9999_ns = rank(0.9999);
  s.max_ns = v.back();
  return s;
}

/// The clock's own cost: back-to-back now() pairs (what a timed step at least includes). Median [ns].
std::uint64_t clockOverheadNs() {
  std::vector<std::uint64_t> d(10'000U);
  for (std::uint64_t& e : d) {
    const Clock::time_point a = Clock::now();
    const Clock::time_point b = Clock::now();
    e = elapsedNs(a, b);
  }
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2U), d.end());
  return d[d.size() / 2U];
}

void printRow(const std::string& name, const Summary& s, const std::string& tail) {
  std::printf("%-24s %8zu %7.3f %7.3f %7.3f %7.3f %7.3f %8.3f %9.3f  %s\n", name.c_str(), s.n,
              1e-3 * s.mean_ns, 1e-3 * s.min_ns, 1e-3 * s.p50_ns, 1e-3 * s.p99_ns, 1e-3 * s.p999_ns,
              1e-3 * s.p9999_ns, 1e-3 * s.max_ns, tail.c_str());
}

/// Saturated share, faulted share and the union of the fault bits of a phase, as printed.
std::string phaseTail(const PhaseResult& p) {
  const double n = static_cast<double>(std::max<std::size_t>(p.step_ns.size(), 1U));
  std::array<char, 96> b{};
  static_cast<void>(std::snprintf(b.data(), b.size(), "%6.1f %%  %6.1f %%   0x%02x",
                                  100.0 * static_cast<double>(p.saturated) / n,
                                  100.0 * static_cast<double>(p.faults) / n, p.fault_bits));
  return b.data();
}

void jsonSummary(std::ofstream& o, const Summary& s) {
  o << "\"n\": " << s.n << ", \"mean_ns\": " << s.mean_ns << ", \"min_ns\": " << s.min_ns
    << ", \"p50_ns\": " << s.p50_ns << ", \"p99_ns\": " << s.p99_ns << ", \"p99.9_ns\": " << s.p999_ns
    << ", \"p99.99_ns\": " << s.p9999_ns << ", \"max_ns\": " << s.max_ns;
}

}  // namespace

int main(int argc, char** argv) {  // NOLINT(bugprone-exception-escape): CLI11 and std::string may throw; that
                                   // ends the program as intended
  CLI::App app{"auv_core_tail: distribution of ControlCore::step times in a saturating closed loop"};
  std::string config = std::string(AUV_CONFIG_DIR) + "/firmware/npsauv_paper.toml";
  std::string json;
  std::uint64_t steps = 1'000'000U;
  std::uint64_t warmup = 1'000U;
  int priority = 0;
  int cpu = -1;
  app.add_option("-c,--config", config, "firmware config");
  app.add_option("-n,--steps", steps, "timed steps, split over the 4 phases")
      ->check(CLI::Range(4U, 100'000'000U));
  app.add_option("--warmup", warmup, "untimed steps first");
  app.add_option("-p,--priority", priority,
                 "SCHED_FIFO priority (0 = none: the default, the run is CPU-bound)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", cpu, "pin to this CPU (-1 = no)");
  app.add_option("--json", json, "write the summary to this file");
  CLI11_PARSE(app, argc, argv);

  auv::config::Loaded<auv::config::FirmwareConfig> fw = auv::config::loadFirmware(config);
  if (!fw.ok()) {
    for (const auv::config::ConfigError& e : fw.errors) {
      std::cerr << "error: " << e.message() << "\n";
    }
    return 1;
  }
  auto job = std::make_unique<TailJob>();
  job->fw = &*fw.value;
  job->steps = steps - steps % kPhases;
  job->warmup = warmup;
  lb::RealtimeThreadOptions rt;
  rt.fifo_priority = priority;
  rt.cpu = cpu;
  const lb::RealtimeThreadStart t = lb::RealtimeSetup::startThread(rt, tailJob, job.get());
  if (!t.started) {
    std::cerr << "auv_core_tail: cannot start the thread: " << t.creation.text() << "\n";
    return 2;
  }
  if (priority > 0 && !t.scheduling.ok) {
    std::cerr << "warning: SCHED_FIFO: " << t.scheduling.text() << "\n";
  }
  if (cpu >= 0 && !t.affinity.ok) {
    std::cerr << "warning: affinity: " << t.affinity.text() << "\n";
  }
  static_cast<void>(lb::RealtimeSetup::joinThread(t.thread));
  if (!job->ok) {
    return 2;
  }

  const std::uint64_t overhead = clockOverheadNs();
  PhaseResult total_p;
  std::array<Summary, kPhases> sums{};
  std::array<Summary, kPhases> sums_unswitched{};
  for (std::size_t i = 0; i < kPhases; ++i) {
    const PhaseResult& p = job->phases[i];
    total_p.step_ns.insert(total_p.step_ns.end(), p.step_ns.begin(), p.step_ns.end());
    total_p.unswitched.insert(total_p.unswitched.end(), p.unswitched.begin(), p.unswitched.end());
    total_p.saturated += p.saturated;
    total_p.faults += p.faults;
    total_p.fault_bits |= p.fault_bits;
    sums[i] = summarise(p.step_ns);
    sums_unswitched[i] = summarise(p.unswitched);
  }
  const Summary total = summarise(total_p.step_ns);
  const Summary total_unswitched = summarise(total_p.unswitched);
  std::printf(
      "auv_core_tail: %llu timed ControlCore::step calls (+%llu warm-up), NPS AUV II closed loop, %s, "
      "%s; clock overhead %llu ns (included)\n",
      static_cast<unsigned long long>(job->steps), static_cast<unsigned long long>(job->warmup),
      job->fw->name.c_str(),
      priority > 0 ? ("SCHED_FIFO " + std::to_string(priority)).c_str() : "SCHED_OTHER",
      static_cast<unsigned long long>(overhead));
  std::printf("%-24s %8s %7s %7s %7s %7s %7s %8s %9s  %8s %8s %6s\n", "step [µs]", "n", "mean", "min", "p50",
              "p99", "p99.9", "p99.99", "max", "satur.", "fault", "bits");
  for (std::size_t i = 0; i < kPhases; ++i) {
    printRow(kPhaseNames[i], sums[i], phaseTail(job->phases[i]));
  }
  printRow("all", total, phaseTail(total_p));
  for (std::size_t i = 0; i < kPhases; ++i) {
    printRow(std::string(kPhaseNames[i]) + ", no switch", sums_unswitched[i], "");
  }
  printRow("all, no switch", total_unswitched, "");
  std::printf(
      "(satur.: steps with an allocation limit active; fault: steps with any fault bit, bits their union "
      "(firmware/core/Status.hpp; 0x08 = allocation infeasible, informational); no switch: steps "
      "without a context switch of this thread, %zu of %zu)\n",
      total_p.unswitched.size(), total_p.step_ns.size());

  if (!json.empty()) {
    std::ofstream o(json);
    o << "{\n  \"source\": \"auv_core_tail\",\n  \"config\": \"" << job->fw->name
      << "\",\n  \"fifo_priority\": " << priority << ",\n  \"steps_called\": " << job->steps_called
      << ",\n  \"clock_overhead_ns\": " << overhead << ",\n  \"phases\": {";
    for (std::size_t i = 0; i < kPhases; ++i) {
      const PhaseResult& p = job->phases[i];
      o << (i == 0U ? "" : ",") << "\n    \"" << kPhaseNames[i] << "\": {";
      jsonSummary(o, sums[i]);
      o << ", \"saturated\": " << p.saturated << ", \"faults\": " << p.faults
        << ", \"fault_bits\": " << p.fault_bits << ", \"safe_state\": " << p.safe_state
        << ", \"no_switch\": {";
      jsonSummary(o, sums_unswitched[i]);
      o << "}}";
    }
    o << "\n  },\n  \"all\": {";
    jsonSummary(o, total);
    o << ", \"saturated\": " << total_p.saturated << ", \"faults\": " << total_p.faults
      << ", \"fault_bits\": " << total_p.fault_bits << ", \"no_switch\": {";
    jsonSummary(o, total_unswitched);
    o << "}}\n}\n";
  }
  return 0;
}
