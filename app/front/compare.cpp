// forcelab compare RUN... --out DIR: every run's metrics (compare.json) and the overlay of their
// forces with the metrics table (compare.png). Everything is read, computed and drawn before the
// first byte is written: bad input, a figure over the size limit or a signal writes nothing.
#include "app/front/compare.hpp"

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app/analysis/log_reader.hpp"
#include "app/config/validate.hpp"
#include "app/front/figures.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/run_outputs.hpp"
#include "app/runtime/rt.hpp"

namespace forcelab::app {

namespace {

namespace fs = std::filesystem;

int runCompare(const cli::Args& a);

constexpr cli::Flag kCompareFlags[] = {
    {"--out", "DIR",
     "writes DIR/compare.json (every run's metrics, keyed by RUN as given) and\nDIR/compare.png "
     "(RefForc, MezForc, TrueForc of every run, and the metrics)",
     false, cli::folderName},
};

constexpr cli::Command kCompare{
    .name = "compare",
    .mode = "",
    .synopsis =
        "forcelab compare RUN [RUN ...] --out DIR\n"
        "  RUN   a run folder holding log.csv (or a log.csv file itself)",
    .positional = "RUN",
    .min_positional = 1,
    .max_positional = -1,
    .flags = kCompareFlags,
    .epilog = "Names and cells that are not UTF-8 are written to compare.json as \\xNN.\n",
    .run = runCompare};

/// The run's log file: RUN itself, or RUN/log.csv.
std::string logOf(const std::string& run) {
  std::error_code ec;
  if (fs::is_directory(run, ec)) return (fs::path(run) / "log.csv").string();
  return run;
}

/// Reads every run; 0, or the exit status of the problem already reported.
int readRuns(const cli::Args& a, std::vector<analysis::RunSignals>& signals,
             std::vector<std::pair<std::string, analysis::RunMetrics>>& metrics) {
  const std::vector<std::string>& names = a.positional();
  signals.resize(names.size());
  for (std::size_t r = 0; r < names.size() && !stop_signals::requested(); ++r) {
    const std::string path = logOf(names[r]);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      return cli::invalid(a, names[r] +
                                 ": found no log.csv; allowed a run folder holding log.csv, or a "
                                 "log.csv file");
    std::string err;
    if (!analysis::readLogCsv(path, signals[r], err)) {
      if (stop_signals::requested()) break;
      return cli::invalid(a, err);
    }
    metrics.emplace_back(names[r], analysis::computeMetrics(signals[r]));
  }
  if (stop_signals::requested())
    return cli::failure(a, std::string("interrupted by ") +
                               stop_signals::name(stop_signals::signal()) +
                               " while reading the runs; nothing written");
  return 0;
}

/// compare.json's runs with every name and cell as UTF-8 (JSON holds only Unicode text).
std::vector<std::pair<std::string, analysis::RunMetrics>> jsonSafe(
    std::vector<std::pair<std::string, analysis::RunMetrics>> runs) {
  for (auto& [name, m] : runs) {
    name = utf8Escaped(name);
    for (std::string& c : m.controllers) c = utf8Escaped(c);
    if (m.safety_stop) m.safety_stop = utf8Escaped(*m.safety_stop);
  }
  return runs;
}

int runCompare(const cli::Args& a) {
  const std::vector<std::string>& names = a.positional();
  if (!a.has("--out"))
    return cli::invalid(a,
                        "found no --out DIR; allowed forcelab compare RUN [RUN ...] --out DIR (see "
                        "forcelab compare --help)");
  if (std::set<std::string>(names.begin(), names.end()).size() != names.size())
    return cli::invalid(a, "found a RUN given twice; allowed each run once");
  const std::string out = a.value("--out");
  std::string err;
  if (!checkOutputDir(out, err, {"compare.json", "compare.png"})) return cli::invalid(a, err);

  std::vector<analysis::RunSignals> signals;
  std::vector<std::pair<std::string, analysis::RunMetrics>> metrics;
  if (const int rc = readRuns(a, signals, metrics); rc != 0) return rc;
  const auto safe = jsonSafe(metrics);
  const std::string json = analysis::compareJson(safe);

  std::vector<CompareRun> runs;
  for (std::size_t r = 0; r < names.size(); ++r)
    runs.push_back(CompareRun{safe[r].first, &signals[r], &metrics[r].second});
  std::vector<std::uint8_t> png;
  FigureError fe;
  const bool have_png = renderComparePng(runs, png, fe, a.who());
  if (!have_png && fe.kind == FigureError::kTooLarge) return cli::invalid(a, fe.message);
  if (!have_png && fe.kind == FigureError::kFailed)
    return cli::failure(a, "compare.png: " + fe.message + "; nothing written");
  if (stop_signals::requested())
    return cli::failure(a, std::string("interrupted by ") +
                               stop_signals::name(stop_signals::signal()) + "; nothing written");

  if (!makeOutputDir(out, err, {"compare.json", "compare.png"})) return cli::failure(a, err);
  if (!writeFileAtomic((fs::path(out) / "compare.json").string(), json, err))
    return cli::failure(a, err);
  if (!have_png) {
    // A build without the UI still compares (compare.json), as a sweep still writes results.csv.
    cli::say(a, "compare.png not drawn: " + fe.message);
    return 0;
  }
  const std::string_view bytes(reinterpret_cast<const char*>(png.data()), png.size());
  if (!writeFileAtomic((fs::path(out) / "compare.png").string(), bytes, err))
    return cli::failure(a, err);
  return 0;
}

}  // namespace

const cli::Command& compareCommand() { return kCompare; }

}  // namespace forcelab::app
