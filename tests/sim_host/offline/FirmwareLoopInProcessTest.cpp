// FirmwareLoopInProcessTest.cpp — the real auv_fw loop (runtime::FirmwareLoop, free-running at 1 kHz on the
// monotonic clock, in its own thread) against auv_sim's loop (SimLoop in real-time mode, in this thread) over
// the in-process bus in its shared (thread-safe) mode: the free-running path of the firmware closed around a
// plant on the development host, with no kernel CAN stack. Nothing is faked: both loops pace themselves on
// CLOCK_MONOTONIC and meet only through frames on the bus.
// What it shows: the loop arms on the operator's Arm, steps once per period, and the vehicle tracks like the
// offline run of the same scenario (the offline run is lock-step; free-running adds up to one period of
// transport delay and the host's scheduling, so the runs agree closely, not bit for bit).
// The supervisor's timeouts are widened to 0.2 s here: this test is about the data path and the tracking of
// the free-running mode on a shared, possibly loaded machine, not about deadline misses (the jitter
// benchmark and the HIL tests measure those).
// Under ThreadSanitizer (the tsan preset, make test-tsan) every memory access is instrumented and both loops
// run 5–15× slower: the 1 kHz loop overruns most periods on a loaded machine (877 overruns in 3200 periods
// measured), so the real-time bounds below (iterations and law steps per period, commands applied, tracking
// against the offline run) are not checked there; they are timing checks, not race checks. The two threads,
// the shared bus and every functional assertion (completed run, armed, no fault, no bad frame, the loop
// stepped and the simulator applied its commands, the CSVs line up, the vehicle moved) still run, and the
// figures are printed. Every other build checks the bounds. The simulator's one Arm frame comes at 0.5 s
// there instead of the scenario's 0.05 s: the slowed firmware thread can still be in boot (it needs
// boot_fresh_samples ticks that each got a new sample, after a thread start TSan slows too) at 0.05 s, an Arm
// in boot is refused and never repeated, and the run stays disarmed (once in 18 runs on the loaded machine:
// 0 law steps).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "app/ControlLaw.hpp"
#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "hal/linux/MonotonicClock.hpp"
#include "runtime/FirmwareLoop.hpp"
#include "sim_host/can/SimLoop.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/PlantCsv.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/offline/SimNode.hpp"
#include "tests/sim_host/offline/CsvTestSupport.hpp"

#if defined(__SANITIZE_THREAD__)
#define AUV_TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define AUV_TEST_TSAN 1
#endif
#endif
#ifndef AUV_TEST_TSAN
#define AUV_TEST_TSAN 0
#endif

namespace auv::sim {
namespace {

constexpr bool kRealtimeBoundsChecked = AUV_TEST_TSAN == 0;  //!< see the file comment
constexpr double kTsanArmAtS = 0.5;                     //!< [s] the Arm under ThreadSanitizer (file comment)
constexpr double kRunS = 4.0;                           //!< [s] simulated = wall-clock time of the run
constexpr std::uint64_t kWideTimeoutNs = 200'000'000U;  //!< [ns] see the file comment

struct Outcome {
  SimLoopEnd end = SimLoopEnd::kCompleted;
  SimLoopSummary sim{};
  runtime::LoopStats loop{};
  std::uint64_t steps = 0U;
  app::SupervisorState state = app::SupervisorState::kBoot;
  std::uint32_t faults = 0U;
};

Outcome runFreeRunningAgainstTheSimulator(const Scenario& sc, const std::string& plant_csv) {
  hal::InProcessBus bus(hal::BusThreading::kShared);
  hal::InProcessPort fw_port;
  hal::InProcessPort sim_port;
  EXPECT_TRUE(bus.attach(fw_port) && bus.attach(sim_port));

  // The firmware, composed as auv_fw composes it (the port filtered to what the node receives).
  app::CoreControlLaw law;
  EXPECT_TRUE(law.init(sc.core, sc.firmware.initial_eta));
  app::ControllerNodeConfig node_cfg = sc.firmware.nodeConfig(config::LoopTiming::kFreeRunning);
  node_cfg.supervisor.nav_timeout_ns = kWideTimeoutNs;
  node_cfg.supervisor.stall_timeout_ns = kWideTimeoutNs;
  app::ControllerNode node(fw_port, law, node_cfg);
  const auto fw_filters = node.rxFilters();
  EXPECT_TRUE(fw_port.configure(fw_filters) && fw_port.activate());
  hal::linux_backend::MonotonicClock fw_clock;
  runtime::LoopOptions opt;
  opt.lock_step = false;
  opt.period_ns = static_cast<std::uint64_t>(std::llround(sc.dt() * 1e9));
  auto loop = std::make_unique<runtime::FirmwareLoop>(fw_port, fw_clock, node, nullptr, opt);

  // The simulator, composed as auv_sim composes it.
  const std::unique_ptr<PlantModel> plant = makeNpsAuvPlant(sc.variant);
  SimNode sim(sc, *plant, sim_port);
  const auto sim_filters = sim.rxFilters();
  EXPECT_TRUE(sim_port.configure(sim_filters) && sim_port.activate());
  PlantCsv csv(plant_csv, sim.thrusterCount(), sc.dt(), sc.firmware.telemetry_every);
  hal::linux_backend::MonotonicClock sim_clock;
  SimLoopOptions sim_opt;
  sim_opt.mode = SimMode::kRealtime;
  sim_opt.ticks = static_cast<std::uint64_t>(std::llround(kRunS / sc.dt()));
  SimLoop sim_loop(sim, sim_clock, &csv, sim_opt);

  std::atomic<bool> fw_stop{false};
  std::thread fw_thread([&] { loop->run(fw_stop); });
  const std::atomic<bool> sim_stop{false};
  Outcome o;
  o.end = sim_loop.run(sim_stop);
  fw_stop.store(true);
  fw_thread.join();
  EXPECT_TRUE(csv.close());
  o.sim = sim_loop.summary();
  o.loop = loop->stats();
  o.steps = node.stats().steps;
  o.state = node.supervisor().state();
  o.faults = node.supervisor().counters().faults;
  return o;
}

TEST(FirmwareLoopInProcess, FreeRunningLoopArmsStepsEveryPeriodAndTracksLikeTheOfflineRun) {
  Scenario sc = testing::loadOrDie(std::string(AUV_CONFIG_DIR) + "/scenarios/npsauv_paper.toml");
  sc.duration_s = kRunS;
  sc.transient_s = 0.0;
  if (!kRealtimeBoundsChecked) {
    sc.arm_at_s = kTsanArmAtS;
  }
  const std::string rt_csv = testing::tempPath("fwloop_inproc_plant.csv");
  const std::string off_csv = testing::tempPath("fwloop_inproc_off_plant.csv");

  const Outcome o = runFreeRunningAgainstTheSimulator(sc, rt_csv);
  const auto ticks = static_cast<std::uint64_t>(std::llround(kRunS / sc.dt()));
  EXPECT_EQ(o.end, SimLoopEnd::kCompleted);
  EXPECT_EQ(o.sim.ticks, ticks);
  EXPECT_EQ(o.state, app::SupervisorState::kArmed);
  EXPECT_EQ(o.faults, 0U);
  // The loop iterated about once per period for the whole run and stepped the law on (nearly) every
  // period after the operator's Arm; the simulator applied those commands.
  const auto armed_ticks = static_cast<double>(ticks - sc.armTick());
  EXPECT_GT(o.loop.iterations, 0U);
  EXPECT_GT(o.steps, 0U);
  EXPECT_GT(o.sim.node.commands_applied, 0U);
  if (kRealtimeBoundsChecked) {
    EXPECT_GT(static_cast<double>(o.loop.iterations), 0.8 * static_cast<double>(ticks));
    EXPECT_GT(static_cast<double>(o.steps), 0.8 * armed_ticks);
    EXPECT_GT(static_cast<double>(o.sim.node.commands_applied), 0.8 * armed_ticks);
  }
  EXPECT_EQ(o.sim.cmd.bad_crc + o.sim.cmd.bad_length + o.sim.cmd.out_of_range, 0U);

  ASSERT_TRUE(runOffline(sc, ControllerKind::kNn, OfflineOutputs{"", "", off_csv}).ok);
  const testing::Csv rt = testing::parseCsv(testing::slurp(rt_csv));
  const testing::Csv off = testing::parseCsv(testing::slurp(off_csv));
  ASSERT_EQ(rt.rows.size(), off.rows.size());
  ASSERT_GT(rt.rows.size(), 10U);
  const std::size_t last = rt.rows.size() - 1U;
  EXPECT_GT(std::abs(off.at(last, "eta_x")), 0.1);  // the vehicle moved (surge square wave)
  double worst_m = 0.0;
  double worst_rad = 0.0;
  double travel_m = 0.0;  // how far the offline vehicle got from its start [m]
  for (std::size_t r = 0; r < rt.rows.size(); ++r) {
    travel_m = std::max(
        travel_m, std::hypot(off.at(r, "eta_x") - off.at(0, "eta_x"), off.at(r, "eta_y") - off.at(0, "eta_y"),
                             off.at(r, "eta_z") - off.at(0, "eta_z")));
    for (const char* c : {"eta_x", "eta_y", "eta_z"}) {
      worst_m = std::max(worst_m, std::abs(rt.at(r, c) - off.at(r, c)));
    }
    for (const char* c : {"eta_phi", "eta_theta", "eta_psi"}) {
      worst_rad = std::max(worst_rad, std::abs(rt.at(r, c) - off.at(r, c)));
    }
  }
  std::cout << "free-running vs offline: travel " << travel_m << " m, worst |Δposition| " << worst_m
            << " m, worst |Δangle| " << worst_rad << " rad; loop iterations " << o.loop.iterations
            << ", overruns " << o.loop.overruns << ", worst wake-up latency "
            << static_cast<double>(o.loop.worst_wake_latency_ns) * 1e-6 << " ms, law steps " << o.steps
            << " of " << armed_ticks << " armed periods, commands applied " << o.sim.node.commands_applied
            << (kRealtimeBoundsChecked ? "\n" : " (ThreadSanitizer: real-time bounds not checked)\n");
  // Measured on the 2-core development VM under a load average of 8: 0.035–0.060 m of 0.85 m travel with
  // 130–240 overruns in 3800 iterations (each overrun holds the previous command one period longer). A loop
  // that does not step or applies stale commands misses by about the whole travel.
  if (kRealtimeBoundsChecked) {
    EXPECT_LT(worst_m, 0.15 * travel_m) << "the free-running run does not track like the offline run";
    EXPECT_LT(worst_rad, 0.02);
  }
  std::filesystem::remove(rt_csv);
  std::filesystem::remove(off_csv);
}

}  // namespace
}  // namespace auv::sim
