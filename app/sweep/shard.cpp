#include "app/sweep/shard.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#include "app/runtime/rt.hpp"

namespace forcelab::app::sweep {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// What a JSON value is, for "found X".
std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return "the text '" + cfg::shorten(utf8Escaped(v.get<std::string>())) + "'";
    case json::value_t::array:
      return "a list";
    case json::value_t::object:
      return "an object";
    default:
      return cfg::shorten(v.dump());
  }
}

/// An integer in [lo, hi], or nullopt.
std::optional<std::size_t> integerIn(const json& v, std::size_t lo, std::size_t hi) {
  if (!v.is_number_unsigned() && !v.is_number_integer()) return std::nullopt;
  if (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() < 0)
    return std::nullopt;
  const auto n = v.get<std::uint64_t>();
  if (n < lo || n > hi) return std::nullopt;
  return static_cast<std::size_t>(n);
}

/// Lines of `text`, one at a time, without their line break (a final '\r' dropped).
struct Lines {
  std::string_view text;
  std::size_t pos = 0;
  long number = 0;
  bool next(std::string_view& line) {
    if (pos >= text.size()) return false;
    const std::size_t nl = text.find('\n', pos);
    line = text.substr(pos, (nl == std::string_view::npos ? text.size() : nl) - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number;
    return true;
  }
};

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> parseShardArg(const std::string& s) {
  const auto slash = s.find('/');
  long long k = -1, n = 0;
  if (slash == std::string::npos || !cfg::parseInt(s.substr(0, slash), k) ||
      !cfg::parseInt(s.substr(slash + 1), n) || n < 1 || k < 0 || k >= n ||
      static_cast<unsigned long long>(n) > kMaxPoints)
    return std::nullopt;
  return std::make_pair(static_cast<std::size_t>(k), static_cast<std::size_t>(n));
}

std::string shardJson(std::size_t shard, std::size_t shards, const std::string& sweep_json) {
  nlohmann::ordered_json j;
  j["shard"] = shard;
  j["shards"] = shards;
  j["sweep_json"] = utf8Escaped(sweep_json);
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::optional<ShardInfo> parseShardJson(const std::string& text, const std::string& file,
                                        ConfigError& err) {
  err = ConfigError{};
  err.file = file;
  auto fail = [&](const std::string& key, const std::string& msg) {
    err.key = key;
    err.message = msg;
    return std::nullopt;
  };
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded())
    return fail("",
                "found text that is not JSON; allowed a shard.json written by forcelab sweep "
                "--shard");
  if (!j.is_object())
    return fail("", "found " + describe(j) + "; allowed an object of shard, shards and sweep_json");
  for (const auto& [k, v] : j.items())
    if (k != "shard" && k != "shards" && k != "sweep_json")
      return fail(utf8Escaped(k), "found an unknown key; allowed shard, shards and sweep_json");
  for (const char* k : {"shards", "shard", "sweep_json"})
    if (!j.contains(k)) return fail(k, "found no such key; allowed shard, shards and sweep_json");
  ShardInfo s;
  const auto n = integerIn(j["shards"], 1, kMaxPoints);
  if (!n)
    return fail("shards", "found " + describe(j["shards"]) + "; allowed an integer in [1, " +
                              std::to_string(kMaxPoints) + "]");
  s.shards = *n;
  const auto k = integerIn(j["shard"], 0, s.shards - 1);
  if (!k)
    return fail("shard", "found " + describe(j["shard"]) + "; allowed an integer in [0, " +
                             std::to_string(s.shards - 1) + "] (shards - 1)");
  s.shard = *k;
  if (!j["sweep_json"].is_string())
    return fail("sweep_json", "found " + describe(j["sweep_json"]) +
                                  "; allowed the text of the whole sweep's sweep.json");
  s.sweep_json = j["sweep_json"].get<std::string>();
  const json sj = json::parse(s.sweep_json, nullptr, false);
  if (!sj.is_object())
    return fail("sweep_json",
                "found text that is not a JSON object; allowed the text of the "
                "whole sweep's sweep.json");
  for (const char* key : {"spec", "scenario", "spec_text"}) {
    if (!sj.contains(key) || !sj[key].is_string())
      return fail(std::string("sweep_json.") + key,
                  "found " + (sj.contains(key) ? describe(sj[key]) : std::string("no such key")) +
                      "; allowed a text, as forcelab sweep writes it");
  }
  return s;
}

namespace {

/// The state of a merge between shards.
struct Merge {
  bool started = false;
  ShardInfo info;
  std::vector<bool> seen;         // per shard
  std::vector<std::string> rows;  // per point: its results.csv row (without the index)
  std::vector<bool> have;         // per point
  std::string header;             // results.csv's header (without "index,")
};

/// One shard's shard.csv into the merge: its header must be the sweep's, each row one of its own
/// points, once; the rows are checked as results.csv rows, naming shard.csv and the line.
bool readShardCsv(const std::string& cpath, const std::string& text, const ShardInfo& info,
                  Merge& m, Merged& out, ConfigError& err) {
  auto fail = [&](long line, const std::string& msg) {
    err = ConfigError{};
    err.file = cpath;
    err.line = static_cast<int>(line);
    err.message = msg;
    return false;
  };
  Lines lines{text};
  std::string_view line;
  if (!lines.next(line) || line.substr(0, 6) != "index,")
    return fail(1, "found no 'index' header; allowed a shard.csv written by forcelab sweep");
  const std::string header(line.substr(6));
  if (m.header.empty()) m.header = header;
  if (header != m.header) return fail(1, "found another header; allowed one sweep's");
  // The rows without their index, as results.csv text, checked by the results parser with the
  // shard file's name and line numbers (an empty line stands in for a line skipped here).
  std::string body = header + "\n";
  std::vector<std::size_t> indices;
  while (lines.next(line)) {
    if ((lines.number & 4095) == 0 && stop_signals::requested()) return false;
    if (line.empty()) {
      body += '\n';
      continue;
    }
    const auto comma = line.find(',');
    long long idx = -1;
    if (comma == std::string_view::npos ||
        !cfg::parseInt(std::string(line.substr(0, comma)), idx) || idx < 0 ||
        static_cast<std::size_t>(idx) >= m.rows.size() ||
        static_cast<std::size_t>(idx) % info.shards != info.shard ||
        m.have[static_cast<std::size_t>(idx)])
      return fail(lines.number, "found a row that is not one of shard " +
                                    std::to_string(info.shard) + "'s points (index '" +
                                    cfg::shorten(std::string(line.substr(0, comma))) +
                                    "'); allowed its points once each");
    const auto i = static_cast<std::size_t>(idx);
    m.have[i] = true;
    m.rows[i] = std::string(line.substr(comma + 1)) + "\n";
    body += m.rows[i];
    indices.push_back(i);
  }
  Results part;
  std::string perr;
  if (!parseResults(body, cpath, part, perr)) {
    err = ConfigError{};
    err.whole = perr;
    return false;
  }
  if (out.results.rows.empty()) {
    out.results.axis_keys = part.axis_keys;
    out.results.metric_axes = part.metric_axes;
    out.results.rows.resize(m.rows.size());
  }
  for (std::size_t j = 0; j < indices.size(); ++j)
    out.results.rows[indices[j]] = std::move(part.rows[j]);
  return true;
}

/// The sweep's spec from the first shard, and the merge sized to its points.
bool startMerge(const ShardInfo& info, const std::string& jpath, Merge& m, Merged& out,
                ConfigError& err) {
  const json sj = json::parse(info.sweep_json, nullptr, false);
  auto spec = parseSpecText(sj["spec_text"].get<std::string>(), sj["spec"].get<std::string>(), "",
                            err, /*resolve_scenario=*/false);
  if (!spec) {
    err = ConfigError{
        jpath, "sweep_json.spec_text", 0,
        "found a spec that does not parse (" + err.str() + "); allowed a sweep's spec", ""};
    return false;
  }
  out.spec = std::move(*spec);
  out.spec.scenario_path = sj["scenario"].get<std::string>();
  out.sweep_json = info.sweep_json;
  m.seen.assign(info.shards, false);
  m.rows.assign(out.spec.points(), std::string());
  m.have.assign(out.spec.points(), false);
  return true;
}

}  // namespace

bool mergeShards(const std::vector<std::string>& dirs, Merged& out, ConfigError& err) {
  out = Merged{};
  Merge m;
  for (const std::string& d : dirs) {
    if (stop_signals::requested()) return false;
    const std::string jpath = (fs::path(d) / "shard.json").string();
    std::optional<std::string> jt = readConfigFile(jpath, std::size_t{1} << 22, "shard.json", err);
    if (!jt) return false;
    std::optional<ShardInfo> info = parseShardJson(*jt, jpath, err);
    if (!info) return false;
    if (!m.started) {
      m.info = *info;
      m.started = true;
      if (!startMerge(*info, jpath, m, out, err)) return false;
    } else if (info->sweep_json != m.info.sweep_json || info->shards != m.info.shards) {
      err = ConfigError{jpath, info->shards != m.info.shards ? "shards" : "sweep_json", 0,
                        "found a shard of another sweep (spec, --set or shard count differ); "
                        "allowed the shards of one sweep",
                        ""};
      return false;
    }
    if (m.seen[info->shard]) {
      err = ConfigError{
          jpath, "shard", 0,
          "found shard " + std::to_string(info->shard) + " a second time; allowed each shard once",
          ""};
      return false;
    }
    m.seen[info->shard] = true;
    const std::string cpath = (fs::path(d) / "shard.csv").string();
    std::optional<std::string> ct = readConfigFile(cpath, std::size_t{1} << 34, "shard.csv", err);
    if (!ct) return false;
    if (!readShardCsv(cpath, *ct, *info, m, out, err)) return false;
  }
  for (std::size_t k = 0; k < m.seen.size(); ++k)
    if (!m.seen[k]) {
      err = ConfigError{};
      err.whole = "found no shard " + std::to_string(k) + " of " + std::to_string(m.seen.size()) +
                  " among the SHARD_DIRs; allowed every shard of the sweep";
      return false;
    }
  out.results_text = m.header + "\n";
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    if (!m.have[i]) {
      err = ConfigError{};
      err.whole = "found no row for point " + std::to_string(i) + " in shard " +
                  std::to_string(i % m.seen.size()) + "'s shard.csv; allowed every point of the " +
                  std::to_string(m.rows.size()) + " once";
      return false;
    }
    out.results_text += m.rows[i];
    std::string().swap(m.rows[i]);
  }
  return true;
}

}  // namespace forcelab::app::sweep
