// ThrusterModel.hpp — one thruster + ESC as the simulator sees it (docs/simulator.md §3): the normalised
// command from the bus → static thrust through core::commandToThrust (the same curve the allocator inverts,
// so both agree exactly: deadband, forward/reverse asymmetry, saturation by clamping the command to [−1, 1])
// → thrust dynamics → thrust [N] along the thruster's `direction`. ESC failsafe: without a fresh command for
// longer than command_timeout_s the target thrust is zero.
#pragma once

#include <cstdint>

#include "core/Types.hpp"
#include "core/allocation/ThrusterParams.hpp"

namespace auv::sim {

using core::Scalar;

enum class ThrusterDynamics : std::uint8_t {
  kStatic,      //!< thrust = target immediately
  kFirstOrder,  //!< τ Ṫ + T = T_target, exact zero-order-hold discretisation
  /// K(s) = (6136 s + 108700)/(s³ + 89 s² + 9258 s + 108700) from T_target to T (unit DC gain), as used by
  /// von Benzon et al. 2022 (ViktorNfa/bluerov2_dynamics @aafc093b `fossen/thrust_dynamics.m`, source
  /// uncited there; docs/bluerov2-heavy.md §2.6). Exact zero-order-hold discretisation (matrix exponential).
  kThirdOrderVonBenzon,
};

struct ThrusterModelParams {
  core::ThrusterParams thruster{};  //!< curve, limits, direction (geometry is used by the caller's B)
  ThrusterDynamics dynamics = ThrusterDynamics::kFirstOrder;
  /// First-order time constant [s]; ≤ 0 behaves like kStatic. Default: the 63 % rise time of von Benzon's
  /// K(s) step response (≈ 20 ms, ThrusterModelTest); set it from the vehicle config.
  Scalar time_constant_s = 0.02;
  /// ESC failsafe [s]: target thrust is zero when now − t_last_command > this; ≤ 0 disables the timeout.
  /// Default: a placeholder of 100 control periods at 1 kHz; set it from the vehicle config.
  Scalar command_timeout_s = 0.1;
  /// The thrust this unit really gives, as a share of the curve's (a worn propeller, a weak motor; the
  /// campaign's per-thruster draw, docs/campaign.md §2) [-]. Applied to the output after the curve's clamp;
  /// 1 is the curve itself, bit for bit.
  Scalar thrust_gain = 1.0;
};

class ThrusterModel {
 public:
  /// Resets the state: no command received yet (target 0 N), thrust 0 N. Not real-time (matrix exponential).
  void init(const ThrusterModelParams& params);

  /// A fresh command c (normalised, clamped to [−1, 1] by the curve) received at now_s [s]. A non-finite
  /// command is ignored (not fresh), so the timeout still applies. O(1).
  void setCommand(Scalar command, Scalar now_s);

  /// Target thrust at now_s [N]: commandToThrust(last command), or 0 if none was received or it is stale.
  [[nodiscard]] Scalar targetThrust(Scalar now_s) const;

  /// Advance the dynamics over [now_s, now_s + dt_s] with the target evaluated at now_s and held (ZOH);
  /// returns the thrust at now_s + dt_s [N], clamped to the curve's range [minThrust, maxThrust] (a guard:
  /// K(s) has an oscillatory pair, and a propeller cannot exceed its full-command thrust). O(1); a change of
  /// dt_s recomputes the 4×4 discretisation (bounded, no allocation).
  Scalar step(Scalar now_s, Scalar dt_s);

  /// Thrust after the last step [N].
  [[nodiscard]] Scalar thrust() const { return thrust_n_; }

  /// Put the dynamics in steady state at thrust_n [N] (e.g. for a trimmed start). Does not touch the command.
  void setSteadyState(Scalar thrust_n);

  [[nodiscard]] const ThrusterModelParams& params() const { return params_; }
  [[nodiscard]] bool hasCommand() const { return has_command_; }
  [[nodiscard]] Scalar lastCommand() const { return command_; }

 private:
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  void discretise(Scalar dt_s);
  [[nodiscard]] Scalar unclampedOutput() const;

  ThrusterModelParams params_{};
  Scalar command_ = 0.0;         //!< last accepted command [-]
  Scalar command_time_s_ = 0.0;  //!< when it arrived [s]
  bool has_command_ = false;
  Scalar thrust_n_ = 0.0;              //!< output after the last step [N]
  Scalar first_order_state_n_ = 0.0;   //!< first-order / static state [N]
  Vector3 state_ = Vector3::Zero();    //!< third-order state, controllable canonical form
  Scalar discretised_dt_s_ = -1.0;     //!< dt of phi_/gamma_ (−1: not yet computed)
  Matrix3 phi_ = Matrix3::Identity();  //!< e^{A dt}
  Vector3 gamma_ = Vector3::Zero();    //!< ∫₀^dt e^{A s} ds B
  Scalar first_order_decay_ = 0.0;     //!< e^{−dt/τ}
};

}  // namespace auv::sim
