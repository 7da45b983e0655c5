// forcelab sweep SPEC.yaml --out DIR [--jobs N] [--shard K/N] [--keep-logs] [--set KEY=VALUE]
// forcelab sweep --merge SHARD_DIR... --out DIR
// forcelab sweep SPEC.yaml --points
//
// A whole sweep writes DIR/results.csv, DIR/sweep.json and DIR/map.png. A shard writes
// DIR/shard.csv (its rows, each after its point index) and DIR/shard.json (which shard, and the
// sweep.json text of the whole sweep); --merge checks that the shards are one sweep's, all there
// once, and writes the same three files a whole run writes, byte for byte.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/config/scenario.hpp"
#include "app/front/figures.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/run_outputs.hpp"
#include "app/runtime/rt.hpp"
#include "app/sweep/prepare.hpp"
#include "app/sweep/results.hpp"
#include "app/sweep/runner.hpp"
#include "app/sweep/spec.hpp"
#include "control/model/paper_signals.hpp"

namespace forcelab::app {

namespace {

namespace fs = std::filesystem;
namespace an = analysis;

constexpr const char* kSweepUsage =
    "usage: forcelab sweep SPEC.yaml --out DIR [--jobs N] [--shard K/N] [--keep-logs]\n"
    "                      [--set KEY=VALUE ...]\n"
    "       forcelab sweep --merge SHARD_DIR... --out DIR\n"
    "       forcelab sweep SPEC.yaml --points\n"
    "  SPEC.yaml       scenario, seeds, axes and map of the sweep (README, \"Sweeps\")\n"
    "  --out DIR       DIR/results.csv, DIR/sweep.json, DIR/map.png (a shard: DIR/shard.csv and\n"
    "                  DIR/shard.json)\n"
    "  --jobs N        worker threads (default: every core)\n"
    "  --shard K/N     run only the points whose index mod N is K, and write a shard\n"
    "  --keep-logs     also write every run's log as DIR/logs/INDEX.csv\n"
    "  --set KEY=VALUE override a scenario key in every point (before the axes)\n"
    "  --merge DIR...  join shards into the whole sweep's outputs\n"
    "  --points        print the number of points and exit\n";

int usage(const std::string& msg) {
  std::fprintf(stderr, "forcelab sweep: %s (see forcelab sweep --help)\n", msg.c_str());
  return 2;
}
int invalid(const std::string& msg) {
  std::fprintf(stderr, "forcelab sweep: %s\n", msg.c_str());
  return 2;
}
int failure(const std::string& msg) {
  std::fprintf(stderr, "forcelab sweep: %s\n", msg.c_str());
  return 1;
}

std::string bytesOf(const std::vector<std::uint8_t>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size());
}

/// The whole sweep's three files, from its results text (a single run and a merge alike).
int writeWhole(const sweep::Spec& spec, const std::string& sweep_json, const std::string& results,
               const std::string& out) {
  std::string err;
  sweep::Results parsed;
  if (!sweep::parseResults(results, out + "/results.csv", parsed, err)) return failure(err);
  std::vector<std::uint8_t> png;
  const bool have_png = renderMapPng(spec, parsed, png, err);
  if (!have_png && err.find("without the UI") == std::string::npos)
    return failure("map.png: " + err);
  if (!makeOutputDir(out, err)) return failure(err);
  if (!writeFileAtomic(out + "/results.csv", results, err) ||
      !writeFileAtomic(out + "/sweep.json", sweep_json, err))
    return failure(err);
  if (!have_png) {
    std::fprintf(stderr, "forcelab sweep: map.png not drawn: %s\n", err.c_str());
    return 0;
  }
  if (!writeFileAtomic(out + "/map.png", bytesOf(png), err)) return failure(err);
  return 0;
}

/// The terminal's progress line.
struct ProgressPrinter {
  bool tty = ::isatty(2) != 0;
  bool by_expectations = false;  // the spec classifies by expectations: their class is shown
  double last_print = -1e9;
  std::size_t width = 0;
  void operator()(const sweep::Progress& p) {
    const bool end = p.done == p.total;
    if (!tty && !end && p.elapsed_s - last_print < 5.0) return;
    last_print = p.elapsed_s;
    const double rate = p.elapsed_s > 0 ? static_cast<double>(p.done) / p.elapsed_s : 0;
    char head[160];
    if (rate > 0 && !end) {
      std::snprintf(head, sizeof head, "sweep: %zu/%zu points, %.1f runs/s, ETA %.0f s", p.done,
                    p.total, rate, static_cast<double>(p.total - p.done) / rate);
    } else {
      std::snprintf(head, sizeof head, "sweep: %zu/%zu points, %.1f runs/s, %.1f s", p.done,
                    p.total, rate, p.elapsed_s);
    }
    std::string line = head;
    line += ";";
    for (an::Outcome o : an::kOutcomes) {
      if (o == an::Outcome::kFailedExpectation && !by_expectations) continue;
      line += ' ';
      line += an::outcomeName(o);
      line += ' ';
      line += std::to_string(p.classes[static_cast<std::size_t>(o)]);
    }
    if (tty) {
      const std::size_t n = line.size();
      line.append(width > n ? width - n : 0, ' ');
      width = n;
      std::fprintf(stderr, "\r%s%s", line.c_str(), end ? "\n" : "");
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }
};

int merge(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) return usage("--merge needs at least one SHARD_DIR");
  std::string sweep_json;
  std::size_t shards = 0;
  std::set<std::size_t> seen;
  std::map<std::size_t, std::string> rows;
  std::string header;
  for (const std::string& d : dirs) {
    ConfigError ce;
    const std::string jpath = (fs::path(d) / "shard.json").string();
    std::optional<std::string> jt = readConfigFile(jpath, 1u << 22, "shard.json", ce);
    if (!jt) return invalid(ce.str());
    const auto j = nlohmann::json::parse(*jt, nullptr, false);
    if (!j.is_object() || !j.contains("shard") || !j.contains("shards") ||
        !j.contains("sweep_json") || !j["shard"].is_number_unsigned() ||
        !j["shards"].is_number_unsigned() || !j["sweep_json"].is_string())
      return invalid(jpath +
                     ": found no shard, shards and sweep_json; allowed a shard.json "
                     "written by forcelab sweep --shard");
    const auto k = j["shard"].get<std::size_t>(), n = j["shards"].get<std::size_t>();
    if (sweep_json.empty()) {
      sweep_json = j["sweep_json"].get<std::string>();
      shards = n;
    } else if (j["sweep_json"].get<std::string>() != sweep_json || n != shards) {
      return invalid(jpath +
                     ": found a shard of another sweep (spec, --set or shard count "
                     "differ); allowed the shards of one sweep");
    }
    if (!seen.insert(k).second)
      return invalid(jpath + ": found shard " + std::to_string(k) +
                     " a second time; allowed "
                     "each shard once");
    const std::string cpath = (fs::path(d) / "shard.csv").string();
    std::optional<std::string> ct = readConfigFile(cpath, std::size_t{1} << 34, "shard.csv", ce);
    if (!ct) return invalid(ce.str());
    std::istringstream in(*ct);
    std::string line;
    if (!std::getline(in, line) || line.rfind("index,", 0) != 0)
      return invalid(cpath + ":1: found no 'index' header; allowed a shard.csv");
    const std::string h = line.substr(6) + "\n";
    if (header.empty()) header = h;
    if (h != header) return invalid(cpath + ":1: found another header; allowed one sweep's");
    long n_line = 1;
    while (std::getline(in, line)) {
      ++n_line;
      const auto comma = line.find(',');
      long long idx = -1;
      if (comma == std::string::npos || !cfg::parseInt(line.substr(0, comma), idx) || idx < 0 ||
          static_cast<std::size_t>(idx) % n != k ||
          !rows.emplace(idx, line.substr(comma + 1) + "\n").second)
        return invalid(cpath + ":" + std::to_string(n_line) +
                       ": found a row that is not one of "
                       "shard " +
                       std::to_string(k) + "'s points; allowed its points once each");
    }
  }
  for (std::size_t k = 0; k < shards; ++k)
    if (!seen.count(k))
      return invalid("found no shard " + std::to_string(k) + " of " + std::to_string(shards) +
                     "; allowed every shard of the sweep");
  const auto j = nlohmann::json::parse(sweep_json, nullptr, false);
  ConfigError ce;
  auto spec = sweep::parseSpecText(j.value("spec_text", ""), j.value("spec", ""), "", ce, false);
  if (!spec) return invalid(ce.str());
  spec->scenario_path = j.value("scenario", "");
  if (rows.size() != spec->points())
    return invalid("found " + std::to_string(rows.size()) + " rows in the shards; allowed the " +
                   std::to_string(spec->points()) + " points of the sweep");
  std::string results = header;
  for (const auto& [idx, row] : rows) results += row;
  std::string err;
  if (!checkOutputDir(out, err)) return invalid(err);
  return writeWhole(*spec, sweep_json, results, out);
}

}  // namespace

int runSweep(int argc, char** argv) {
  std::string spec_path, out;
  std::vector<std::string> merge_dirs;
  bool merging = false, keep_logs = false, points_only = false, sharded = false;
  int jobs = 0;
  std::size_t shard = 0, shards = 1;
  std::vector<Override> sets;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)what;
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kSweepUsage, stdout);
      return 0;
    } else if (a == "--out") {
      const char* v = value("DIR");
      if (!v) return usage("--out needs a DIR");
      out = v;
    } else if (a == "--jobs") {
      const char* v = value("N");
      long long n = 0;
      if (!v || !cfg::parseInt(v, n) || n < 1 || n > 4096)
        return usage("--jobs needs a number of worker threads in 1..4096");
      jobs = static_cast<int>(n);
    } else if (a == "--shard") {
      const char* v = value("K/N");
      const std::string s = v ? v : "";
      const auto slash = s.find('/');
      long long k = -1, n = 0;
      if (slash == std::string::npos || !cfg::parseInt(s.substr(0, slash), k) ||
          !cfg::parseInt(s.substr(slash + 1), n) || n < 1 || k < 0 || k >= n)
        return usage("--shard needs K/N with 0 <= K < N, found '" + s + "'");
      shard = static_cast<std::size_t>(k);
      shards = static_cast<std::size_t>(n);
      sharded = true;
    } else if (a == "--keep-logs") {
      keep_logs = true;
    } else if (a == "--points") {
      points_only = true;
    } else if (a == "--set") {
      const char* v = value("KEY=VALUE");
      if (!v) return usage("--set needs KEY=VALUE");
      Override o;
      ConfigError ce;
      if (!parseOverride(v, o, ce)) return invalid(ce.str());
      sets.push_back(o);
    } else if (a == "--merge") {
      merging = true;
    } else if (a.rfind("--", 0) == 0) {
      return usage("unknown argument '" + a + "'");
    } else if (merging) {
      merge_dirs.push_back(a);
    } else if (spec_path.empty()) {
      spec_path = a;
    } else {
      return usage("a second SPEC '" + a + "'");
    }
  }
  if (merging) {
    if (!spec_path.empty() || sharded || keep_logs || !sets.empty() || points_only)
      return usage("--merge takes only SHARD_DIR... and --out DIR");
    if (out.empty()) return usage("--merge needs --out DIR");
    return merge(merge_dirs, out);
  }
  if (spec_path.empty()) return usage("needs a SPEC.yaml");
  if (out.empty() && !points_only) return usage("needs --out DIR");

  ConfigError ce;
  std::optional<sweep::Prepared> prep =
      sweep::prepareSweep(spec_path, sets, FORCELAB_ASSET_DIR, ce);
  if (!prep) return invalid(ce.str());
  const sweep::Spec* spec = &prep->spec;
  const std::vector<int>& metric_axes = prep->metric_axes;
  if (points_only) {
    std::printf("%zu\n", spec->points());
    return 0;
  }
  std::string err;
  if (!checkOutputDir(out, err)) return invalid(err);
  sweep::RunOptions ro;
  ro.jobs = jobs;
  ro.shard = shard;
  ro.shards = shards;
  if (keep_logs) {
    ro.logs_dir = (fs::path(out) / "logs").string();
    std::error_code ec;
    fs::create_directories(ro.logs_dir, ec);
    if (ec) return invalid("--keep-logs: cannot create " + ro.logs_dir + ": " + ec.message());
  }
  ProgressPrinter printer;
  printer.by_expectations = spec->by_expectations;
  ro.progress = [&printer](const sweep::Progress& p) { printer(p); };
  const sweep::Runner runner(*spec, prep->base_text, FORCELAB_ASSET_DIR, metric_axes);
  std::vector<sweep::PointResult> results;
  const bool complete = runner.runAll(ro, results, err);  // SIGINT/SIGTERM: the program's handler
  if (!complete) {
    if (!err.empty()) return failure(err);
    return failure("interrupted: no results written");
  }
  const std::string header = sweep::resultsHeader(*spec, metric_axes);
  const std::string sweep_json = sweep::sweepJson(*spec);
  if (!sharded) {
    std::string text = header;
    for (const auto& r : results) text += r.row;
    return writeWhole(*spec, sweep_json, text, out);
  }
  std::string text = "index," + header;
  for (const auto& r : results) text += std::to_string(r.index) + "," + r.row;
  nlohmann::ordered_json j;
  j["shard"] = shard;
  j["shards"] = shards;
  j["sweep_json"] = sweep_json;
  if (!makeOutputDir(out, err)) return failure(err);
  if (!writeFileAtomic(out + "/shard.csv", text, err) ||
      !writeFileAtomic(out + "/shard.json", j.dump(2) + "\n", err))
    return failure(err);
  return 0;
}

}  // namespace forcelab::app
