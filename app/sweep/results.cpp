#include "app/sweep/results.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "app/runtime/rt.hpp"
#include "control/model/paper_signals.hpp"

namespace forcelab::app::sweep {

namespace an = analysis;

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

namespace {

std::string metricText(const std::optional<double>& v) {
  if (!v) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", *v == 0 ? 0.0 : *v);
  return buf;
}

std::string axisName(int a) { return control::kTaskAxisNames[static_cast<std::size_t>(a)]; }

}  // namespace

std::string resultsHeader(const Spec& spec, const std::vector<int>& metric_axes) {
  std::string h;
  for (const auto& a : spec.axes) h += csvCell(a.key) + ",";
  h += "seed,class,safety_stop";
  for (int a : metric_axes)
    for (auto m : an::kAxisMetricNames) {
      h += ',';
      h += axisName(a);
      h += '.';
      h += m;
    }
  if (spec.by_expectations)
    for (std::size_t i = 0; i < spec.expectations; ++i) h += ",expect[" + std::to_string(i) + "]";
  h += ",reason\n";
  return h;
}

std::string resultsRow(const Spec& spec, std::size_t index, const std::vector<int>& metric_axes,
                       const an::RunMetrics* metrics, an::Outcome cls, const std::string& reason,
                       const std::vector<ExpectResult>* expect) {
  std::vector<std::size_t> vi;
  std::size_t si = 0;
  spec.decompose(index, vi, si);
  std::string r;
  for (std::size_t k = 0; k < spec.axes.size(); ++k) r += csvCell(spec.axes[k].values[vi[k]]) + ",";
  r += std::to_string(spec.seeds[si]) + "," + std::string(an::outcomeName(cls)) + ",";
  if (metrics && metrics->safety_stop) r += csvCell(*metrics->safety_stop);
  for (int a : metric_axes) {
    const an::AxisMetrics* m = metrics ? metrics->axis(a) : nullptr;
    for (auto name : an::kAxisMetricNames) {
      r += ',';
      if (m) r += metricText(an::axisMetric(*m, name));
    }
  }
  if (spec.by_expectations)
    for (std::size_t i = 0; i < spec.expectations; ++i) {
      r += ',';
      if (expect && i < expect->size()) r += metricText((*expect)[i].measured);
    }
  r += ',';
  r += csvCell(reason);
  r += '\n';
  return r;
}

std::optional<double> Results::metric(const ResultRow& r, const std::string& name) const {
  std::string metric_name = name;
  int axis = metric_axes.empty() ? -1 : metric_axes.front();
  if (const auto dot = name.find('.'); dot != std::string::npos) {
    axis = an::axisIndex(name.substr(0, dot));
    metric_name = name.substr(dot + 1);
  }
  for (std::size_t k = 0; k < metric_axes.size(); ++k) {
    if (metric_axes[k] != axis || k >= r.metrics.size()) continue;
    for (std::size_t m = 0; m < an::kAxisMetricNames.size(); ++m)
      if (an::kAxisMetricNames[m] == metric_name) return r.metrics[k][m];
  }
  return std::nullopt;
}

bool parseResults(const std::string& text, const std::string& file, Results& out,
                  std::string& err) {
  out = Results{};
  std::istringstream in(text);
  std::string line;
  auto fail = [&](long n, const std::string& msg) {
    ConfigError e;
    e.file = file;
    e.line = static_cast<int>(n);
    e.message = msg;
    err = e.str();
    return false;
  };
  if (!std::getline(in, line)) return fail(1, "found an empty file; allowed a results.csv");
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a spreadsheet's byte-order mark
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> head = splitCsv(line);
  std::size_t c = 0;
  while (c < head.size() && head[c] != "seed") out.axis_keys.push_back(head[c++]);
  if (c + 3 > head.size() || head[c + 1] != "class" || head[c + 2] != "safety_stop")
    return fail(1, "found a header without seed,class,safety_stop; allowed a forcelab results.csv");
  std::size_t m = c + 3;
  while (m + an::kAxisMetricNames.size() <= head.size() - 1) {
    const std::string& h = head[m];
    const auto dot = h.find('.');
    const int axis = dot == std::string::npos ? -1 : an::axisIndex(h.substr(0, dot));
    if (axis < 0) break;
    out.metric_axes.push_back(axis);
    m += an::kAxisMetricNames.size();
  }
  // A sweep classified by expectations has a column per expectation before `reason`.
  std::size_t expect_cols = 0;
  while (m + expect_cols < head.size() && head[m + expect_cols].rfind("expect[", 0) == 0)
    ++expect_cols;
  m += expect_cols;
  if (m + 1 != head.size() || head[m] != "reason")
    return fail(1, "found an unexpected header; allowed a forcelab results.csv");
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    // A results.csv of 1e7 rows takes seconds: SIGINT or SIGTERM ends the read within 4096 rows.
    if ((n & 4095) == 0 && stop_signals::requested())
      return fail(n, "interrupted by " + std::string(stop_signals::name(stop_signals::signal())));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCsv(line);
    if (cells.size() != head.size())
      return fail(n, "found " + std::to_string(cells.size()) + " cells; allowed " +
                         std::to_string(head.size()) + " (as the header)");
    ResultRow r;
    r.values.assign(cells.begin(), cells.begin() + static_cast<long>(c));
    long long seed = 0;
    if (!cfg::parseInt(cells[c], seed) || seed < 0)
      return fail(n, "found seed '" + cfg::shorten(cells[c]) + "'; allowed an integer >= 0");
    r.seed = static_cast<std::uint64_t>(seed);
    const auto cls = an::outcomeByName(cells[c + 1]);
    if (!cls) return fail(n, "found class '" + cfg::shorten(cells[c + 1]) + "'; allowed a class");
    r.cls = *cls;
    r.safety_stop = cells[c + 2];
    std::size_t k = c + 3;
    for (std::size_t a = 0; a < out.metric_axes.size(); ++a) {
      std::array<std::optional<double>, 7> v;
      for (std::size_t j = 0; j < v.size(); ++j, ++k) {
        if (cells[k].empty()) continue;
        double x = 0;
        if (!cfg::parseDouble(cells[k], x))
          return fail(n, "found '" + cfg::shorten(cells[k]) + "' in " + head[k] +
                             "; allowed a number or nothing");
        v[j] = x;
      }
      r.metrics.push_back(v);
    }
    k += expect_cols;
    r.reason = cells[k];
    out.rows.push_back(std::move(r));
  }
  return true;
}

namespace {

int severity(an::Outcome o) {
  switch (o) {
    case an::Outcome::kSettled:
      return 0;
    case an::Outcome::kOscillating:
      return 1;
    case an::Outcome::kContactLost:
      return 2;
    case an::Outcome::kSafetyStop:
      return 3;
    case an::Outcome::kFailedExpectation:
      return 4;
    case an::Outcome::kInvalid:
      return 5;
  }
  return 5;
}

}  // namespace

MapData mapData(const Spec& spec, const Results& results) {
  MapData d;
  const auto xi = static_cast<std::size_t>(spec.map.x_axis);
  const auto yi = static_cast<std::size_t>(spec.map.y_axis);
  const Axis& ax = spec.axes[xi];
  const Axis& ay = spec.axes[yi];
  d.columns = static_cast<int>(ax.values.size());
  d.rows = static_cast<int>(ay.values.size());
  d.cells.resize(static_cast<std::size_t>(d.columns) * static_cast<std::size_t>(d.rows));
  // Each axis value's index by hash: a row's cell in O(1), so a map of 1e6 points takes a
  // fraction of a second (a search per row took minutes). A value written twice keeps its first
  // index, as the search did.
  auto indexer = [](const Axis& a) {
    std::unordered_map<std::string_view, int> idx;
    idx.reserve(a.values.size());
    for (std::size_t i = 0; i < a.values.size(); ++i) idx.emplace(a.values[i], static_cast<int>(i));
    return idx;
  };
  const auto x_index = indexer(ax), y_index = indexer(ay);
  auto indexOf = [](const std::unordered_map<std::string_view, int>& idx, const std::string& v) {
    const auto it = idx.find(v);
    return it == idx.end() ? -1 : it->second;
  };
  // Worst first by the colour metric's magnitude (none is the worst), then by class.
  auto magnitude = [&](const ResultRow& r) {
    const auto v = results.metric(r, spec.map.color);
    return v ? std::abs(*v) : HUGE_VAL;
  };
  for (std::size_t i = 0; i < results.rows.size(); ++i) {
    const ResultRow& r = results.rows[i];
    if (xi >= r.values.size() || yi >= r.values.size()) continue;
    const int col = indexOf(x_index, r.values[xi]), row = indexOf(y_index, r.values[yi]);
    if (col < 0 || row < 0) continue;
    MapCell& cell = d.cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(d.columns) +
                            static_cast<std::size_t>(col)];
    const double mag = magnitude(r);
    if (cell.rows.empty()) {
      cell.worst = i;
    } else {
      const ResultRow& w = results.rows[cell.worst];
      const double wm = magnitude(w);
      if (mag > wm || (mag == wm && severity(r.cls) > severity(w.cls))) cell.worst = i;
    }
    cell.rows.push_back(i);
    if (cell.cls < 0 || severity(r.cls) > severity(static_cast<an::Outcome>(cell.cls)))
      cell.cls = static_cast<int>(r.cls);
  }
  for (auto& cell : d.cells) {
    if (cell.rows.empty()) continue;
    const double mag = magnitude(results.rows[cell.worst]);
    if (std::isfinite(mag)) cell.shade = mag;
  }
  return d;
}

std::string sweepJson(const Spec& spec) {
  nlohmann::ordered_json j;
  std::error_code ec;
  // Paths and --set values are bytes (a Latin-1 file name is a legal path): each is written as
  // UTF-8, bytes that are not UTF-8 as \xNN (app/config/validate.hpp, utf8Escaped).
  j["spec"] = utf8Escaped(std::filesystem::absolute(spec.file, ec).lexically_normal().string());
  j["scenario"] = utf8Escaped(spec.scenario_path);
  j["points"] = spec.points();
  std::vector<std::string> sets;
  for (const auto& o : spec.fixed) sets.push_back(utf8Escaped(o.raw));
  j["set"] = sets;
  j["spec_text"] = utf8Escaped(spec.text);
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::optional<SweepDir> openSweep(const std::string& path, ConfigError& err) {
  namespace fs = std::filesystem;
  err = ConfigError{};
  std::error_code ec;
  SweepDir s;
  fs::path csv = path;
  if (fs::is_directory(csv, ec)) csv /= "results.csv";
  if (!fs::exists(csv, ec)) {
    err.file = csv.string();
    err.message =
        "found no file there; allowed a sweep's results.csv (or its folder), with its "
        "sweep.json beside it";
    return std::nullopt;
  }
  s.dir = csv.parent_path().string();
  const std::string json_path = (csv.parent_path() / "sweep.json").string();
  std::optional<std::string> text = readConfigFile(json_path, 1u << 22, "sweep.json", err);
  if (!text) return std::nullopt;
  const auto j = nlohmann::json::parse(*text, nullptr, false);
  if (!j.is_object() || !j.contains("spec_text") || !j["spec_text"].is_string() ||
      !j.contains("scenario") || !j["scenario"].is_string() || !j.contains("spec") ||
      !j["spec"].is_string()) {
    err.message = "found no spec_text, spec and scenario; allowed a sweep.json written by forcelab";
    return std::nullopt;
  }
  auto spec = parseSpecText(j["spec_text"].get<std::string>(), j["spec"].get<std::string>(), "",
                            err, /*resolve_scenario=*/false);
  if (!spec) return std::nullopt;
  s.spec = std::move(*spec);
  s.spec.scenario_path = j["scenario"].get<std::string>();
  if (j.contains("set") && j["set"].is_array()) {
    for (const auto& v : j["set"]) {
      Override o;
      if (!v.is_string() || !parseOverride(v.get<std::string>(), o, err)) return std::nullopt;
      s.spec.fixed.push_back(o);
    }
  }
  std::optional<std::string> rtext =
      readConfigFile(csv.string(), std::size_t{1} << 32, "results.csv", err);
  if (!rtext) return std::nullopt;
  std::string e;
  if (!parseResults(*rtext, csv.string(), s.results, e)) {
    err = ConfigError{};
    err.whole = e;
    return std::nullopt;
  }
  s.map = mapData(s.spec, s.results);
  return s;
}

std::optional<Scenario> scenarioOfRow(const SweepDir& s, std::size_t row,
                                      const std::string& asset_dir, ScenarioError& err) {
  err = ScenarioError{};
  if (row >= s.results.rows.size()) {
    err.file = s.dir + "/results.csv";
    err.message = "found row " + std::to_string(row) + "; allowed a row of the results";
    return std::nullopt;
  }
  const ResultRow& r = s.results.rows[row];
  ParseOptions opt;
  opt.overrides = s.spec.fixed;
  for (std::size_t k = 0; k < s.results.axis_keys.size() && k < r.values.size(); ++k)
    opt.overrides.push_back(makeOverride(s.results.axis_keys[k], r.values[k]));
  opt.overrides.push_back(makeOverride("seed", std::to_string(r.seed)));
  return parseScenario(s.spec.scenario_path, asset_dir, err, opt);
}

std::optional<Scenario> scenarioOfCell(const SweepDir& s, int col, int row,
                                       const std::string& asset_dir, ScenarioError& err) {
  err = ScenarioError{};
  if (col < 0 || row < 0 || col >= s.map.columns || row >= s.map.rows ||
      s.map.at(col, row).rows.empty()) {
    err.file = s.dir + "/results.csv";
    err.message = "found cell (" + std::to_string(col) + ", " + std::to_string(row) +
                  ") without a run; allowed a cell of the map";
    return std::nullopt;
  }
  return scenarioOfRow(s, s.map.at(col, row).worst, asset_dir, err);
}

}  // namespace forcelab::app::sweep
