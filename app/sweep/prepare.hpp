// A sweep made ready to run from its spec file: the one preparation the command line's
// `forcelab sweep` and the Python module's forcelab.sweep share.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/config/overrides.hpp"
#include "app/config/validate.hpp"
#include "app/sweep/spec.hpp"

namespace forcelab::app::sweep {

struct Prepared {
  Spec spec;                     // with `fixed` set to the caller's overrides
  std::string base_text;         // the base scenario's text, read once
  std::vector<int> metric_axes;  // the base scenario's force axes: the results' metric columns
};

/// Parses the spec at `spec_path`, adds `sets` ("KEY=VALUE" each, as --set: addOverrides, so a
/// key given twice is refused) before every point's axes, reads the
/// base scenario and checks that it parses with them (it sizes the metric columns), and that each
/// axis has at least one value the scenario accepts with the other axes at their first values
/// (an axis none of whose values is valid is the spec's error, not its points'). False with
/// `err` naming the file, the line and the key.
std::optional<Prepared> prepareSweep(const std::string& spec_path,
                                     const std::vector<std::string>& sets,
                                     const std::string& asset_dir, ConfigError& err);

}  // namespace forcelab::app::sweep
