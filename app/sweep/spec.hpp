// A sweep specification (YAML), parsed with the validation toolkit (app/config/validate.hpp).
//
//   scenario: press.yaml        # base scenario: relative to this file, then the asset folder
//                               # (and its scenarios/ folder)
//   seeds: 3                    # a count (seeds 1..N) or a list of seeds
//   axes:                       # dotted scenario keys, as --set takes them, in this order
//     controller.gains.Kfi: {from: 1, to: 40, steps: 20}                # scale: linear (default)
//     controller.gains.Kv[2]: {from: 10, to: 1000, steps: 20, scale: log}
//     surface.stiffness: [1.0e3, 1.0e4, 1.0e5]                         # values as written
//   map: {x: controller.gains.Kfi, y: controller.gains.Kv[2], color: steady_error,
//         line: {slope: 10, intercept: 0, label: "Kv = m_eff Kfi"}}
//   classify: expectations      # or metrics (default): classes by the base's expect: block
//
// Points are numbered with the last axis varying fastest and the seed fastest of all; a point is
// a pure function of (spec, index): its scenario is the base with one --set per axis and seed.
// A generated value is written with 6 significant digits, and that text is what the run gets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/config/overrides.hpp"
#include "app/config/validate.hpp"

namespace forcelab::app::sweep {

struct Axis {
  std::string key;                  // as written (a scenario key)
  std::vector<std::string> values;  // each value's text, as written or generated
  std::vector<double> numbers;      // the values as numbers (NaN where not a number)
  bool log = false;                 // generated with scale: log
  int line = 0;
};

struct MapSpec {
  std::string x, y;                    // axis keys
  std::string color = "steady_error";  // a metric: NAME (the first force axis) or AXIS.NAME
  int x_axis = 0, y_axis = 1;          // their indices in Spec::axes
  struct Line {
    double slope = 0, intercept = 0;
    std::string label;
  };
  std::optional<Line> line;  // drawn over the cells (an analytic boundary)
};

struct Spec {
  std::string file;           // as given
  std::string text;           // the file's text (shards carry it to the merge)
  std::string scenario;       // as written
  std::string scenario_path;  // resolved (empty when not resolved: a merge)
  std::vector<std::uint64_t> seeds;
  std::vector<Axis> axes;
  MapSpec map;
  /// `classify: expectations`: points are judged by the base scenario's expectations (a point
  /// that fails one is `failed_expectation`; results.csv gets a column per expectation, its
  /// measured value). Default `metrics`: the classes of analysis::classify only.
  bool by_expectations = false;
  int classify_line = 0;
  std::size_t expectations = 0;  // the base scenario's, when by_expectations (set by the caller)
  /// --set KEY=VALUE from the command line: applied to every point before its axes.
  std::vector<Override> fixed;
  /// Points in the whole sweep (every axis value combination times every seed).
  [[nodiscard]] std::size_t points() const;
  /// The value index of each axis and the seed index of point `index`.
  void decompose(std::size_t index, std::vector<std::size_t>& value_index,
                 std::size_t& seed_index) const;
  /// Point `index`'s overrides: the fixed ones, one per axis, then the seed.
  [[nodiscard]] std::vector<Override> overrides(std::size_t index) const;
};

/// Largest sweep accepted (points).
inline constexpr std::size_t kMaxPoints = 10'000'000;

/// Parses and checks a spec file. `resolve_scenario`: find the base scenario (not for a merge,
/// which runs nothing). False with `err` ("FILE:LINE: key 'K': found X; allowed Y").
std::optional<Spec> parseSpec(const std::string& path, const std::string& asset_dir,
                              ConfigError& err, bool resolve_scenario = true);
/// The same from text (the shards' copy); `path` names it and resolves the scenario.
std::optional<Spec> parseSpecText(const std::string& text, const std::string& path,
                                  const std::string& asset_dir, ConfigError& err,
                                  bool resolve_scenario = true);

/// The first axis none of whose values the base scenario accepts (with the fixed overrides and the
/// other axes at their first values): the spec's error, not its points', as one ConfigError naming
/// the spec's line and the axis. nullopt when every axis has a value that will do (or on SIGINT or
/// SIGTERM, which the caller sees).
std::optional<ConfigError> axisNoneAccepts(const Spec& spec, const std::string& base_text,
                                           const std::string& asset_dir);

}  // namespace forcelab::app::sweep
