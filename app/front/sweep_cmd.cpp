// forcelab sweep SPEC.yaml --out DIR [--jobs N] [--shard K/N] [--keep-logs] [--set KEY=VALUE]
// forcelab sweep --merge SHARD_DIR... --out DIR
// forcelab sweep SPEC.yaml --points
//
// A whole sweep writes DIR/results.csv, DIR/sweep.json and DIR/map.png. A shard writes
// DIR/shard.csv (its rows, each after its point index) and DIR/shard.json (which shard, and the
// sweep.json text of the whole sweep); --merge checks that the shards are one sweep's, all there
// once, and writes the same three files a whole run writes, byte for byte.
#include "app/front/sweep_cmd.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/config/expectations.hpp"
#include "app/config/scenario.hpp"
#include "app/front/figures.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/run_outputs.hpp"
#include "app/runtime/rt.hpp"
#include "app/sweep/prepare.hpp"
#include "app/sweep/results.hpp"
#include "app/sweep/runner.hpp"
#include "app/sweep/shard.hpp"
#include "app/sweep/spec.hpp"
#include "control/model/paper_signals.hpp"

namespace forcelab::app {

namespace {

namespace fs = std::filesystem;
namespace an = analysis;

std::string shardCheck(std::string_view v) {
  return sweep::parseShardArg(std::string(v)) ? ""
                                              : cli::refused(v, "K/N with 0 <= K < N, such as 0/4");
}

int runSweep(const cli::Args& a);
int runMerge(const cli::Args& a);

constexpr cli::Flag kSweepFlags[] = {
    {"--out", "DIR",
     "DIR/results.csv, DIR/sweep.json, DIR/map.png (a shard: DIR/shard.csv and\nDIR/shard.json)",
     false, cli::folderName},
    {"--jobs", "N", "worker threads (default: every core)", false, cli::jobCount},
    {"--shard", "K/N", "run only the points whose index mod N is K, and write a shard", false,
     shardCheck},
    {"--keep-logs", "", "also write every run's log as DIR/logs/INDEX.csv"},
    {"--set", "KEY=VALUE", "override a scenario key in every point (before the axes)", true},
    {"--points", "", "print the number of points and exit"},
};

constexpr cli::Command kSweep{
    .name = "sweep",
    .mode = "",
    .synopsis =
        "forcelab sweep SPEC.yaml --out DIR [--jobs N] [--shard K/N] [--keep-logs]\n"
        "                      [--set KEY=VALUE ...]\n"
        "       forcelab sweep SPEC.yaml --points\n"
        "       forcelab sweep --merge SHARD_DIR... --out DIR   (see sweep --merge --help)\n"
        "  SPEC.yaml  scenario, seeds, axes and map of the sweep (README, \"Sweeps\")",
    .positional = "SPEC.yaml",
    .min_positional = 1,
    .max_positional = 1,
    .flags = kSweepFlags,
    .epilog = "",
    .run = runSweep};

constexpr cli::Flag kMergeFlags[] = {
    {"--out", "DIR", "DIR/results.csv, DIR/sweep.json and DIR/map.png of the whole sweep", false,
     cli::folderName},
};

constexpr cli::Command kMerge{
    .name = "sweep",
    .mode = "--merge",
    .synopsis =
        "forcelab sweep --merge SHARD_DIR... --out DIR\n"
        "  SHARD_DIR  a folder a shard wrote (forcelab sweep --shard K/N), holding\n"
        "             shard.csv and shard.json; every shard of the sweep once",
    .positional = "SHARD_DIR",
    .min_positional = 1,
    .max_positional = -1,
    .flags = kMergeFlags,
    .epilog = "",
    .run = runMerge};

constexpr std::initializer_list<const char*> kWholeFiles = {"results.csv", "sweep.json", "map.png"};
constexpr std::initializer_list<const char*> kShardFiles = {"shard.csv", "shard.json"};

std::string interruptedWhile(const char* what) {
  return std::string("interrupted by ") + stop_signals::name(stop_signals::signal()) + " while " +
         what + "; nothing written";
}

/// The whole sweep's three files, from its results text and those rows parsed (a single run and a
/// merge alike). Everything is drawn before anything is written.
int writeWhole(const cli::Args& a, const sweep::Spec& spec, const std::string& sweep_json,
               const std::string& results_text, const sweep::Results& parsed,
               const std::string& out) {
  std::string err;
  std::vector<std::uint8_t> png;
  FigureError fe;
  const bool have_png = renderMapPng(spec, parsed, png, fe, a.who());
  if (!have_png && fe.kind != FigureError::kNoUi)
    return cli::failure(a, "map.png: " + fe.message + "; nothing written");
  if (stop_signals::requested()) return cli::failure(a, interruptedWhile("drawing map.png"));
  if (!makeOutputDir(out, err, kWholeFiles)) return cli::failure(a, err);
  if (!writeFileAtomic(out + "/results.csv", results_text, err) ||
      !writeFileAtomic(out + "/sweep.json", sweep_json, err))
    return cli::failure(a, err);
  if (!have_png) {
    cli::say(a, "map.png not drawn: " + fe.message);
    return 0;
  }
  if (!writeFileAtomic(out + "/map.png",
                       std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                       err))
    return cli::failure(a, err);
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

/// The spec, its base scenario (valid with the fixed overrides: it sizes the metric columns) and
/// its axes (each must have a value the scenario accepts): sweep::prepareSweep, shared with the
/// Python module. 0, or the exit status already reported.
int loadSweep(const cli::Args& a, std::optional<sweep::Prepared>& l) {
  ConfigError ce;
  l = sweep::prepareSweep(a.positional().front(), a.values("--set"), FORCELAB_ASSET_DIR, ce);
  if (stop_signals::requested()) return cli::failure(a, interruptedWhile("checking the axes"));
  if (!l) return cli::invalid(a, ce.str());
  return 0;
}

/// Runs the points; 0, or the exit status already reported (an interrupt, a log not written, no
/// worker thread).
int runPoints(const cli::Args& a, const sweep::Prepared& l, const std::string& out,
              std::vector<sweep::PointResult>& results) {
  sweep::RunOptions ro;
  if (a.has("--jobs")) ro.jobs = std::stoi(a.value("--jobs"));
  if (a.has("--shard")) std::tie(ro.shard, ro.shards) = *sweep::parseShardArg(a.value("--shard"));
  bool made_logs = false;
  if (a.has("--keep-logs")) {
    ro.logs_dir = (fs::path(out) / "logs").string();
    std::error_code ec;
    made_logs = fs::create_directories(ro.logs_dir, ec);
    if (ec)
      return cli::invalid(a, "--keep-logs: cannot create " + ro.logs_dir + ": " + ec.message());
  }
  ProgressPrinter printer;
  printer.by_expectations = l.spec.by_expectations;
  ro.progress = [&printer](const sweep::Progress& p) { printer(p); };
  ro.notice = [&a](const std::string& n) { cli::say(a, "note: " + n); };
  const sweep::Runner runner(l.spec, l.base_text, FORCELAB_ASSET_DIR, l.metric_axes);
  std::string err;
  if (runner.runAll(ro, results, err)) return 0;  // SIGINT/SIGTERM: the program's handler
  if (!stop_signals::requested()) return cli::failure(a, err);
  // The logs the finished points wrote (an invalid point has a row but no log).
  std::size_t logs = 0;
  std::error_code ec;
  if (!ro.logs_dir.empty())
    for (const auto& e : fs::directory_iterator(ro.logs_dir, ec))
      logs += e.path().extension() == ".csv" ? 1 : 0;
  if (!ro.logs_dir.empty() && logs == 0 && made_logs) fs::remove(ro.logs_dir, ec);
  std::string msg = std::string("interrupted by ") + stop_signals::name(stop_signals::signal()) +
                    ": no results written";
  if (!ro.logs_dir.empty() && logs > 0)
    msg += " (the logs of the " + std::to_string(logs) + " points that finished are in " +
           ro.logs_dir + ")";
  return cli::failure(a, msg);
}

/// A shard's two files.
int writeShard(const cli::Args& a, const sweep::Prepared& l,
               const std::vector<sweep::PointResult>& results, const std::string& out) {
  const auto [shard, shards] = *sweep::parseShardArg(a.value("--shard"));
  std::string text = "index," + sweep::resultsHeader(l.spec, l.metric_axes);
  for (const auto& r : results) text += std::to_string(r.index) + "," + r.row;
  std::string err;
  if (!makeOutputDir(out, err, kShardFiles)) return cli::failure(a, err);
  if (!writeFileAtomic(out + "/shard.csv", text, err) ||
      !writeFileAtomic(out + "/shard.json",
                       sweep::shardJson(shard, shards, sweep::sweepJson(l.spec)), err))
    return cli::failure(a, err);
  return 0;
}

int runSweep(const cli::Args& a) {
  const bool points_only = a.has("--points");
  if (!a.has("--out") && !points_only)
    return cli::invalid(a,
                        "found no --out DIR; allowed forcelab sweep SPEC.yaml --out DIR (or "
                        "--points) (see forcelab sweep --help)");
  std::optional<sweep::Prepared> prep;
  if (const int rc = loadSweep(a, prep); rc != 0) return rc;
  const sweep::Prepared& l = *prep;
  if (points_only) {
    std::printf("%zu\n", l.spec.points());
    return 0;
  }
  const std::string out = a.value("--out");
  const bool sharded = a.has("--shard");
  std::string err;
  if (!checkOutputDir(out, err, sharded ? kShardFiles : kWholeFiles)) return cli::invalid(a, err);
  std::vector<sweep::PointResult> results;
  if (const int rc = runPoints(a, l, out, results); rc != 0) return rc;
  if (sharded) return writeShard(a, l, results, out);
  std::string text = sweep::resultsHeader(l.spec, l.metric_axes);
  for (const auto& r : results) text += r.row;
  sweep::Results parsed;
  if (!sweep::parseResults(text, out + "/results.csv", parsed, err)) {
    if (stop_signals::requested()) return cli::failure(a, interruptedWhile("writing the results"));
    return cli::failure(a, "internal: " + err);
  }
  return writeWhole(a, l.spec, sweep::sweepJson(l.spec), text, parsed, out);
}

int runMerge(const cli::Args& a) {
  if (!a.has("--out"))
    return cli::invalid(a,
                        "found no --out DIR; allowed forcelab sweep --merge SHARD_DIR... --out DIR "
                        "(see forcelab sweep --merge --help)");
  const std::string out = a.value("--out");
  std::string err;
  if (!checkOutputDir(out, err, kWholeFiles)) return cli::invalid(a, err);
  sweep::Merged m;
  ConfigError ce;
  if (!sweep::mergeShards(a.positional(), m, ce)) {
    if (stop_signals::requested()) return cli::failure(a, interruptedWhile("merging the shards"));
    return cli::invalid(a, ce.str());
  }
  return writeWhole(a, m.spec, m.sweep_json, m.results_text, m.results, out);
}

}  // namespace

const cli::Command& sweepCommand() { return kSweep; }
const cli::Command& sweepMergeCommand() { return kMerge; }

}  // namespace forcelab::app
