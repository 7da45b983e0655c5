#include "app/sweep/prepare.hpp"

#include "app/config/scenario.hpp"
#include "control/model/types.hpp"

namespace forcelab::app::sweep {

std::optional<Prepared> prepareSweep(const std::string& spec_path,
                                     const std::vector<std::string>& sets,
                                     const std::string& asset_dir, ConfigError& err) {
  std::optional<Spec> spec = parseSpec(spec_path, asset_dir, err);
  if (!spec) return std::nullopt;
  Prepared p;
  p.spec = std::move(*spec);
  if (!addOverrides(p.spec.fixed, sets, err)) return std::nullopt;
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
  if (std::optional<ConfigError> e = axisNoneAccepts(p.spec, p.base_text, asset_dir)) {
    err = *e;
    return std::nullopt;
  }
  return p;
}

}  // namespace forcelab::app::sweep
