// The scenario parser: the one YAML reader (yaml_load.hpp), the --set overrides, then the key
// table (scenario_keys.hpp) reads the tree into a Scenario; one message per problem.
#include "app/config/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <exception>
#include <filesystem>

#include "app/config/scenario_keys.hpp"
#include "app/config/validate.hpp"
#include "app/config/yaml_load.hpp"

namespace forcelab::app {

control::VecJ ddArmQ0() {
  control::VecJ q(6);
  q << 0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0;
  return q;
}

std::string resolvePath(const std::string& rel, const std::string& scenario_dir,
                        const std::string& asset_dir) {
  namespace fs = std::filesystem;
  if (rel.empty()) return {};
  try {
    std::error_code ec;
    auto ok = [&](const fs::path& p) { return fs::exists(p, ec) && !ec; };
    auto norm = [&](const fs::path& p) {
      fs::path a = fs::absolute(p, ec);
      if (ec) a = p;
      return a.lexically_normal().string();
    };
    const fs::path r(rel);
    if (r.is_absolute()) return ok(r) ? norm(r) : std::string();
    std::vector<fs::path> bases;
    if (!scenario_dir.empty()) bases.emplace_back(scenario_dir);
    if (!asset_dir.empty()) {
      fs::path a = fs::path(asset_dir).lexically_normal();
      if (!a.has_filename()) a = a.parent_path();  // "assets/" -> "assets"
      bases.push_back(a);
      bases.push_back(a.parent_path());  // so "assets/arms/x.urdf" works too
    }
    for (const auto& b : bases) {
      const fs::path p = b / r;
      if (ok(p)) return norm(p);
    }
  } catch (const std::exception&) {
  }
  return {};
}

namespace {

/// Reads a YAML tree into `s` (the whole parser: the key table); false with `err`.
bool readTree(const YAML::Node& root, Scenario& s, const std::string& asset_dir,
              ScenarioError& err) {
  try {
    readScenarioTree(cfg::Val{root, "", 1}, s, asset_dir);
  } catch (const cfg::Fail& f) {
    err.key = f.key;
    err.line = f.line;
    err.message = f.message;
    err.whole = f.whole;
    return false;
  }
  return true;
}

}  // namespace

std::optional<Scenario> parseScenarioText(const std::string& text, const std::string& path,
                                          const std::string& asset_dir, ScenarioError& err,
                                          const ParseOptions& opt) {
  err = ScenarioError{};
  err.file = path;
  try {
    if (text.size() > kMaxScenarioBytes) {
      err.message = "found a file of " + std::to_string(text.size()) +
                    " bytes; allowed a scenario of at most " + std::to_string(kMaxScenarioBytes) +
                    " bytes";
      return std::nullopt;
    }
    YamlLimits lim;
    lim.max_nesting = kMaxScenarioNesting;
    lim.max_nodes = std::min(kMaxScenarioNodes, 2 * text.size() + 64);
    std::optional<YAML::Node> root = loadYamlText(text, path, lim, err);
    if (!root) return std::nullopt;
    Scenario blank;
    blank.file = path;
    {
      namespace fs = std::filesystem;
      std::error_code ec;
      fs::path a = fs::absolute(fs::path(path), ec);
      if (ec) a = fs::path(path);
      blank.dir = a.lexically_normal().parent_path().string();
    }
    // Overrides edit the tree; an index into a list the tree does not hold reads the list the
    // parser makes of the tree so far.
    const ListOf list_of = [&](const std::string& key,
                               std::string& why) -> std::optional<YAML::Node> {
      Scenario s = blank;
      ScenarioError e;
      e.file = path;
      if (!readTree(*root, s, asset_dir, e)) {
        why = "cannot fill the list from the scenario: " + e.str();
        return std::nullopt;
      }
      return scenarioListOf(s, key, why);
    };
    if (!applyOverrides(*root, opt, list_of, err)) return std::nullopt;
    Scenario s = blank;
    if (!readTree(*root, s, asset_dir, err)) {
      if (const int k = overrideFor(opt, err.key); k >= 0 && err.whole.empty()) {
        err.file = overrideLabel(opt.overrides[static_cast<std::size_t>(k)].raw);
        err.line = 0;
      }
      return std::nullopt;
    }
    return s;
  } catch (const YAML::Exception& e) {
    err.line = e.mark.is_null() ? 0 : e.mark.line + 1;
    err.message = "found YAML that cannot be read (" + e.msg + "); allowed a YAML map";
  } catch (const std::exception& e) {
    err.message = std::string("cannot read the scenario: ") + e.what();
  }
  return std::nullopt;
}

std::optional<Scenario> parseScenario(const std::string& path, const std::string& asset_dir,
                                      ScenarioError& err, const ParseOptions& opt) {
  std::optional<std::string> text = readConfigFile(path, kMaxScenarioBytes, "scenario", err);
  if (!text) return std::nullopt;
  return parseScenarioText(*text, path, asset_dir, err, opt);
}

}  // namespace forcelab::app
