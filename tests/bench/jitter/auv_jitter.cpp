// auv_jitter.cpp — the loop-jitter benchmark (docs/realtime-and-can.md §9). Two measurements, each written as
// JSON in the shape of cyclictest's --json output (histogram in µs) so tests/bench/jitter/compare.py can put
// them side by side with a cyclictest run at the same interval and priority:
//
//   loop   the firmware's own pacing (runtime::LoopTimer + MonotonicClock::sleepUntil on a SCHED_FIFO
//          thread, RealtimeSetup) doing the firmware's real work each period: a synthetic navigation
//          source publishes NavState on the in-process bus, the ControllerNode (supervisor + NN core +
//          allocation, config/firmware/npsauv_paper.toml) answers. Reports the wake-up latency (woke −
//          deadline, <prefix>_loop.json, 1 µs bins) and the step time (read → step → write,
//          <prefix>_step.json, 0.1 µs bins), overruns (in both files).
//   e2e    (--e2e IF) end-to-end latency over SocketCAN: a peer thread sends NavState every interval, the
//          firmware thread runs the lock-step loop (wait for a frame, step, send ThrusterCmd) and the peer
//          timestamps the answer. Latency = kernel receive time of the answer − time the NavState was sent.
//
// A benchmark, never a test: it asserts nothing about time. Run through `make bench` (tests/bench/run.sh).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/ControlLaw.hpp"
#include "app/ControllerNode.hpp"
#include "config/FirmwareConfig.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "hal/linux/MonotonicClock.hpp"
#include "hal/linux/RealtimeSetup.hpp"
#include "hal/linux/SocketCanPort.hpp"
#include "runtime/LoopTimer.hpp"

namespace {

namespace lb = auv::hal::linux_backend;
using auv::app::ControllerNode;

constexpr std::size_t kBins = 10'000U;  //!< histogram bins 0 … 9999; above that counts as overflow

/// bin_ns wide bins: 1000 ns (cyclictest's µs bins) for latencies, 100 ns for the step time, whose median
/// is a few µs (0 … 999.9 µs, overflow above).
struct Histogram {
  explicit Histogram(std::uint64_t bin_width_ns = 1000U) : bin_ns(bin_width_ns) {}
  std::uint64_t bin_ns;
  std::array<std::uint64_t, kBins> bins{};
  std::uint64_t overflow = 0U;
  std::uint64_t count = 0U;
  std::uint64_t min_ns = UINT64_MAX;
  std::uint64_t max_ns = 0U;
  double sum_ns = 0.0;
  void add(std::uint64_t ns) {
    const std::uint64_t bin = ns / bin_ns;
    if (bin < kBins) {
      ++bins[bin];
    } else {
      ++overflow;
    }
    ++count;
    min_ns = std::min(min_ns, ns);
    max_ns = std::max(max_ns, ns);
    sum_ns += static_cast<double>(ns);
  }
};

/// JSON with cyclictest's field names (min/avg/max in µs). Histogram keys are bin indices of bin_ns
/// ("bin_ns": 1000 is cyclictest's µs histogram; tests/bench/jitter/compare.py reads either).
void writeJson(const std::string& path, const std::string& what, const Histogram& h, std::uint64_t overruns) {
  std::ofstream o(path);
  o << "{\n  \"source\": \"auv_jitter " << what << "\",\n  \"overruns\": " << overruns
    << ",\n  \"bin_ns\": " << h.bin_ns << ",\n  \"thread\": {\n    \"0\": {\n      \"histogram\": {";
  bool first = true;
  for (std::size_t i = 0; i < kBins; ++i) {
    if (h.bins[i] != 0U) {
      o << (first ? "" : ",") << "\n        \"" << i << "\": " << h.bins[i];
      first = false;
    }
  }
  o << "\n      },\n      \"cycles\": " << h.count
    << ",\n      \"min\": " << (h.count == 0U ? 0.0 : static_cast<double>(h.min_ns) / 1000.0)
    << ",\n      \"max\": " << static_cast<double>(h.max_ns) / 1000.0
    << ",\n      \"avg\": " << (h.count == 0U ? 0.0 : h.sum_ns / static_cast<double>(h.count) / 1000.0)
    << ",\n      \"overflow\": " << h.overflow << "\n    }\n  }\n}\n";
}

/// Synthetic navigation: a slow pose oscillation, so the NN and the allocator do real work.
auv::protocol::NavStateMsg navSample(std::uint32_t k) {
  auv::protocol::NavStateMsg m;
  const double t = 0.001 * static_cast<double>(k);
  m.tick = k;
  for (int i = 0; i < 6; ++i) {
    m.eta[i] = (i < 3 ? 0.5 : 0.05) * std::sin(0.7 * t + static_cast<double>(i));
    m.nu[i] = (i < 3 ? 0.35 : 0.035) * std::cos(0.7 * t + static_cast<double>(i));
  }
  return m;
}

void sendOperator(auv::hal::CanPort& port, auv::protocol::AliveCounter& counter,
                  auv::protocol::OperatorCommand c) {
  auv::protocol::EStopArmMsg m;
  m.command = c;
  auv::hal::CanFrame f{};
  if (auv::protocol::EStopArmCodec::encode(m, counter.next(), f) == auv::protocol::EncodeStatus::kOk) {
    static_cast<void>(port.send(f));
  }
}

void sendNav(auv::hal::CanPort& port, auv::protocol::AliveCounter& counter, std::uint32_t k) {
  auv::hal::CanFrame f{};
  if (auv::protocol::NavStateCodec::encode(navSample(k), counter.next(), f) !=
      auv::protocol::EncodeStatus::kNonFinite) {
    static_cast<void>(port.send(f));
  }
}

struct LoopJob {
  const auv::config::FirmwareConfig* fw = nullptr;
  std::uint64_t cycles = 0U;
  std::uint64_t interval_ns = 1'000'000U;
  Histogram wake{1000U};
  Histogram step{100U};
  std::uint64_t overruns = 0U;
  bool armed = false;
};

void* loopJob(void* arg) {
  auto* job = static_cast<LoopJob*>(arg);
  auv::app::CoreControlLaw law;
  if (!law.init(job->fw->core, job->fw->initial_eta)) {
    return nullptr;
  }
  auv::hal::InProcessBus bus;
  auv::hal::InProcessPort fw_port;
  auv::hal::InProcessPort peer;
  if (!bus.attach(fw_port) || !bus.attach(peer)) {
    return nullptr;
  }
  ControllerNode node(fw_port, law, job->fw->nodeConfig(auv::config::LoopTiming::kLockStep));
  auv::protocol::AliveCounter nav_counter;
  auv::protocol::AliveCounter op_counter;
  lb::MonotonicClock clock;
  auv::app::LoopTiming timing;
  auv::hal::CanFrame sink{};
  auv::runtime::LoopTimer timer(clock.nowNs(), job->interval_ns);
  const std::uint64_t warmup = 100U;  // boot (10 samples) and arming happen here; not measured
  for (std::uint64_t k = 0; k < job->cycles + warmup; ++k) {
    const std::uint64_t deadline = timer.deadline();
    static_cast<void>(clock.sleepUntil(deadline));
    const std::uint64_t woke = clock.nowNs();
    bus.setTimeNs(woke);
    if (k == 0) {
      sendOperator(peer, op_counter, auv::protocol::OperatorCommand::kDisarm);
    }
    if (k == 20) {
      sendOperator(peer, op_counter, auv::protocol::OperatorCommand::kArm);
    }
    sendNav(peer, nav_counter, static_cast<std::uint32_t>(k));
    const auv::app::NodeTelemetry& t = node.tick(woke, timing);
    while (peer.receive(sink) == auv::hal::IoResult::kOk) {
    }
    const std::uint64_t done = clock.nowNs();
    timing.last_iteration_done_ns = done;
    if (k >= warmup) {
      job->wake.add(woke > deadline ? woke - deadline : 0U);
      job->step.add(done - woke);
      job->armed = t.state == auv::app::SupervisorState::kArmed;
    }
    timer.advance(done);
  }
  job->overruns = timer.overruns();
  return nullptr;
}

// ---- end-to-end over SocketCAN ----------------------------------------------------------------------------

struct E2eJob {
  const auv::config::FirmwareConfig* fw = nullptr;
  std::string ifname;
  std::uint64_t cycles = 0U;
  std::uint64_t interval_ns = 1'000'000U;
  std::atomic<bool> stop{false};
  Histogram latency;
  std::uint64_t lost = 0U;
  bool ok = false;
};

void* e2eFirmware(void* arg) {
  auto* job = static_cast<E2eJob*>(arg);
  auv::app::CoreControlLaw law;
  if (!law.init(job->fw->core, job->fw->initial_eta)) {
    return nullptr;
  }
  lb::SocketCanConfig cfg;
  cfg.interface_name = job->ifname;
  lb::SocketCanPort port(cfg);
  ControllerNode node(port, law, job->fw->nodeConfig(auv::config::LoopTiming::kLockStep));
  const auto filters = node.rxFilters();  // the node's routing table is the kernel filter list
  if (!port.configure(filters) || !port.activate()) {
    return nullptr;
  }
  lb::MonotonicClock clock;
  auv::app::LoopTiming timing;
  while (!job->stop.load(std::memory_order_relaxed)) {
    static_cast<void>(port.waitReadable(10'000'000U));
    const std::uint64_t now = clock.nowNs();
    static_cast<void>(node.tick(now, timing));
    timing.last_iteration_done_ns = clock.nowNs();
  }
  return nullptr;
}

void runE2e(E2eJob& job, const lb::RealtimeThreadOptions& rt) {
  const lb::RealtimeThreadStart fw = lb::RealtimeSetup::startThread(rt, e2eFirmware, &job);
  if (!fw.started) {
    std::cerr << "auv_jitter: cannot start the firmware thread\n";
    return;
  }
  const std::array<lb::CanIdFilter, 1> filters{{{auv::protocol::ThrusterCmdCodec::kId, 0x7FFU, false}}};
  lb::SocketCanConfig cfg;
  cfg.interface_name = job.ifname;
  cfg.filters = filters;
  lb::SocketCanPort peer(cfg);
  if (!peer.open().ok()) {
    std::cerr << "auv_jitter: cannot open " << job.ifname << "\n";
    job.stop = true;
    static_cast<void>(lb::RealtimeSetup::joinThread(fw.thread));
    return;
  }
  lb::MonotonicClock clock;
  auv::protocol::AliveCounter nav_counter;
  auv::protocol::AliveCounter op_counter;
  auv::runtime::LoopTimer timer(clock.nowNs() + 200'000'000U,
                                job.interval_ns);  // 0.2 s for the thread to open
  const std::uint64_t warmup = 100U;
  for (std::uint64_t k = 0; k < job.cycles + warmup; ++k) {
    static_cast<void>(clock.sleepUntil(timer.deadline()));
    if (k == 0) {
      sendOperator(peer, op_counter, auv::protocol::OperatorCommand::kDisarm);
    }
    if (k == 20) {
      sendOperator(peer, op_counter, auv::protocol::OperatorCommand::kArm);
    }
    const std::uint64_t sent = clock.nowNs();
    sendNav(peer, nav_counter, static_cast<std::uint32_t>(k));
    // Wait for the answer with this NavTick (bounded: one interval).
    bool answered = false;
    const std::uint64_t give_up = sent + job.interval_ns;
    while (!answered) {
      const std::uint64_t now = clock.nowNs();
      if (now >= give_up || peer.waitReadable(give_up - now) != auv::hal::WaitResult::kReadable) {
        break;
      }
      auv::hal::CanFrame f{};
      while (peer.receive(f) == auv::hal::IoResult::kOk) {
        auv::protocol::ThrusterCmdMsg m;
        if (auv::protocol::ThrusterCmdCodec::decode(f, m) == auv::protocol::DecodeStatus::kOk &&
            m.nav_tick == k) {
          answered = true;
          if (k >= warmup) {
            const std::uint64_t rx = f.timestamp_ns != 0U ? f.timestamp_ns : clock.nowNs();
            job.latency.add(rx > sent ? rx - sent : 0U);
          }
        }
      }
    }
    if (!answered && k >= warmup) {
      ++job.lost;
    }
    timer.advance(clock.nowNs());
  }
  job.stop = true;
  static_cast<void>(lb::RealtimeSetup::joinThread(fw.thread));
  job.ok = true;
}

/// Lower edge of the bin holding the p-quantile [µs]; the overflow edge when it lies above the histogram.
double percentileUs(const Histogram& h, double p) {
  const auto target = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(h.count)));
  std::uint64_t seen = 0U;
  const double bin_us = static_cast<double>(h.bin_ns) / 1000.0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += h.bins[i];
    if (seen >= target) {
      return static_cast<double>(i) * bin_us;
    }
  }
  return static_cast<double>(kBins) * bin_us;
}

void print(const char* what, const Histogram& h) {
  std::printf("%-28s n=%-8llu min %7.1f  avg %7.1f  p50 %6.1f  p99 %6.1f  p99.9 %6.1f  max %8.1f µs\n", what,
              static_cast<unsigned long long>(h.count), static_cast<double>(h.min_ns) / 1000.0,
              h.count == 0U ? 0.0 : h.sum_ns / static_cast<double>(h.count) / 1000.0, percentileUs(h, 0.5),
              percentileUs(h, 0.99), percentileUs(h, 0.999), static_cast<double>(h.max_ns) / 1000.0);
}

}  // namespace

int main(int argc, char** argv) {  // NOLINT(bugprone-exception-escape): CLI11 and std::string may throw; that
                                   // ends the program as intended
  CLI::App app{"auv_jitter: the firmware loop's wake-up latency and step time; end-to-end latency over CAN"};
  std::string config = std::string(AUV_CONFIG_DIR) + "/firmware/npsauv_paper.toml";
  std::string json_prefix = "jitter";
  std::string e2e_if;
  double seconds = 10.0;
  int priority = 80;
  int cpu = -1;
  std::uint64_t interval_us = 1000U;
  app.add_option("-c,--config", config, "firmware config");
  app.add_option("--seconds", seconds, "duration of each measurement [s]")->check(CLI::PositiveNumber);
  app.add_option("-p,--priority", priority, "SCHED_FIFO priority (0 = none)")->check(CLI::Range(0, 99));
  app.add_option("--cpu", cpu, "pin to this CPU (-1 = no)");
  app.add_option("-i,--interval-us", interval_us, "period [µs]")->check(CLI::Range(100, 100000));
  app.add_option("--json", json_prefix, "write <prefix>_loop.json (and <prefix>_e2e.json)");
  app.add_option("--e2e", e2e_if, "also measure NavState → ThrusterCmd latency over this CAN interface");
  CLI11_PARSE(app, argc, argv);

  auv::config::Loaded<auv::config::FirmwareConfig> fw = auv::config::loadFirmware(config);
  if (!fw.ok()) {
    for (const auv::config::ConfigError& e : fw.errors) {
      std::cerr << "error: " << e.message() << "\n";
    }
    return 1;
  }
  const lb::RealtimeStepResult locked = lb::RealtimeSetup::lockMemory();
  if (!locked.ok) {
    std::cerr << "warning: mlockall: " << locked.text() << "\n";
  }
  lb::RealtimeThreadOptions rt;
  rt.fifo_priority = priority;
  rt.cpu = cpu;

  auto job = std::make_unique<LoopJob>();
  job->fw = &*fw.value;
  job->interval_ns = interval_us * 1000U;
  job->cycles = static_cast<std::uint64_t>(seconds * 1e6 / static_cast<double>(interval_us));
  const lb::RealtimeThreadStart t = lb::RealtimeSetup::startThread(rt, loopJob, job.get());
  if (!t.started) {
    std::cerr << "auv_jitter: cannot start the loop thread: " << t.creation.text() << "\n";
    return 2;
  }
  if (priority > 0 && !t.scheduling.ok) {
    std::cerr << "warning: SCHED_FIFO: " << t.scheduling.text() << "\n";
  }
  if (cpu >= 0 && !t.affinity.ok) {
    std::cerr << "warning: affinity: " << t.affinity.text() << "\n";
  }
  static_cast<void>(lb::RealtimeSetup::joinThread(t.thread));
  std::printf("auv_jitter: %llu cycles at %llu µs, SCHED_FIFO %d, node %s\n",
              static_cast<unsigned long long>(job->cycles), static_cast<unsigned long long>(interval_us),
              priority, job->armed ? "armed (NN + allocation ran)" : "NOT armed");
  print("loop wake-up latency", job->wake);
  print("loop step (read-step-write)", job->step);
  std::printf("%-28s %llu\n", "loop overruns", static_cast<unsigned long long>(job->overruns));
  writeJson(json_prefix + "_loop.json", "loop wake-up latency", job->wake, job->overruns);
  writeJson(json_prefix + "_step.json", "loop step time", job->step, job->overruns);

  if (!e2e_if.empty()) {
    auto e2e = std::make_unique<E2eJob>();
    e2e->fw = &*fw.value;
    e2e->ifname = e2e_if;
    e2e->interval_ns = interval_us * 1000U;
    e2e->cycles = job->cycles;
    runE2e(*e2e, rt);
    if (!e2e->ok) {
      return 2;
    }
    print("e2e NavState -> ThrusterCmd", e2e->latency);
    std::printf("%-28s %llu\n", "e2e unanswered", static_cast<unsigned long long>(e2e->lost));
    writeJson(json_prefix + "_e2e.json", "end-to-end NavState to ThrusterCmd", e2e->latency, e2e->lost);
  }
  return 0;
}
