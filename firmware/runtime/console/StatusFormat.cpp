// StatusFormat.cpp — see StatusFormat.hpp.
#include "runtime/console/StatusFormat.hpp"

#include <array>

#include "app/SupervisorState.hpp"
#include "core/Status.hpp"

namespace auv::console {
namespace {

struct FlagName {
  std::uint32_t bit;
  std::string_view name;
  std::string_view meaning;
};

// One row per named bit of app::SupervisorReason and core::FaultFlags (the files named in the header).
constexpr std::array<FlagName, 13> kFlagNames{{
    {core::kFaultNonFiniteInput, "core:NonFiniteInput", "measurement or reference held NaN/Inf"},
    {core::kFaultNonFiniteOutput, "core:NonFiniteOutput", "the controller produced NaN/Inf"},
    {core::kFaultWeightNorm, "core:WeightNorm", "NN weight norm hit the projection limit"},
    {core::kFaultAllocationInfeasible, "core:AllocationInfeasible", "wrench not achievable within limits"},
    {core::kFaultNoThrusters, "core:NoThrusters", "every thruster failed or removed"},
    {app::kReasonNavStale, "NavStale", "navigation older than its timeout (or none yet)"},
    {app::kReasonNavInvalid, "NavInvalid", "a navigation sample with invalid content arrived"},
    {app::kReasonEStop, "EStop", "operator emergency stop (latched until Disarm)"},
    {app::kReasonNonFiniteOutput, "NonFiniteOutput", "the last law step returned non-finite commands"},
    {app::kReasonCoreFault, "CoreFault", "the last law step reported a fatal core fault"},
    {app::kReasonLoopStall, "LoopStall", "the control loop stalled"},
    {app::kReasonConfig, "Config", "invalid supervisor configuration (permanent fault)"},
    {app::kReasonEnvelope, "Envelope", "navigation outside the vehicle envelope (roll, pitch, depth, speed)"},
}};

const FlagName* findFlag(unsigned bit) {
  if (bit >= 32U) {
    return nullptr;
  }
  const std::uint32_t mask = 1U << bit;
  for (const FlagName& f : kFlagNames) {
    if (f.bit == mask) {
      return &f;
    }
  }
  return nullptr;
}

struct RejectField {
  std::string_view key;
  std::uint16_t protocol::RxRejectSummary::*field;
};

constexpr std::array<RejectField, 6> kRejectFields{{
    {"bad_length", &protocol::RxRejectSummary::bad_length},
    {"bad_crc", &protocol::RxRejectSummary::bad_crc},
    {"counter_jump", &protocol::RxRejectSummary::counter_jump},
    {"stale", &protocol::RxRejectSummary::stale},
    {"out_of_range", &protocol::RxRejectSummary::out_of_range},
    {"unknown_id", &protocol::RxRejectSummary::unknown_id},
}};

std::string hex32(std::uint32_t v) {
  constexpr std::string_view kDigits = "0123456789abcdef";
  std::string s = "0x00000000";
  for (std::size_t i = 0; i < 8U; ++i) {
    s[9U - i] = kDigits[(v >> (4U * i)) & 0xFU];
  }
  return s;
}

std::string jsonString(std::string_view s) {
  // Names and values here are plain ASCII without quotes or backslashes; quote them as they are.
  std::string out = "\"";
  out += s;
  out += '"';
  return out;
}

}  // namespace

std::string_view stateName(protocol::ControllerState s) {
  return protocol::controllerStateName(s);
}

std::string faultName(unsigned bit) {
  if (const FlagName* f = findFlag(bit); f != nullptr) {
    return std::string(f->name);
  }
  return "bit" + std::to_string(bit);
}

std::string_view faultMeaning(unsigned bit) {
  const FlagName* f = findFlag(bit);
  return f != nullptr ? f->meaning : std::string_view{};
}

std::vector<std::string> faultNames(std::uint32_t flags) {
  std::vector<std::string> names;
  for (unsigned bit = 0U; bit < 32U; ++bit) {
    if ((flags & (1U << bit)) != 0U) {
      names.push_back(faultName(bit));
    }
  }
  return names;
}

std::string faultList(std::uint32_t flags) {
  std::string out;
  for (const std::string& n : faultNames(flags)) {
    out += out.empty() ? "" : ",";
    out += n;
  }
  return out.empty() ? "none" : out;
}

std::uint32_t rejectTotal(const protocol::RxRejectSummary& rx) {
  std::uint32_t total = 0U;
  for (const RejectField& f : kRejectFields) {
    total += rx.*f.field;
  }
  return total;
}

std::string rejectList(const protocol::RxRejectSummary& rx) {
  std::string out;
  for (const RejectField& f : kRejectFields) {
    if (rx.*f.field != 0U) {
      out += out.empty() ? "" : ",";
      out += std::string(f.key) + "=" + std::to_string(rx.*f.field);
    }
  }
  return out.empty() ? "none" : out;
}

std::string formatStatus(const protocol::ControllerStatusMsg& msg, StatusFormat format) {
  std::string o;
  switch (format) {
    case StatusFormat::kText: {
      const auto row = [&o](std::string_view name, const std::string& value) {
        o += std::string(name);
        o.append(name.size() < 16U ? 16U - name.size() : 1U, ' ');
        o += value + "\n";
      };
      row("state", std::string(stateName(msg.state)));
      if (msg.fault_flags == 0U) {
        row("faults", "none");
      } else {
        std::string faults = hex32(msg.fault_flags);
        for (unsigned bit = 0U; bit < 32U; ++bit) {
          if ((msg.fault_flags & (1U << bit)) != 0U) {
            const std::string_view meaning = faultMeaning(bit);
            faults += "\n" + std::string(16U, ' ') + faultName(bit);
            if (!meaning.empty()) {
              faults += " (" + std::string(meaning) + ")";
            }
          }
        }
        row("faults", faults);
      }
      row("overruns", std::to_string(msg.overrun_count));
      row("worst step", std::to_string(msg.worst_step_us) + " µs");
      row("tick", std::to_string(msg.tick));
      row("rx rejects", std::to_string(rejectTotal(msg.rx)) + " (" + rejectList(msg.rx) + ")");
      break;
    }
    case StatusFormat::kKeyValue: {
      o += "state=" + std::string(stateName(msg.state)) + "\n";
      o += "fault_flags=" + std::to_string(msg.fault_flags) + "\n";
      o += "faults=" + faultList(msg.fault_flags) + "\n";
      o += "overruns=" + std::to_string(msg.overrun_count) + "\n";
      o += "worst_step_us=" + std::to_string(msg.worst_step_us) + "\n";
      o += "tick=" + std::to_string(msg.tick) + "\n";
      for (const RejectField& f : kRejectFields) {
        o += "rx_" + std::string(f.key) + "=" + std::to_string(msg.rx.*f.field) + "\n";
      }
      o += "rx_rejects=" + std::to_string(rejectTotal(msg.rx)) + "\n";
      break;
    }
    case StatusFormat::kJson: {
      o += "{\"state\":" + jsonString(stateName(msg.state));
      o += ",\"fault_flags\":" + std::to_string(msg.fault_flags) + ",\"faults\":[";
      bool first = true;
      for (const std::string& n : faultNames(msg.fault_flags)) {
        o += (first ? "" : ",") + jsonString(n);
        first = false;
      }
      o += "],\"overruns\":" + std::to_string(msg.overrun_count);
      o += ",\"worst_step_us\":" + std::to_string(msg.worst_step_us);
      o += ",\"tick\":" + std::to_string(msg.tick) + ",\"rx\":{";
      first = true;
      for (const RejectField& f : kRejectFields) {
        o += (first ? "" : ",") + jsonString(f.key) + ":" + std::to_string(msg.rx.*f.field);
        first = false;
      }
      o += "},\"rx_rejects\":" + std::to_string(rejectTotal(msg.rx)) + "}\n";
      break;
    }
  }
  return o;
}

std::string statusLine(const protocol::ControllerStatusMsg& msg) {
  return std::string(stateName(msg.state)) + " faults=" + faultList(msg.fault_flags) +
         " overruns=" + std::to_string(msg.overrun_count) +
         " worst_step=" + std::to_string(msg.worst_step_us) + "us tick=" + std::to_string(msg.tick) +
         " rx_rejects=" + std::to_string(rejectTotal(msg.rx)) + "(" + rejectList(msg.rx) + ")";
}

}  // namespace auv::console
