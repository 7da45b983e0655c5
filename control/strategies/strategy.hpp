// One interface for every strategy of the paper, with ros2_control's life cycle:
//   configure(params)     validated values (validation is the parser's and the registry's job,
//                         never update's); may allocate; never in the control cycle.
//   setParams(params)     a live gain change (already validated); real-time safe, bumpless where
//                         the law permits (an integral keeps its contribution).
//   reset(state, data)    activation: a bumpless start from the present, integrators and filters
//                         take the values that reproduce the torque the arm already gets.
//   update(state, data)   real-time safe: no allocation, no lock, no throw, no I/O.
// A strategy's configuration is its gains struct (replaced whole by setParams); its state
// (integrators, phase clocks) lives in the strategy object beside it, and the cycle's measured
// and commanded quantities come in each call (CycleState, ArmData), so a strategy keeps nothing
// of the arm's that the cycle does not hand it.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "control/model/arm_model.hpp"
#include "control/model/paper_signals.hpp"
#include "control/model/types.hpp"
#include "control/strategies/params.hpp"

namespace forcelab::control {

/// Everything the cycle knows when it calls a strategy, besides the cycle's ArmData (kinematics,
/// the task Jacobian and its factorization, gravity: computed once by the stack for this q). All
/// task-space quantities are in the task frame, at the tool point.
struct CycleState {
  double t = 0, dt = 0;          // s
  VecJ q, qd;                    // rad (resolvers), rad/s by n-cycle differencing (eq. 27)
  Iso3 pose = Iso3::Identity();  // task <- tool
  PaperSignals sig;              // RefForc, MezForc, Filter_Forc, Fdot, MezXVel, MezP, SHybrid
  // Commands (from the interpolator, task frame)
  Iso3 pose_c = Iso3::Identity();  // commanded tool pose
  Vec6 x_c = Vec6::Zero();         // RefP: commanded position and rotation vector
  Vec6 xd_c = Vec6::Zero();        // commanded velocity
  Vec6 xdd_c = Vec6::Zero();       // commanded acceleration (artificial-force feedforward)
  VecJ q_c, qd_c, qdd_c;           // joint-space commands
  bool contact_event = false;      // first cycle of a position->force switch (impact start)
  VecJ tau_last;                   // joint torques commanded in the previous cycle
  Mat3 R = Mat3::Identity();       // task <- world rotation
  const ArmModel* model = nullptr;
  /// The largest damping per unit inertia (1/s) the free-axis law injects into one mode of the
  /// arm (free_axis.hpp); the control stack sets it from the period and eq. 27's windows. 0: none.
  double mode_damping_limit = 0;
  /// Ticks of the interpolator process (rates.interpolator, the paper's 150 Hz) so far, counted
  /// by the control stack from 1. What a law refreshes at that rate (the free-axis damping
  /// limit's modal analysis) it refreshes when this changes; 0, a state no stack drives (the
  /// tests' benches), refreshes it every call.
  std::uint64_t interp_tick = 0;
};

inline constexpr int kMaxInternals = 4;
/// Values of a strategy's internal signals (integrator, phase...) for the plots; names in the
/// registry entry.
using InternalValues = std::array<double, kMaxInternals>;

class Strategy {
 public:
  virtual ~Strategy() = default;
  /// Takes validated values (indexed like the spec list) for an arm of `model.nj` joints. Must
  /// not fail; may allocate. The default suits a law whose whole configuration is its gains.
  virtual void configure(const ParamValues& p, const ArmModel& /*model*/) { setParams(p); }
  virtual void setParams(const ParamValues& p) noexcept = 0;
  virtual void reset(const CycleState& s, ArmData& d) noexcept = 0;
  /// Writes joint torques (sized for the arm). Real-time safe.
  virtual void update(const CycleState& s, ArmData& d, VecJ& tau) noexcept = 0;
  /// The law's internal signals, named by StrategyInfo::internals.
  virtual void internals(InternalValues& /*out*/) const noexcept {}
  /// The pole (rad/s) of the force filter the law uses, when the law has one as a gain (eq. 5's
  /// a): the stack's Filter_Forc then follows it, so the plots show what the law uses. 0: none.
  virtual double forceFilterPole() const noexcept { return 0; }
};

/// Marks the strategies that run in the hybrid position/force framework (they use the switch).
class HybridStrategy : public Strategy {};
/// Marks the joint-space strategies (the stack resolves their joint commands).
class JointSpaceStrategy : public Strategy {};

/// A strategy whose configuration is one gains struct, read from the law's table. `Base` is
/// Strategy, HybridStrategy or JointSpaceStrategy; `Derived` has `static constexpr kGains`.
template <class Derived, class G, class Base = Strategy>
class Tuned : public Base {
 public:
  using Gains = G;
  void setParams(const ParamValues& p) noexcept final {
    const G old = g_;
    readGains(Derived::kGains, p, g_);
    gainsChanged(old);
  }
  const G& gains() const noexcept { return g_; }

 protected:
  /// After a (live) change: keep integrator contributions continuous here.
  virtual void gainsChanged(const G& /*old*/) noexcept {}
  G g_{};
};

/// Keeps an integral term's contribution K * integ unchanged when its gain changes from `old_k`
/// to `new_k` (a bumpless gain change). The one rule for every integrator: where the new gain is
/// zero the integrator restarts from zero (its contribution is zero either way, and a stale state
/// must not return with the gain).
template <class V>
void rescaleIntegral(V& integ, const V& old_k, const V& new_k) noexcept {
  for (int i = 0; i < static_cast<int>(integ.size()); ++i)
    integ[i] = new_k[i] != 0 ? integ[i] * old_k[i] / new_k[i] : 0.0;
}

/// One registry entry per strategy (made from the strategy's type: see registry.cpp).
struct StrategyInfo {
  std::string_view type;      // contract name: proportional, integral, ...
  std::string_view equation;  // "1", "20/21", ...
  std::string_view title;
  std::string_view law;                     // the control law in one line
  bool hybrid = false;                      // uses the hybrid selection (derived from the type)
  bool joint_space = false;                 // joint-space commands (derived from the type)
  std::vector<ParamSpec> params;            // from the law's gains table
  std::vector<std::string_view> internals;  // names of the internal signals
  /// The paper's Figure 3 routine that computes this law's whole cycle on the MC3200, and its
  /// time (us); empty and -1 where the paper has none.
  std::string_view paper_routine;
  double paper_us = -1;
  std::unique_ptr<Strategy> (*make)() = nullptr;
};

/// The most strategies the registry may hold: the run's fixed tables (which laws have run, the
/// log's controller column, a byte) are sized by it; registry.cpp checks the count at compile time.
inline constexpr int kMaxStrategies = 32;
static_assert(kMaxStrategies <= 256, "a strategy's index is stored in one byte");
static_assert(kMaxParams <= 256, "a gain's index is stored in one byte");

/// Every strategy, in the order of the paper.
const std::vector<StrategyInfo>& strategies();
/// nullptr when unknown.
const StrategyInfo* findStrategy(std::string_view type);
/// Index in strategies(), or -1.
int strategyIndex(std::string_view type);
/// Index of `name` in info.params, or -1.
int paramIndex(const StrategyInfo& info, std::string_view name);
/// Defaults of every parameter on an arm of `joints` joints (`joint_inertia`: see defaultValue).
ParamValues defaultParams(const StrategyInfo& info, int joints,
                          const VecJ* joint_inertia = nullptr);
/// Checks `p` against `info` on an arm of `joints` joints: one value set per parameter, each of
/// its size and within its range. Returns the first problem, "NAME: found X; allowed Y" ("" when
/// valid). Allocates: for configure time.
std::string validateParams(const StrategyInfo& info, const ParamValues& p, int joints);
/// The same check, without the message: real-time safe (a live gain change in the cycle).
bool paramsValid(const StrategyInfo& info, const ParamValues& p, int joints) noexcept;
/// Builds and configures a strategy after validateParams (allocates: call outside the control
/// cycle). nullptr with `err` when `p` is not valid for `info` on `model`.
std::unique_ptr<Strategy> makeStrategy(const StrategyInfo& info, const ParamValues& p,
                                       const ArmModel& model, std::string& err);

}  // namespace forcelab::control
