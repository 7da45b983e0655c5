#include "app/sweep/prepare.hpp"

#include "app/config/scenario.hpp"
#include "control/model/types.hpp"

namespace forcelab::app::sweep {

namespace {

/// The first axis none of whose values the scenario accepts, as the spec's error (nullopt: none).
std::optional<ConfigError> axisWithoutValidValue(const Prepared& p, const ParseOptions& fixed,
                                                 const std::string& asset_dir) {
  const Spec& spec = p.spec;
  for (std::size_t k = 0; k < spec.axes.size(); ++k) {
    const Axis& axis = spec.axes[k];
    std::string first;
    bool any_ok = false;
    for (const std::string& v : axis.values) {
      ParseOptions po = fixed;
      int mine = -1;
      for (std::size_t j = 0; j < spec.axes.size(); ++j) {
        if (j == k) mine = static_cast<int>(po.overrides.size());
        po.overrides.push_back(makeOverride(spec.axes[j].key, j == k ? v : spec.axes[j].values[0]));
      }
      ScenarioError e;
      if (parseScenarioText(p.base_text, spec.scenario_path, asset_dir, e, po) ||
          overrideFor(po, e.key) != mine) {
        any_ok = true;
        break;
      }
      if (first.empty()) first = e.str();
    }
    if (any_ok) continue;
    ConfigError ae;
    ae.file = spec.file;
    ae.line = axis.line;
    ae.key = "axes." + axis.key;
    ae.message = "found no value the scenario accepts (" + first +
                 "); allowed a scenario key and values valid for it";
    return ae;
  }
  return std::nullopt;
}

}  // namespace

std::optional<Prepared> prepareSweep(const std::string& spec_path, std::vector<Override> fixed,
                                     const std::string& asset_dir, ConfigError& err) {
  std::optional<Spec> spec = parseSpec(spec_path, asset_dir, err);
  if (!spec) return std::nullopt;
  Prepared p;
  p.spec = std::move(*spec);
  p.spec.fixed = std::move(fixed);
  std::optional<std::string> base_text =
      readConfigFile(p.spec.scenario_path, kMaxScenarioBytes, "scenario", err);
  if (!base_text) return std::nullopt;
  p.base_text = std::move(*base_text);
  ParseOptions po;
  po.overrides = p.spec.fixed;
  // The points read their expectations only when the sweep classifies by them (Runner::run).
  if (!p.spec.by_expectations) po.overrides.push_back(dropExpectations());
  const std::optional<Scenario> base =
      parseScenarioText(p.base_text, p.spec.scenario_path, asset_dir, err, po);
  if (!base) return std::nullopt;
  if (p.spec.by_expectations && base->expect.empty()) {
    err = ConfigError{};
    err.file = p.spec.file;
    err.line = p.spec.classify_line;
    err.key = "classify";
    err.message = "found expectations, but the base scenario " + p.spec.scenario_path +
                  " has no expect: block; allowed metrics, or a base scenario with expectations";
    return std::nullopt;
  }
  p.spec.expectations = base->expect.size();
  for (int a = 0; a < control::kAxes; ++a)
    if (base->hybrid.force_axes[static_cast<std::size_t>(a)]) p.metric_axes.push_back(a);
  if (std::optional<ConfigError> e = axisWithoutValidValue(p, po, asset_dir)) {
    err = *e;
    return std::nullopt;
  }
  return p;
}

}  // namespace forcelab::app::sweep
