// forcelab compare RUN... --out DIR: every run's metrics (compare.json) and the overlay of their
// forces with the metrics table (compare.png).
#include "app/front/compare.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app/analysis/log_reader.hpp"
#include "app/front/figures.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/run_outputs.hpp"

namespace forcelab::app {

namespace {

constexpr const char* kCompareUsage =
    "usage: forcelab compare RUN [RUN ...] --out DIR\n"
    "  RUN        a run folder holding log.csv (or a log.csv file itself)\n"
    "  --out DIR  writes DIR/compare.json (every run's metrics, keyed by RUN as given) and\n"
    "             DIR/compare.png (RefForc, MezForc, TrueForc of every run, and the metrics)\n";

int fail(const std::string& msg) {
  std::fprintf(stderr, "forcelab compare: %s\n", msg.c_str());
  return 2;
}

}  // namespace

int runCompare(int argc, char** argv) {
  std::vector<std::string> names;
  std::string out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kCompareUsage, stdout);
      return 0;
    } else if (a == "--out") {
      if (i + 1 >= argc) return fail("--out needs a DIR (see forcelab compare --help)");
      out = argv[++i];
    } else if (a.rfind("--", 0) == 0) {
      return fail("unknown argument '" + a + "' (see forcelab compare --help)");
    } else {
      names.push_back(a);
    }
  }
  if (names.empty()) return fail("needs at least one RUN (see forcelab compare --help)");
  if (out.empty()) return fail("needs --out DIR (see forcelab compare --help)");
  if (std::set<std::string>(names.begin(), names.end()).size() != names.size())
    return fail("a RUN is given twice; allowed each run once");

  // Every log read before anything is written: bad input writes nothing.
  std::vector<analysis::RunSignals> signals(names.size());
  std::vector<std::pair<std::string, analysis::RunMetrics>> metrics;
  namespace fs = std::filesystem;
  for (std::size_t r = 0; r < names.size(); ++r) {
    std::error_code ec;
    std::string path = names[r];
    if (fs::is_directory(path, ec)) path = (fs::path(path) / "log.csv").string();
    if (!fs::is_regular_file(path, ec))
      return fail(names[r] +
                  ": found no log.csv; allowed a run folder holding log.csv, or a "
                  "log.csv file");
    std::string err;
    if (!analysis::readLogCsv(path, signals[r], err)) return fail(err);
    metrics.emplace_back(names[r], analysis::computeMetrics(signals[r]));
  }
  std::string err;
  if (!makeOutputDir(out, err)) return fail(err);
  if (!writeFileAtomic((fs::path(out) / "compare.json").string(), analysis::compareJson(metrics),
                       err)) {
    std::fprintf(stderr, "forcelab compare: %s\n", err.c_str());
    return 1;
  }
  std::vector<CompareRun> runs;
  for (std::size_t r = 0; r < names.size(); ++r)
    runs.push_back(CompareRun{names[r], &signals[r], &metrics[r].second});
  std::vector<std::uint8_t> png;
  if (!renderComparePng(runs, png, err)) {
    std::fprintf(stderr, "forcelab compare: compare.png%s: %s\n",
                 err.find("without the UI") != std::string::npos ? " not drawn" : "", err.c_str());
    // A build without the UI still compares (compare.json), as a sweep still writes results.csv.
    return err.find("without the UI") != std::string::npos ? 0 : 1;
  }
  const std::string_view bytes(reinterpret_cast<const char*>(png.data()), png.size());
  if (!writeFileAtomic((fs::path(out) / "compare.png").string(), bytes, err)) {
    std::fprintf(stderr, "forcelab compare: %s\n", err.c_str());
    return 1;
  }
  return 0;
}

}  // namespace forcelab::app
