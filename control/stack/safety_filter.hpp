// The safety filter after every strategy (libfranka's rule): what reaches the motors is finite,
// within the torque limits (the paper's to320s check) and the torque rate limit. A stop holds the
// arm until the operator clears it: in the stop's own cycle the filter sends the torque it sent
// last (the cycle's command is never used), and from the next cycle the control stack runs the
// hold (stop_hold.hpp: a law chosen by the stop's reason) in place of the strategy, whose torque
// passes through the same limits. A trip is a value the cycle returns, never an exception.
//
// What stops the arm, checked every cycle in this order (the first that holds names the stop):
//   a non-finite torque command;
//   the resolver watchdog: a joint reading that is not finite, or no new resolver sample (the
//     sequence counter the joint controllers report did not advance) for more than
//     resolver_timeout_s (two cycles at 300 Hz, 6.7 ms at any control rate);
//   the force sensor watchdog: no accepted strain-gauge set (a new sequence number, finite counts,
//     not one the drop rule ignores) for more than sensor_timeout_periods periods of the sensor's
//     nominal rate, on the controller's clock;
//   the measured force (norm of MezForc's x, y, z) above max_force;
//   a joint speed (eq. 27 velocity) above that joint's limit (URDF velocity; 0: none);
//   the tool speed (norm of MezXVel's x, y, z) above max_speed;
//   the tool angular speed (norm of MezXVel's rx, ry, rz) above max_turn (0: none);
//   a singular Jacobian: ArmData::rcond below kSingularStopRcond (below).
// The watchdogs come first: with a dead sensor the force check reads a stale value, and with
// frozen resolvers every speed reads zero.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "control/model/arm_model.hpp"
#include "control/model/types.hpp"
#include "control/stack/stop_hold.hpp"  // HoldConfig
#include "control/strategies/params.hpp"

namespace forcelab::control {

/// Why the arm stopped. The names (safetyReasonName) are user-facing and stable: summary.json's
/// safety_stop, the log's safety column and the GUI show them, and scripts match on them. The
/// numeric values are never written anywhere.
enum class SafetyReason : std::uint8_t {
  kNone = 0,
  kNonFinite,         // "non-finite torque command": the strategy commanded NaN or infinity
  kForceLimit,        // "measured force limit": |MezForc| above max_force (contact or not)
  kSpeedLimit,        // "tool speed limit": |tool velocity| above max_speed
  kSingularity,       // "singular Jacobian"
  kWatchdog,          // "control-cycle overrun watchdog" (set by the real-time thread)
  kOperator,          // "operator stop"
  kJointSpeed,        // "joint speed limit": an eq. 27 joint velocity above its limit
  kTurnLimit,         // "tool angular speed limit": |tool angular velocity| above max_turn
  kSensorWatchdog,    // "force sensor watchdog": no accepted strain-gauge set in time
  kResolverWatchdog,  // "resolver watchdog": joint readings frozen or not finite
};
inline constexpr int kSafetyReasons = 11;
std::string_view safetyReasonName(SafetyReason r);

struct SafetyLimits {
  VecJ torque_limit;           // N m (to320s), per joint
  double torque_rate = 20000;  // N m/s per joint
  double max_force = 150;      // N, norm of the measured force
  double max_speed = 2.0;      // m/s, tool speed
  double max_turn = 10.0;      // rad/s, tool angular speed (0: not watched)
  /// rad/s per joint (0: not watched); empty: the model's URDF velocity limits.
  VecJ joint_speed;
  double sensor_rate = 416;           // Hz, the force sensor's nominal rate
  double sensor_timeout_periods = 5;  // sensor periods without an accepted set before a stop
  /// s without a new resolver sample before a stop: 2 cycles at 300 Hz, the same time at any rate.
  double resolver_timeout_s = 2.0 / 300;
  /// The hold at a stop (stop_hold.hpp, run by the control stack): its joint PD is sized on each
  /// joint's effective inertia I_j = 1/(D^-1)_jj where the run starts
  /// (control::effectiveJointInertia): kp = w^2 I_j, kd = 2 w I_j, critically damped at
  /// w = hold.omega, so it is as stiff on a heavy shoulder as on a light wrist and kd T / I_j =
  /// 2 w T (0.13 at 300 Hz) stays far inside the sampled stability limit on any arm.
  /// hold.unload_force is what a force or speed stop unloads to.
  HoldConfig hold;
};

/// The singular-Jacobian stop's band: rcond ((sigma_min / sigma_max)^2 of the task Jacobian)
/// below 1e-4, i.e. sigma_min / sigma_max below 0.01: the DD Arm II's wrist within 0.01 rad
/// (0.57 deg) of alignment. The band must be wide enough that a sampled loop cannot step over it:
/// a wrist crossing q5 = 0 at w rad/s moves w T per cycle, and a band of +-0.01 rad has a sample
/// in it for any w below 6 rad/s at 300 Hz (the joint speed limits stop the arm first). The
/// factorization's own threshold (kSingularRcond, 1e-8: +-1e-4 rad) is where the inverse
/// kinematics must be damped, not where the arm must stop: as a stop it was stepped over by any
/// wrist faster than 0.06 rad/s whose samples happened to straddle it (issue 18: the +ry turn of
/// Teleop.TurningIntoTheWristSingularityStops passed q5 = 0 unstopped with rx/ry Kp 60).
inline constexpr double kSingularStopRcond = 1e-4;

struct SafetyInput {
  VecJ q, qd;                      // joint angles and velocities
  Vec6 f_m;                        // measured force, task frame
  Vec6 xd;                         // tool twist, task frame
  bool singular = false;           // rcond below kSingularStopRcond (or not finite)
  std::uint64_t sensor_sets = 0;   // strain-gauge sets accepted so far
  std::uint64_t resolver_seq = 0;  // sequence number of the joint reading
  bool resolver_finite = true;     // the joint reading was finite
};

class SafetyFilter {
 public:
  /// Validates and takes the limits: `lim.torque_limit` one finite value > 0 per joint of
  /// `model`; `lim.joint_speed` empty (then the model's URDF velocity limits) or one finite value
  /// >= 0 per joint; max_force, max_speed, torque_rate, sensor_rate, sensor_timeout_periods,
  /// hold.omega, hold.unload_tau and hold.brake_periods finite and > 0; max_turn and
  /// hold.unload_force finite and >= 0; resolver_timeout_s finite and > 0; `dt` > 0. Returns the
  /// problem in one line ("" when valid); an invalid configuration changes nothing.
  std::string configure(const ArmModel* model, const SafetyLimits& lim, double dt);
  /// Starts a run: the torque-rate limit continues from `tau_now`; the watchdogs start afresh
  /// (their first cycle takes the present counters).
  void reset(const VecJ& tau_now) {
    last_ = tau_now;
    reason_ = SafetyReason::kNone;
    primed_ = false;
  }
  /// Filters `tau` in place: a stop found now sends the torque sent last instead; the hold's
  /// torque (while stopped) and the strategy's pass through the rate and torque limits.
  /// Returns the stop reason (kNone while running normally).
  SafetyReason apply(const SafetyInput& in, VecJ& tau) noexcept;
  /// Forces a stop (watchdog, operator); the control stack's hold takes over at the next cycle.
  void trip(SafetyReason r) noexcept {
    if (reason_ == SafetyReason::kNone) reason_ = r;
  }
  /// Ends a stop (the operator's "clear stop"); the torque-rate limit continues from the hold's
  /// torque, so the hand-over is bumpless. The watchdogs keep counting: a sensor that is still
  /// silent stops the arm again one timeout later.
  void clear() noexcept { reason_ = SafetyReason::kNone; }
  bool stopped() const { return reason_ != SafetyReason::kNone; }
  SafetyReason reason() const { return reason_; }
  const SafetyLimits& limits() const { return lim_; }
  /// s since the newest accepted strain-gauge set (controller clock).
  double sensorAge() const { return sensor_age_; }
  /// The newest accepted strain-gauge set is within the sensor watchdog's timeout.
  bool sensorFresh() const {
    return sensor_age_ <= lim_.sensor_timeout_periods / lim_.sensor_rate + 1e-9;
  }

 private:
  SafetyReason check(const SafetyInput& in, const VecJ& tau) noexcept;
  const ArmModel* model_ = nullptr;
  SafetyLimits lim_;
  double dt_ = 1.0 / 300;
  VecJ last_;
  SafetyReason reason_ = SafetyReason::kNone;
  // Watchdogs.
  bool primed_ = false;
  std::uint64_t sensor_sets_ = 0, resolver_seq_ = 0;
  double sensor_age_ = 0;
  int resolver_stale_ = 0;
};

}  // namespace forcelab::control
