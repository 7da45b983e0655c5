#include "app/sweep/spec.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "app/analysis/metrics.hpp"
#include "app/config/scenario.hpp"
#include "app/runtime/rt.hpp"

namespace forcelab::app::sweep {

using namespace cfg;

std::size_t Spec::points() const {
  std::size_t n = seeds.size();
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

void Spec::decompose(std::size_t index, std::vector<std::size_t>& value_index,
                     std::size_t& seed_index) const {
  seed_index = index % seeds.size();
  index /= seeds.size();
  value_index.assign(axes.size(), 0);
  for (std::size_t k = axes.size(); k-- > 0;) {
    value_index[k] = index % axes[k].values.size();
    index /= axes[k].values.size();
  }
}

std::vector<Override> Spec::overrides(std::size_t index) const {
  std::vector<std::size_t> vi;
  std::size_t si = 0;
  decompose(index, vi, si);
  std::vector<Override> out = fixed;
  out.reserve(fixed.size() + axes.size() + 1);
  for (std::size_t k = 0; k < axes.size(); ++k)
    out.push_back(makeOverride(axes[k].key, axes[k].values[vi[k]]));
  out.push_back(makeOverride("seed", std::to_string(seeds[si])));
  return out;
}

namespace {

std::string sig6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double numberOf(const std::string& text) {
  double v = 0;
  return parseDouble(text, v) && std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN();
}

void axis(const std::string& key, const Val& v, Axis& a) {
  a.key = key;
  a.line = v.line();
  Override probe;
  ConfigError pe;
  if (!parseOverride(key + "=0", probe, pe))
    v.fail("a key '" + shorten(key) + "'",
           "a dotted scenario key with list indices, such as controller.gains.Kv[2]");
  if (key == "seed") v.fail("the key 'seed'", "seeds in the spec's own 'seeds' key");
  if (v.node.IsSequence()) {
    if (v.node.size() == 0) v.fail("an empty list", "a list of at least one value");
    for (std::size_t i = 0; i < v.node.size(); ++i) {
      const Val e = v.at(i);
      const std::string t = text(e, "a scalar value (a number or a name)");
      if (t.find_first_of(",\"\n\r") != std::string::npos)
        e.fail(found(e.node), "a value without commas, quotes or line breaks (a CSV cell)");
      a.values.push_back(t);
      a.numbers.push_back(numberOf(t));
    }
    return;
  }
  double from = 0, to = 0;
  long long steps = 0;
  bool have_from = false, have_to = false, have_steps = false;
  forEach(v, {"from", "to", "steps", "scale"}, [&](const std::string& k, const Val& e) {
    if (k == "from") {
      from = number(e, Range{});
      have_from = true;
    } else if (k == "to") {
      to = number(e, Range{});
      have_to = true;
    } else if (k == "steps") {
      steps = integer(e, closed(1, 100000));
      have_steps = true;
    } else if (k == "scale") {
      const std::string s = text(e, "linear or log");
      if (s != "linear" && s != "log") e.fail(found(e.node), "linear or log");
      a.log = s == "log";
    }
  });
  if (!have_from || !have_to || !have_steps)
    v.fail(v.node.IsMap() ? "a map without " + std::string(!have_from ? "'from'"
                                                           : !have_to ? "'to'"
                                                                      : "'steps'")
                          : found(v.node),
           "a list of values, or {from, to, steps, scale: linear|log}");
  if (a.log && !(from > 0 && to > 0))
    v.fail("scale log from " + sig6(from) + " to " + sig6(to),
           "from > 0 and to > 0 on a log scale");
  for (long long i = 0; i < steps; ++i) {
    const double u = steps == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(steps - 1);
    const double x = a.log ? from * std::pow(to / from, u) : from + (to - from) * u;
    const std::string t = sig6(i == steps - 1 ? to : x);
    a.values.push_back(t);
    a.numbers.push_back(numberOf(t));
  }
}

}  // namespace

std::optional<Spec> parseSpecText(const std::string& text_in, const std::string& path,
                                  const std::string& asset_dir, ConfigError& err,
                                  bool resolve_scenario) {
  err = ConfigError{};
  err.file = path;
  std::optional<YAML::Node> root = loadYamlText(text_in, path, 8, err);
  if (!root) return std::nullopt;
  Spec s;
  s.file = path;
  s.text = text_in;
  std::optional<Val> map_val;
  int scenario_line = 0;
  try {
    const Val r{*root, "", 1};
    if (!r.node.IsMap()) r.fail(found(r.node), "a map with keys scenario, seeds, axes, map");
    bool have_scenario = false, have_axes = false;
    const std::vector<std::string_view> spec_keys = {"scenario", "seeds", "axes", "map",
                                                     "classify"};
    forEach(r, spec_keys, [&](const std::string& k, const Val& v) {
      if (k == "scenario") {
        s.scenario = text(v, "a path to a scenario file");
        scenario_line = v.line();
        have_scenario = true;
      } else if (k == "seeds") {
        if (v.node.IsSequence()) {
          if (v.node.size() == 0) v.fail("an empty list", "a count or a list of seeds");
          for (std::size_t i = 0; i < v.node.size(); ++i) {
            const auto seed =
                static_cast<std::uint64_t>(integer(v.at(i), closed(0, 9.007199254740992e15)));
            for (auto q : s.seeds)
              if (q == seed)
                v.at(i).fail("seed " + std::to_string(seed) + " a second time", "each seed once");
            s.seeds.push_back(seed);
          }
        } else {
          const long long n = integer(v, closed(1, 1e6));
          for (long long i = 1; i <= n; ++i) s.seeds.push_back(static_cast<std::uint64_t>(i));
        }
      } else if (k == "axes") {
        have_axes = true;
        if (!v.node.IsMap() || v.node.size() == 0)
          v.fail(found(v.node), "a map of scenario keys to values or {from, to, steps}");
        for (auto it = v.node.begin(); it != v.node.end(); ++it) {
          const int kl = lineOf(it->first, v.line());
          if (!it->first.IsScalar())
            throw Fail{"axes", kl,
                       "found a key that is " + found(it->first) + "; allowed a scenario key"};
          const std::string key = it->first.Scalar();
          for (const auto& a : s.axes)
            if (a.key == key)
              throw Fail{"axes." + key, kl, "found the key a second time; allowed once"};
          Axis a;
          axis(key, Val{it->second, "axes." + key, kl}, a);
          s.axes.push_back(std::move(a));
        }
      } else if (k == "map") {
        map_val = v;
      } else if (k == "classify") {
        const std::string w = text(v, "metrics or expectations");
        if (w != "metrics" && w != "expectations") v.fail(found(v.node), "metrics or expectations");
        s.by_expectations = w == "expectations";
        s.classify_line = v.line();
      }
    });
    if (!have_scenario) r.fail("no 'scenario'", "a map with a scenario, seeds, axes and map");
    if (!have_axes) r.fail("no 'axes'", "a map with a scenario, seeds, axes and map");
    if (s.seeds.empty()) s.seeds.push_back(1);
    std::size_t n = s.seeds.size();
    for (const auto& a : s.axes) {
      if (n > kMaxPoints / a.values.size())
        throw Fail{
            "axes", r.line(),
            "found more than " + std::to_string(kMaxPoints) + " points; allowed at most that many"};
      n *= a.values.size();
    }
    if (!map_val) r.fail("no 'map'", "a map {x: AXIS KEY, y: AXIS KEY, color: METRIC}");
    const Val& m = *map_val;
    bool have_x = false, have_y = false;
    auto axisOf = [&](const Val& v, int& idx) {
      const std::string key = text(v, "one of the axes' keys");
      for (std::size_t i = 0; i < s.axes.size(); ++i)
        if (s.axes[i].key == key) idx = static_cast<int>(i);
      if (idx < 0) {
        std::string list;
        for (const auto& a : s.axes) list += (list.empty() ? "" : ", ") + a.key;
        v.fail(found(v.node), "one of the axes' keys: " + list);
      }
      return key;
    };
    s.map.x_axis = s.map.y_axis = -1;
    forEach(m, {"x", "y", "color", "line"}, [&](const std::string& k, const Val& v) {
      if (k == "x") {
        s.map.x = axisOf(v, s.map.x_axis);
        have_x = true;
      } else if (k == "y") {
        s.map.y = axisOf(v, s.map.y_axis);
        have_y = true;
      } else if (k == "color") {
        s.map.color = text(v, "a metric name");
        std::string name = s.map.color;
        if (const auto dot = name.find('.'); dot != std::string::npos) {
          if (analysis::axisIndex(name.substr(0, dot)) < 0)
            v.fail(found(v.node), "METRIC or AXIS.METRIC with AXIS one of x y z rx ry rz");
          name = name.substr(dot + 1);
        }
        bool known = false;
        std::string list;
        for (auto mn : analysis::kAxisMetricNames) {
          known = known || mn == name;
          list += (list.empty() ? "" : ", ") + std::string(mn);
        }
        if (!known) v.fail(found(v.node), "a metric: " + list + " (or AXIS.METRIC)");
      } else if (k == "line") {
        MapSpec::Line line;
        bool have_slope = false;
        forEach(v, {"slope", "intercept", "label"}, [&](const std::string& lk, const Val& lv) {
          if (lk == "slope") {
            line.slope = number(lv, Range{});
            have_slope = true;
          } else if (lk == "intercept") {
            line.intercept = number(lv, Range{});
          } else {
            line.label = text(lv, "a label");
          }
        });
        if (!have_slope) v.fail("no 'slope'", "{slope: S, intercept: I, label: TEXT}: y = S x + I");
        s.map.line = line;
      }
    });
    if (!have_x || !have_y)
      m.fail(std::string("no '") + (have_x ? "y" : "x") + "'",
             "a map {x: AXIS KEY, y: AXIS KEY, color: METRIC}");
    if (s.map.x_axis == s.map.y_axis)
      m.fail("x and y both '" + s.map.x + "'", "two different axes");
  } catch (const Fail& f) {
    err.key = f.key;
    err.line = f.line;
    err.message = f.message;
    return std::nullopt;
  }
  if (resolve_scenario) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path dir = fs::absolute(fs::path(path), ec).lexically_normal().parent_path();
    s.scenario_path = resolvePath(s.scenario, dir.string(), asset_dir);
    if (s.scenario_path.empty())
      s.scenario_path = resolvePath(s.scenario, "", (fs::path(asset_dir) / "scenarios").string());
    if (s.scenario_path.empty() || !fs::is_regular_file(s.scenario_path, ec)) {
      err.key = "scenario";
      err.line = scenario_line;
      err.message = "found '" + shorten(s.scenario) + "', which is not a file next to the spec (" +
                    dir.string() + ") nor in the asset folder (" + asset_dir +
                    "); allowed a path to a scenario file";
      return std::nullopt;
    }
  }
  return s;
}

std::optional<Spec> parseSpec(const std::string& path, const std::string& asset_dir,
                              ConfigError& err, bool resolve_scenario) {
  std::optional<std::string> t = readConfigFile(path, 1u << 20, "sweep spec", err);
  if (!t) return std::nullopt;
  return parseSpecText(*t, path, asset_dir, err, resolve_scenario);
}

}  // namespace forcelab::app::sweep

namespace forcelab::app::sweep {

std::optional<ConfigError> axisNoneAccepts(const Spec& spec, const std::string& base_text,
                                           const std::string& asset_dir) {
  for (std::size_t k = 0; k < spec.axes.size(); ++k) {
    const Axis& axis = spec.axes[k];
    std::string first;
    bool any_ok = false;
    for (const std::string& v : axis.values) {
      if (stop_signals::requested()) return std::nullopt;
      ParseOptions po;
      po.overrides = spec.fixed;
      int mine = -1;
      for (std::size_t j = 0; j < spec.axes.size(); ++j) {
        if (j == k) mine = static_cast<int>(po.overrides.size());
        po.overrides.push_back(makeOverride(spec.axes[j].key, j == k ? v : spec.axes[j].values[0]));
      }
      ScenarioError e;
      if (parseScenarioText(base_text, spec.scenario_path, asset_dir, e, po) ||
          overrideFor(po, e.key) != mine) {
        any_ok = true;
        break;
      }
      if (first.empty()) first = e.str();
    }
    if (!any_ok) {
      ConfigError ae;
      ae.file = spec.file;
      ae.line = axis.line;
      ae.key = "axes." + axis.key;
      ae.message = "found no value the scenario accepts (" + first +
                   "); allowed a scenario key and values valid for it";
      return ae;
    }
  }
  return std::nullopt;
}

}  // namespace forcelab::app::sweep
