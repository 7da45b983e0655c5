// The hold at a safety stop: a control law like the others (libfranka's reflexes and a UR
// protective stop are the references), chosen by the stop's reason, run by the control stack in
// place of the strategy from the cycle after the stop until the operator clears it. While it runs
// the stack freezes the interpolator, the hybrid switch, the commands and the strategy (its
// integrators keep their values); only the hold computes torques, and the safety filter's torque
// rate and torque limits still apply to them.
//
// Every hold starts from the load: tau_0, the torque sent in the cycle before the stop (the
// filter sends it again in the stop's own cycle), is what held the arm where it was, pressing the
// force it pressed, with an inaccurate actuator too: it is the torque the controller found it
// needed, not a model's estimate. So the hold is entered bumplessly, and:
//
//   kHold (operator stop, overrun watchdog, force sensor watchdog, non-finite command, singular
//       Jacobian): tau = tau_0 + (g(q) - g(q_0)) + kp (q_0 - q) - kd qd, the load corrected for
//       gravity's change as the arm moves and a joint PD on the pose at the stop, kp = w^2 I_j,
//       kd = 2 w I_j (critically damped at w = omega on each joint's effective inertia). It uses
//       the resolvers and the model's gravity only: never the force sensor (dead in a sensor stop)
//       nor the task Jacobian (ill-conditioned in a singularity stop). In steady contact the load
//       keeps the force and the PD the pose.
//   kHoldBlind (resolver watchdog): the joint readings are frozen or not finite, so a PD or a
//       gravity correction would act on stale angles; tau = tau_0, the load alone. In contact the
//       surface and the load stay in the equilibrium the arm stopped in; in free air the load is
//       the gravity torque of that pose.
//   kBrakeUnload (measured force limit, tool speed, tool angular speed, joint speed): the arm was
//       pressing too hard or moving too fast. It first brakes for brake_periods / w s on tau_0,
//       gravity's change and the joint damping alone (no stiffness: a fast arm comes to rest along
//       its path instead of being pulled back to where the limit tripped). Then:
//       - where the measured force at the stop exceeded unload_force, it unloads along the task
//         axis a (x, y or z) that carried most of it: integral force control (the paper's eq. 2
//         with its feedforward, the law that "prevents the manipulator from reacting faster than
//         the environment ... and thereby losing contact") on a with a reference that falls from
//         the force at the stop f_0 to unload_force f_u as a critically damped step response,
//         f_u + (f_0 - f_u) (1 + t/tau) e^(-t/tau) with tau = unload_tau: it leaves f_0 with no
//         step in its slope and slows down as it nears f_u (its rate is about 1/tau of what is
//         left), so the force's lag behind it cannot carry the tool off the surface; and
//         Cartesian PD (eq. 25) on the other axes at the pose where the braking ended, with the
//         integral law's default gains for the arm. It starts from the hold's torque (the law's
//         own bumpless reset, and its free axes offset to carry their share of the load), and
//         then holds unload_force. Should the measured force on a fall below unload_force / 2 on
//         3 consecutive sensor sets (contact gone, or a stop on the tool's inertial force in free
//         air), a goes to position control too: the tool is held where it is, never pushed.
//       - otherwise it holds the pose where the braking ended as kHold does.
#pragma once

#include <memory>

#include "control/model/arm_model.hpp"
#include "control/model/types.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::control {

enum class SafetyReason : std::uint8_t;

enum class StopReaction : std::uint8_t { kHold, kHoldBlind, kBrakeUnload };
/// The reaction to a stop's reason (the table above).
StopReaction stopReaction(SafetyReason r) noexcept;

struct HoldConfig {
  double omega = 20;           // rad/s, the joint PD's natural frequency on each joint's inertia
  double unload_force = 2;     // N, what a force or speed stop unloads to
  double unload_tau = 0.15;    // s, the unload reference's critically damped approach
  double brake_periods = 2.5;  // brake for brake_periods / omega s (joint speeds down to e^-5)
};

class StopHold {
 public:
  /// Sizes the hold for `model` (may allocate: the unload law is built here).
  void configure(const ArmModel& model, double dt, const HoldConfig& c);
  /// Sizes the joint PD on the joints' effective inertias (kp = w^2 I_j, kd = 2 w I_j) and gives
  /// the unload law its defaults for this arm (ControlStack::start: may allocate).
  void setInertia(const VecJ& joint_inertia);
  /// Starts holding for `reason` from the present cycle (s.tau_last is the load). `sensor_fresh`:
  /// the force sensor's newest set is within the watchdog's timeout.
  void enter(SafetyReason reason, const CycleState& s, ArmData& d, bool sensor_fresh) noexcept;
  /// The hold's torque this cycle (the safety filter limits it). Real-time safe.
  void update(const CycleState& s, ArmData& d, bool sensor_fresh, VecJ& tau) noexcept;

  StopReaction reaction() const noexcept { return reaction_; }
  const HoldConfig& config() const noexcept { return cfg_; }
  const VecJ& kp() const noexcept { return kp_; }  // N m/rad
  const VecJ& kd() const noexcept { return kd_; }  // N m s/rad
  /// The joint pose the PD holds (follows the arm while braking).
  const VecJ& setPoint() const noexcept { return q_set_; }
  bool braking() const noexcept { return phase_ == Phase::kBrake; }
  /// The unload's axis (0..2), or -1 when the hold does not unload.
  int unloadAxis() const noexcept { return axis_; }
  /// The unload is on: its law holds the force on unloadAxis() (false before it starts, after a
  /// contact loss released the axis, and in every hold that does not unload).
  bool unloading() const noexcept { return phase_ == Phase::kUnload && force_on_; }
  /// N: the force the unload aims at now (on unloadAxis(), pressing positive).
  double unloadTarget() const noexcept { return f_target_; }
  /// s since the hold started.
  double elapsed() const noexcept { return t_; }

 private:
  enum class Phase : std::uint8_t { kJoint, kBrake, kUnload };
  void jointHold(const CycleState& s, const ArmData& d, VecJ& tau) const noexcept;
  void startUnload(const CycleState& s, ArmData& d) noexcept;

  HoldConfig cfg_;
  double dt_ = 1.0 / 300;
  int nj_ = 0;
  StopReaction reaction_ = StopReaction::kHold;
  Phase phase_ = Phase::kJoint;
  VecJ kp_, kd_, tau0_, g0_, q_set_;
  double t_ = 0;
  // The unload: the registry's integral law (built in setInertia, outside the cycle).
  std::unique_ptr<Strategy> law_;
  CycleState ls_;  // the law's view of the cycle: its own commands on the present measurements
  int axis_ = -1;
  double sign_ = 1, f0_ = 0, f_target_ = 0;
  bool force_on_ = false;
  int below_ = 0;  // consecutive fresh sensor sets below unload_force / 2
};

}  // namespace forcelab::control
