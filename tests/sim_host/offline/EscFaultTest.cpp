// EscFaultTest.cpp — a thruster failure end to end (config/scenarios/npsauv_paper_esc_fault.toml): the
// plant's T1 stops producing thrust at 65 s and its ESC reports the fault in EscFeedback; the firmware's node
// hands the mask to the law, which takes T1 out of the allocation on that iteration. Compared with the same
// run by a law that ignores the report (same core, the reallocation switched off): with the reallocation the
// wrench the vehicle really gets is the wrench the controller asked for; without it, T1's share is simply
// missing (the NN's feedback then fights it as a disturbance — on this scenario it still tracks, which is why
// the wrench, not the tracking error, is the quantity that shows the difference).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <tuple>

#include "app/ControlLaw.hpp"
#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/offline/SimNode.hpp"

namespace auv::sim {
namespace {

/// The firmware's core, deaf to ESC fault reports: the baseline without reallocation.
class DeafLaw final : public app::ControlLaw {
 public:
  bool init(const core::CoreParams& p, const core::Vector6& eta) { return inner_.init(p, eta); }
  const core::CoreOutput& step(const core::Measurement& m, std::uint64_t tick) override {
    return inner_.step(m, tick);
  }
  bool reset(const core::Vector6& eta) override { return inner_.reset(eta); }
  void setFaultedThrusters(std::uint8_t /*mask*/) override {}

 private:
  app::CoreControlLaw inner_;
};

struct Window {
  double sum_sq = 0.0;  // Σ ‖e_xyz‖² [m²]
  std::uint64_t n = 0U;
  [[nodiscard]] double rms() const { return n == 0U ? 0.0 : std::sqrt(sum_sq / static_cast<double>(n)); }
};

struct FaultRun {
  Window before;                // 50–65 s
  Window after;                 // 66–80 s
  Window wrench_miss;           // 66–80 s: ‖τ requested − τ applied by the plant‖ [N, N m]
  Window wrench;                // 66–80 s: ‖τ requested‖
  double max_cmd0_after = 0.0;  // max |command to T1| sent after the report [-1, 1]
  std::uint8_t faulted = 0U;
  app::SupervisorState final_state = app::SupervisorState::kBoot;
};

template <typename Law>
FaultRun run(const Scenario& sc) {
  FaultRun r;
  const std::unique_ptr<PlantModel> plant = makeNpsAuvPlant(sc.variant);
  hal::InProcessBus bus;
  hal::InProcessPort fw_port;
  hal::InProcessPort sim_port;
  EXPECT_TRUE(bus.attach(fw_port) && bus.attach(sim_port));
  SimNode sim(sc, *plant, sim_port);
  Law law;
  EXPECT_TRUE(law.init(sc.core, sc.initial_eta));
  app::ControllerNode node(fw_port, law, sc.firmware.nodeConfig(config::LoopTiming::kLockStep));
  const auto ticks = static_cast<std::uint64_t>(std::llround(80.0 / sc.dt()));
  const auto fault_tick = static_cast<std::uint64_t>(std::llround(sc.esc_fault_at_s / sc.dt()));
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const OfflineTick t = offlineTick(bus, sim, node, k, k * 1'000'000U);
    if (!t.node.stepped)
      continue;
    const double time_s = static_cast<double>(k) * sc.dt();
    const core::Vector6 e = t.node.output.reference.eta_d - sim.eta();
    Window* w = time_s >= 50.0 && time_s < 65.0 ? &r.before : (time_s >= 66.0 ? &r.after : nullptr);
    if (w != nullptr) {
      w->sum_sq += e.head<3>().squaredNorm();
      ++w->n;
    }
    if (time_s >= 66.0) {
      r.wrench_miss.sum_sq += (t.node.output.control.tau_body - sim.appliedWrench()).squaredNorm();
      ++r.wrench_miss.n;
      r.wrench.sum_sq += t.node.output.control.tau_body.squaredNorm();
      ++r.wrench.n;
    }
    if (k > fault_tick)
      r.max_cmd0_after = std::max(r.max_cmd0_after, std::abs(t.node.command[0]));
  }
  r.faulted = node.faultedThrusters();
  r.final_state = node.supervisor().state();
  return r;
}

TEST(EscFault, TheFirmwareReallocatesAroundAFailedThrusterAndKeepsTracking) {
  config::Loaded<Scenario> l =
      loadScenario(std::string(AUV_CONFIG_DIR) + "/scenarios/npsauv_paper_esc_fault.toml");
  ASSERT_TRUE(l.ok()) << (l.errors.empty() ? "" : l.errors[0].message());
  const Scenario& sc = *l.value;
  ASSERT_EQ(sc.esc_fault_thruster, 0);

  const FaultRun with = run<app::CoreControlLaw>(sc);
  const FaultRun deaf = run<DeafLaw>(sc);

  EXPECT_EQ(with.faulted, 0x01U) << "the ESC's report reached the node";
  EXPECT_EQ(with.max_cmd0_after, 0.0) << "no command goes to the failed thruster after the report";
  EXPECT_GT(deaf.max_cmd0_after, 0.01)
      << "the deaf law keeps commanding it (the baseline is really different)";
  EXPECT_EQ(with.final_state, app::SupervisorState::kArmed);
  ASSERT_GT(with.before.n, 0U);
  ASSERT_GT(with.after.n, 0U);
  std::printf("position RMS error: before the fault %.3g m, after %.3g m (reallocating), %.3g m (deaf)\n",
              with.before.rms(), with.after.rms(), deaf.after.rms());
  std::printf(
      "RMS wrench requested %.4g, missing from what the plant got: %.3g (reallocating), %.3g (deaf)\n",
      with.wrench.rms(), with.wrench_miss.rms(), deaf.wrench_miss.rms());
  EXPECT_LT(with.after.rms(), 3.0 * with.before.rms())
      << "tracking after the fault stays near its level before";
  // Reallocating: only the int16 command quantisation (1/32767 of full thrust per thruster) separates them.
  EXPECT_LT(with.wrench_miss.rms(), 1e-3 * with.wrench.rms())
      << "the vehicle gets the wrench that was asked for";
  EXPECT_GT(deaf.wrench_miss.rms(), 20.0 * with.wrench_miss.rms())
      << "without reallocation T1's share is missing";
}

TEST(EscFault, ABadFaultTableNamesTheKey) {
  const std::string dir = std::string(AUV_CONFIG_DIR) + "/scenarios/";
  std::ifstream in(dir + "npsauv_paper_esc_fault.toml");
  std::stringstream text;
  text << in.rdbuf();
  for (const auto& [from, to, key] : {std::tuple<std::string, std::string, std::string>{
                                          "thruster = 0", "thruster = 9", "esc_fault.thruster"},
                                      {"at_s = 65.0", "at_s = 250.0", "esc_fault.at_s"},
                                      {"at_s = 65.0", "when = 65.0", "esc_fault.at_s"}}) {
    std::string t = text.str();
    const std::size_t p = t.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    t.replace(p, from.size(), to);
    for (std::size_t q = t.find("\"../"); q != std::string::npos; q = t.find("\"../")) {
      t.replace(q, 4, "\"" + std::string(AUV_CONFIG_DIR) + "/");  // the copy lives elsewhere: absolute paths
    }
    const std::string path = ::testing::TempDir() + "esc_fault_mutated_test.toml";
    std::ofstream(path) << t;
    const config::Loaded<Scenario> l = loadScenario(path);
    std::remove(path.c_str());
    EXPECT_FALSE(l.ok()) << to;
    bool named = false;
    for (const config::ConfigError& e : l.errors)
      named = named || e.key == key;
    EXPECT_TRUE(named) << to << " should be reported against " << key;
  }
}

}  // namespace
}  // namespace auv::sim
