// RunSummary.cpp — see RunSummary.hpp.
#include "runtime/RunSummary.hpp"

#include <sstream>

namespace auv::runtime {

const char* stateName(app::SupervisorState s) {
  return protocol::controllerStateName(s);
}

std::string formatSummary(const RunSummaryInput& in) {
  const app::ControllerNode& n = *in.node;
  const LoopStats& l = *in.loop;
  const protocol::RxCounters& nav = n.navCounters();
  const protocol::RxCounters& op = n.operatorCounters();
  const protocol::RxCounters& esc = n.escCounters();
  const app::SupervisorCounters& sc = n.supervisor().counters();
  const app::SupervisorDecision& d = n.supervisor().decision();
  std::ostringstream o;
  o << "mode=" << (in.lock_step ? "lock_step" : "free_running") << "\n"
    << "state=" << stateName(n.supervisor().state()) << "\n"
    << "iterations=" << n.stats().iterations << "\n"
    << "steps=" << n.stats().steps << "\n"
    << "answers=" << n.stats().answers << "\n"
    << "law_resets=" << n.stats().resets << "\n"
    << "overruns=" << l.overruns << "\n"
    << "worst_step_us=" << l.worst_step_ns / 1000U << "\n"
    << "worst_wake_latency_us=" << l.worst_wake_latency_ns / 1000U << "\n"
    << "nav_accepted=" << nav.accepted << "\n"
    << "nav_bad_length=" << nav.bad_length << "\n"
    << "nav_bad_crc=" << nav.bad_crc << "\n"
    << "nav_counter_jump=" << nav.counter_jump << "\n"
    << "nav_out_of_range=" << nav.out_of_range << "\n"
    << "nav_stale=" << nav.stale << "\n"
    << "nav_implausible=" << n.navGate().counters().rejected() << "\n"
    << "rx_unknown_id=" << n.rxUnknownIds() << "\n"
    << "rx_drain_limit=" << n.stats().rx_drain_limit << "\n"
    << "op_accepted=" << op.accepted << "\n"
    << "op_rejected=" << op.bad_length + op.bad_crc + op.counter_jump + op.out_of_range << "\n"
    << "esc_accepted=" << esc.accepted << "\n"
    << "esc_rejected=" << esc.bad_length + esc.bad_crc + esc.counter_jump + esc.out_of_range << "\n"
    << "esc_fault_changes=" << n.stats().esc_fault_changes << "\n"
    << "esc_faulted_mask=" << static_cast<unsigned>(n.faultedThrusters()) << "\n"
    << "status_sent=" << n.stats().status_sent << "\n"
    << "tx_would_block=" << n.stats().tx.would_block << "\n"
    << "tx_errors=" << n.stats().tx.errors << "\n"
    << "link_up=" << (in.port.link_up ? 1 : 0) << "\n"
    << "link_down_events=" << l.link_down_events << "\n"
    << "reconnects=" << in.port.reconnects << "\n"
    << "reconnect_attempts=" << in.reconnect_attempts << "\n"
    << "last_open_error=" << in.last_open_error << "\n"
    << "rx_overflows=" << in.port.rx_overflows << "\n"
    << "tx_dropped=" << in.port.tx_dropped << "\n"
    << "bus_off=" << (in.port.bus_off ? 1 : 0) << "\n"
    << "error_frames=" << in.port.error_frames << "\n"
    << "faults=" << sc.faults << "\n"
    << "estops=" << sc.estops << "\n"
    << "arms=" << sc.arms << "\n"
    << "arm_refusals=" << sc.arm_refusals << "\n"
    << "disarms=" << sc.disarms << "\n"
    << "stalls=" << sc.stalls << "\n"
    << "envelope_ticks=" << sc.envelope_ticks << "\n"
    << "fault_reasons=" << (d.fault_reasons | d.core_faults) << "\n"
    << "telemetry_rows=" << in.telemetry_rows << "\n"
    << "telemetry_dropped=" << l.telemetry_dropped << "\n";
  const bool dronecan = in.esc != nullptr && in.esc->protocol() == app::EscProtocol::kDroneCan;
  o << "esc_protocol=" << (dronecan ? "dronecan" : "auv") << "\n";
  if (dronecan) {
    const app::DroneCanOutputStats& out = in.esc->dronecanOutput().stats();
    const protocol::RxCounters& st = in.esc->dronecanHealth().counters();
    o << "dronecan_transfers=" << out.transfers << "\n"
      << "dronecan_frames=" << out.frames << "\n"
      << "dronecan_incomplete=" << out.incomplete << "\n"
      << "dronecan_divided_away=" << out.divided_away << "\n"
      << "dronecan_standby_at_once=" << out.standby_at_once << "\n"
      << "dronecan_status_accepted=" << st.accepted << "\n"
      << "dronecan_status_rejected="
      << st.bad_length + st.bad_crc + st.counter_jump + st.out_of_range + st.unknown_id << "\n"
      << "dronecan_status_unmapped=" << in.esc->dronecanHealth().unmapped() << "\n";
  }
  return o.str();
}

}  // namespace auv::runtime
