// The registry: one entry per strategy of the paper, in the paper's order. The parameter specs here
// are the single source for the scenario parser, --list-controllers and the gains panel.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/strat_explicit.hpp"
#include "control/strat_impact.hpp"
#include "control/strategy.hpp"
#include "control/task_math.hpp"

namespace forcelab::control {

namespace {

Vec6 all(double v) { return Vec6::Constant(v); }

template <class T>
std::unique_ptr<Strategy> makeT() {
  return std::make_unique<T>();
}

ParamSpec kff() {
  return {"Kff", "", "", all(1.0), 0, 2,
          "feedforward of the reference force (1: the paper's 'with feedforward', 0: pure law)"};
}

std::vector<StrategyInfo> build() {
  std::vector<StrategyInfo> v;
  v.push_back({"proportional", "1", "Proportional force control",
               "f = f_c + Kfp (f_c - f_m) - Kv xdot_m", true, false,
               {{"Kfp", "", "", all(0.5), -5, 100,
                 "proportional force gain (paper Fig. 14: 0.5); steady-state error "
                 "(1-s)/(1+s Kfp) of f_c for actuator scale s"},
                kvSpec(), kpSpec()},
               &makeT<ProportionalForce>});
  v.push_back({"integral", "2", "Integral force control",
               "f = Kff f_c + Kfi int(f_c - f_m) dt - Kv xdot_m", true, false,
               {{"Kfi", "1/s", "1/s", all(6.0), 0, 1000,
                 "integral force gain; stable on a stiff contact while Kv > m_eff Kfi (paper: 22.5 "
                 "with Kv 10 on the real arm's plant)"},
                kff(), kvSpec(), kpSpec()},
               &makeT<IntegralForce>});
  v.push_back({"pi", "3", "Proportional-integral force control",
               "f = Kff f_c + Kfp (f_c - f_m) + Kfi int(f_c - f_m) dt - Kv xdot_m", true, false,
               {{"Kfp", "", "", all(0.3), -5, 100, "proportional force gain"},
                {"Kfi", "1/s", "1/s", all(6.0), 0, 1000, "integral force gain"},
                kff(), kvSpec(), kpSpec()},
               &makeT<PiForce>});
  v.push_back({"pd", "4", "Proportional-derivative force control (unfiltered)",
               "f = f_c + Kfp (f_c - f_m) + Kfd d/dt(f_c - f_m) - Kv xdot_m", true, false,
               {{"Kfp", "", "", all(0.5), -5, 100, "proportional force gain (paper Fig. 11: 0.5)"},
                {"Kfd", "s", "s", all(0.002), 0, 10,
                 "derivative force gain on the raw, noisy force (paper Fig. 11: 0.01)"},
                kvSpec(), kpSpec()},
               &makeT<PdForce>});
  v.push_back({"pd_filtered", "5", "Proportional-derivative force control (filtered)",
               "F = F_c + (Kfp + Kfd s)(F_c - a/(s+a) F_m) - Kv s X_m  (a = filters.force_cutoff)",
               true, false,
               {{"Kfp", "", "", all(0.5), -5, 100, "proportional force gain (paper: 0.5)"},
                {"Kfd", "s", "s", all(0.01), 0, 10, "derivative force gain (paper: 0.01, a = 10)"},
                kvSpec(), kpSpec()},
               &makeT<PdFilteredForce>});
  v.push_back({"lowpass2", "6", "Second-order low-pass force control",
               "F = Kfp / (s (s + a)) (F_c - F_m) - Kv s X_m", true, false,
               {{"Kfp", "1/s^2", "1/s^2", all(60.0), 0, 1e5, "gain of the double-pole law"},
                {"a", "rad/s", "rad/s", all(15.0), 0, 1e4, "filter pole"},
                kvSpec(), kpSpec()},
               &makeT<Lowpass2Force>});
  v.push_back({"cartesian_pd", "25", "First-order impedance (Cartesian PD)",
               "tau = J^T (Kv (xdot_c - xdot_m) + Kp (x_c - x_m)) + g", false, false,
               {kpSpec(), kvSpec()}, &makeT<CartesianPd>});
  v.push_back({"impact", "6.5", "Impact control",
               "f = f_c + Kfp (f_c - f_m) - Kv xdot_m with Kfp < 0 for t_impact after impact, "
               "blend over t_transition, then integral control",
               true, false,
               {{"Kfp", "", "", all(-0.5), -5, 5,
                 "negative proportional gain through the impact (paper: -0.5)"},
                {"Kfi", "1/s", "1/s", all(6.0), 0, 1000, "integral gain after the transition"},
                kff(),
                {"t_impact", "s", "s", all(0.15), 0, 10, "negative-gain phase (paper: 0.15 s)"},
                {"t_transition", "s", "s", all(0.15), 0, 10, "blend into integral (paper: 0.15 s)"},
                kvSpec(), kpSpec()},
               &makeT<ImpactForce>});
  return v;
}

}  // namespace

void CartesianPd::update(const CycleState& s, Vec6& tau) noexcept {
  const Vec6 f = Kp_.cwiseProduct(poseError(s.pose_c, s.pose)) + Kv_.cwiseProduct(s.xd_c - s.xd);
  gravity(*s.model, data_, s.q);
  tau = s.J.transpose() * f + data_.g;
}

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

int paramIndex(const StrategyInfo& info, std::string_view name) {
  for (size_t i = 0; i < info.params.size(); ++i) {
    if (info.params[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

ParamValues defaultParams(const StrategyInfo& info) {
  ParamValues p;
  p.n = static_cast<int>(info.params.size());
  for (int i = 0; i < p.n; ++i) p.v[i] = info.params[i].def;
  return p;
}

bool validateParam(const ParamSpec& spec, const Vec6& value, std::string& msg) {
  for (int i = 0; i < 6; ++i) {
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

}  // namespace forcelab::control
