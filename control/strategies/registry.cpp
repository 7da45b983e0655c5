// The registry: one line per strategy, in the paper's order. Everything in an entry comes from the
// strategy's type: its names, its gains table (the single source for the scenario parser,
// --list-controllers and the gains panel), its internal signals, and its flags (hybrid: it runs in
// the hybrid framework; joint_space: it takes joint-space commands).
//
// Adding a strategy: write one header (the law and its gains table; a .cpp beside it if it has
// one), add one line below, a scenario in assets/scenarios/ and a test.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/strategies/cartesian_pd.hpp"
#include "control/strategies/impact.hpp"
#include "control/strategies/impedance.hpp"
#include "control/strategies/impedance_ss.hpp"
#include "control/strategies/integral.hpp"
#include "control/strategies/joint_computed_torque.hpp"
#include "control/strategies/joint_pid.hpp"
#include "control/strategies/lowpass2.hpp"
#include "control/strategies/pd.hpp"
#include "control/strategies/pd_filtered.hpp"
#include "control/strategies/pi.hpp"
#include "control/strategies/proportional.hpp"
#include "control/strategies/resolved_accel.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::control {

namespace {

template <class S>
StrategyInfo entry() {
  static_assert(S::kGains.size() <= kMaxParams, "more gains than ParamValues holds");
  static_assert(S::kInternals.size() <= kMaxInternals, "more internals than a frame holds");
  StrategyInfo i;
  i.type = S::kType;
  i.equation = S::kEquation;
  i.title = S::kTitle;
  i.law = S::kLaw;
  i.hybrid = std::is_base_of_v<HybridStrategy, S>;
  i.joint_space = std::is_base_of_v<JointSpaceStrategy, S>;
  for (const auto& f : S::kGains) i.params.push_back(f.spec);
  i.internals.assign(S::kInternals.begin(), S::kInternals.end());
  if constexpr (requires { S::kPaperRoutine; }) {
    i.paper_routine = S::kPaperRoutine;
    i.paper_us = S::kPaperUs;
  }
  i.make = []() -> std::unique_ptr<Strategy> { return std::make_unique<S>(); };
  return i;
}

template <class... S>
std::vector<StrategyInfo> entries() {
  static_assert(sizeof...(S) <= static_cast<std::size_t>(kMaxStrategies),
                "more strategies than kMaxStrategies: raise it (and check its static_asserts)");
  return {entry<S>()...};
}

std::vector<StrategyInfo> build() {
  return entries<Proportional,          // eq. 1
                 Integral,              // eq. 2
                 Pi,                    // eq. 3
                 Pd,                    // eq. 4
                 PdFiltered,            // eq. 5
                 Lowpass2,              // eq. 6
                 ImpedanceFull,         // eq. 20/21
                 ImpedanceSteadyState,  // eq. 22
                 JointPid,              // eq. 23
                 JointComputedTorque,   // eq. 24
                 CartesianPd,           // eq. 25
                 ResolvedAccel,         // eq. 26
                 Impact>();             // sec. 6.5
}

}  // namespace

const std::vector<StrategyInfo>& strategies() {
  static const std::vector<StrategyInfo> v = build();
  return v;
}

const StrategyInfo* findStrategy(std::string_view type) {
  for (const auto& s : strategies()) {
    if (s.type == type) return &s;
  }
  return nullptr;
}

int strategyIndex(std::string_view type) {
  const auto& all = strategies();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i].type == type) return static_cast<int>(i);
  return -1;
}

int paramIndex(const StrategyInfo& info, std::string_view name) {
  for (std::size_t i = 0; i < info.params.size(); ++i) {
    if (info.params[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

GainValue defaultValue(const ParamSpec& spec, int joints, const VecJ* joint_inertia) {
  const int n = spec.size(joints);
  GainValue v(n);
  for (int k = 0; k < n; ++k) {
    double x = spec.def[static_cast<std::size_t>(std::min(k, kMaxJoints - 1))];
    if (spec.scale == GainScale::kJointInertia && joint_inertia != nullptr &&
        k < joint_inertia->size() && std::isfinite((*joint_inertia)[k]))
      x *= (*joint_inertia)[k];
    v[k] = std::clamp(x, spec.min, spec.max);
  }
  return v;
}

ParamValues defaultParams(const StrategyInfo& info, int joints, const VecJ* joint_inertia) {
  ParamValues p;
  p.n = static_cast<int>(info.params.size());
  for (int i = 0; i < p.n; ++i)
    p.v[static_cast<std::size_t>(i)] =
        defaultValue(info.params[static_cast<std::size_t>(i)], joints, joint_inertia);
  return p;
}

GainValue scalarFill(const ParamSpec& spec, const GainValue& base, double x) {
  GainValue v = base;
  if (spec.splitUnits()) {
    v.head<3>().setConstant(x);
  } else {
    v.setConstant(x);
  }
  return v;
}

bool validateParam(const ParamSpec& spec, const GainValue& value, int joints, std::string& msg) {
  const int n = spec.size(joints);
  if (value.size() != n) {
    msg = "found " + std::to_string(value.size()) + " values; allowed " + std::to_string(n);
    return false;
  }
  for (int i = 0; i < n; ++i) {
    const double x = value[i];
    if (!std::isfinite(x) || x < spec.min || x > spec.max) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "found %g; allowed a number in [%g, %g]%s%.*s", x, spec.min,
                    spec.max, spec.unit.empty() ? "" : " ", static_cast<int>(spec.unit.size()),
                    spec.unit.data());
      msg = buf;
      return false;
    }
  }
  return true;
}

std::string validateParams(const StrategyInfo& info, const ParamValues& p, int joints) {
  if (p.n != static_cast<int>(info.params.size()))
    return std::string(info.type) + ": found " + std::to_string(p.n) + " gains; allowed " +
           std::to_string(info.params.size());
  std::string msg;
  for (std::size_t i = 0; i < info.params.size(); ++i)
    if (!validateParam(info.params[i], p.v[i], joints, msg))
      return std::string(info.type) + " gain " + std::string(info.params[i].name) + ": " + msg;
  return {};
}

bool paramsValid(const StrategyInfo& info, const ParamValues& p, int joints) noexcept {
  if (p.n != static_cast<int>(info.params.size())) return false;
  for (std::size_t i = 0; i < info.params.size(); ++i) {
    const ParamSpec& spec = info.params[i];
    const GainValue& v = p.v[i];
    if (v.size() != spec.size(joints)) return false;
    for (int k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k]) || v[k] < spec.min || v[k] > spec.max) return false;
  }
  return true;
}

std::unique_ptr<Strategy> makeStrategy(const StrategyInfo& info, const ParamValues& p,
                                       const ArmModel& model, std::string& err) {
  err = validateParams(info, p, model.nj);
  if (!err.empty()) return nullptr;
  std::unique_ptr<Strategy> s = info.make();
  s->configure(p, model);
  return s;
}

}  // namespace forcelab::control
