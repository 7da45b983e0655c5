// The controller side of one control cycle, as it would run on a real arm: sensor processing
// (sgtoft, filters, eq. 27 velocity), kinematics (fkjij), gravity, the 150 Hz joystick
// interpolator and hybrid switch, the active strategy and the safety filter. Sees only joint
// angles, strain-gauge sets and the model. configure() may allocate; everything else is real-time
// safe (no allocation, lock, throw or I/O).
//
// One ArmData a cycle: sense() computes the kinematics, the task Jacobian with its factorization
// and gravity once, and every law and the safety filter use that same ArmData.
#pragma once

#include <chrono>
#include <memory>

#include "control/model/arm_model.hpp"
#include "control/model/paper_signals.hpp"
#include "control/sensing/filters.hpp"
#include "control/sensing/force_sensor_port.hpp"
#include "control/stack/hybrid_switch.hpp"
#include "control/stack/interpolator.hpp"
#include "control/stack/safety_filter.hpp"
#include "control/stack/stop_hold.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::control {

/// What a full deflection commands (a scenario's `teleop` keys): tool speed and turn rate on
/// position-controlled axes, force and torque on force-controlled ones.
struct TeleopScale {
  double max_speed = 0.2;  // m/s
  double max_turn = 0.5;   // rad/s
  double max_force = 20;   // N
  double max_torque = 2;   // N m
};

struct StackConfig {
  double control_rate = 300, interpolator_rate = 150, joystick_rate = 30;  // Hz
  FilterSettings filters;
  HybridSettings hybrid;
  int drop = 4;  // ignore one of every `drop` strain-gauge sets (0: none)
  TeleopScale teleop;
  SafetyLimits safety;
  Iso3 world_to_task = Iso3::Identity();
  AxisSet axes = kAllAxes;  // task axes the arm can control (fewer than six joints: a subset)
  int bias_sets = 8;        // sets averaged for the start-up bias (arm at rest in free space)
};

/// Everything the cycle produced, for the log, the plots and the actuators.
struct CycleResult {
  VecJ tau;  // to the motors (after the safety filter)
  SafetyReason safety = SafetyReason::kNone;
  unsigned to_force_mask = 0;  // axes that switched to force this cycle
};

/// The routines of one cycle, timed each cycle (the paper's Figure 3, live).
enum class Routine : int {
  kSgtoft,
  kVelocity,
  kFkjij,
  kGravcomp,
  kInterpolator,
  kLaw,
  kSafety,
  kCycle,
  kCount
};
inline constexpr int kRoutines = static_cast<int>(Routine::kCount);
inline constexpr std::array<const char*, kRoutines> kRoutineNames = {
    "sgtoft", "eq. 27 velocity", "fkjij",      "gravcomp", "150 Hz process",
    "law",    "to320s (safety)", "whole cycle"};
/// The paper's Figure 3 (MC3200) time of each routine, us; -1 where it lists none (the whole
/// cycle's counterpart depends on the law: StrategyInfo::paper_us).
inline constexpr std::array<double, kRoutines> kRoutinePaperUs = {60, -1, 151, 130, -1, -1, 48, -1};
using RoutineTimes = std::array<float, kRoutines>;  // us

class ControlStack {
 public:
  /// Validates and sizes everything. Returns an empty string when valid.
  std::string configure(const ArmModel* model, const StackConfig& cfg);

  /// Starts a run: zeroes the sensor bias from the first sets and takes the present pose as
  /// command (bumpless). `q` are the present joint angles; `gauges` a set taken at rest.
  void start(double t, const VecJ& q, const StrainGaugeSet* gauges);

  /// Installs a configured strategy (built outside the control thread); returns the old one to be
  /// destroyed outside it. The new strategy is reset from the present state (bumpless).
  std::unique_ptr<Strategy> swapStrategy(std::unique_ptr<Strategy> s, const StrategyInfo* info,
                                         const ParamValues& p) noexcept;
  /// A live gain change: applied when `p` is valid for the running strategy on this arm
  /// (control::paramsValid: sizes, finiteness, ranges; no allocation), else refused with nothing
  /// changed. Returns whether it was applied. Requests are validated where they are made; this
  /// is the last guard before the law.
  bool setParams(const ParamValues& p) noexcept;
  void setBidirectional(bool b) noexcept { hybrid_.setBidirectional(b); }
  /// New switching thresholds (N); ignored unless to_force > from_force >= 0.
  void setThresholds(double to_force, double from_force) noexcept {
    if (to_force > from_force && from_force >= 0) hybrid_.setThresholds(to_force, from_force);
  }
  /// Re-zeroes the force sensor bias with the newest set (at the present pose).
  void zeroSensor() noexcept;
  /// A joystick reader sample (deflections after the dead zone), at the reader rate.
  void pushDeflection(const Vec6& d) noexcept { interp_.push(d); }
  /// Stops the arm (operator, watchdog): the hold takes over at the next cycle.
  void tripSafety(SafetyReason r) noexcept { safety_.trip(r); }
  /// Clears a safety stop: the running strategy takes over from the held state. The commands
  /// start at the present pose, offset where the law needs it to carry the hold's load
  /// (Strategy::restOffset), the strategy restarts from the hold's torque (bumpless, as after a
  /// switch), and the interpolator goes on from the command it froze at to the present stick.
  void clearStop() noexcept;

  ForceSensorPort& sensor() { return port_; }
  const ForceSensorPort& sensor() const { return port_; }

  /// One control cycle on a resolver sample. A sample that is not finite never reaches the
  /// kinematics (the cycle keeps the last finite angles) and stops the arm (resolver watchdog), as
  /// does a sample whose sequence number stops advancing. During a stop only the sensing and the
  /// hold run: the interpolator, the hybrid switch, the commands (RefForc, RefP, the joint
  /// commands) and the strategy are frozen, so a stick held during the stop moves nothing.
  const CycleResult& cycle(double t, const ResolverSample& joints) noexcept;

  const CycleState& state() const { return state_; }
  const PaperSignals& signals() const { return state_.sig; }
  const CycleResult& result() const { return result_; }
  const StrategyInfo* info() const { return info_; }
  const ParamValues& params() const { return params_; }
  const Strategy* strategy() const { return strategy_.get(); }
  const HybridSwitch& hybrid() const { return hybrid_; }
  const Interpolator& interpolator() const { return interp_; }
  const SafetyFilter& safety() const { return safety_; }
  /// The hold that runs in place of the strategy while the arm is stopped.
  const StopHold& hold() const { return hold_; }
  const StackConfig& config() const { return cfg_; }
  const ArmData& data() const { return data_; }
  const GaugeVec& bias() const { return bias_; }
  /// Wall time of each routine in the last cycle, us (indexed by Routine).
  const RoutineTimes& routineUs() const { return routine_us_; }

 private:
  /// The sensing routines from `t0` (the cycle's start); returns the clock at their end.
  std::chrono::steady_clock::time_point sense(double t, const VecJ& q,
                                              std::chrono::steady_clock::time_point t0) noexcept;
  void interpolatorProcess() noexcept;
  /// Integrates the commanded pose and joint commands one cycle (not during a stop).
  void integrateCommands() noexcept;
  void followFilterPole() noexcept;

  const ArmModel* model_ = nullptr;
  StackConfig cfg_;
  ArmData data_;
  CycleState state_;
  CycleResult result_;
  VelocityAverager vel_;
  LowPass lp_;
  Derivative deriv_;
  HybridSwitch hybrid_;
  Interpolator interp_;
  SafetyFilter safety_;
  StopHold hold_;
  bool holding_ = false;  // the hold has been entered for the present stop
  ForceSensorPort port_;
  GaugeVec bias_ = GaugeVec::Zero();
  std::unique_ptr<Strategy> strategy_;
  const StrategyInfo* info_ = nullptr;
  ParamValues params_;
  double dt_ = 1.0 / 300, next_interp_t_ = 0, interp_period_ = 1.0 / 150;
  Vec6 deflection_ = Vec6::Zero();
  Vec3 tick_xvel_ = Vec3::Zero();  // the tool's velocity (MezXVel x, y, z) at the last 150 Hz tick
  GaugeVec bias_sum_ = GaugeVec::Zero();
  int bias_count_ = 0;
  Mat3 R0_ = Mat3::Identity();  // tool orientation at start: MezP's rotations are relative to it
  RoutineTimes routine_us_{};
  std::uint64_t last_seq_ = ~std::uint64_t{0};
};

}  // namespace forcelab::control
