// forcelab test: scenarios as tests (README, "Scenarios as tests").
#include "app/front/test_cmd.hpp"

#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "app/analysis/run_judge.hpp"
#include "app/config/scenario.hpp"
#include "app/config/scenario_keys.hpp"
#include "app/front/headless.hpp"
#include "app/front/report.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/run_outputs.hpp"
#include "app/runtime/rt.hpp"
#include "app/runtime/run_fast.hpp"
#include "app/runtime/simulation.hpp"
#include "app/sweep/pool.hpp"

namespace forcelab::app {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int runTestCommand(const cli::Args& a);

constexpr cli::Flag kTestFlags[] = {
    {"--jobs", "N", "worker threads (default: every core)", false, cli::jobCount},
    {"--junit", "FILE", "write JUnit XML: a testsuite per folder, a testcase per scenario", false,
     cli::fileName},
    {"--out", "DIR", "keep log.csv and summary.json of every failed scenario in DIR/PATH/", false,
     cli::folderName},
    {"--keep-logs", "", "... of every scenario (with --out)"},
    {"--set", "KEY=VALUE", "override a scenario key in every scenario (repeatable)", true},
    {"--keep-events", "", "with --set controller.type: keep the original strategy's event gains"},
    {"--filter", "GLOB", "only the scenarios whose path (or file name) matches GLOB", false,
     cli::fileName},
};

constexpr cli::Command kTest{
    .name = "test",
    .mode = "",
    .synopsis =
        "forcelab test PATH... [--jobs N] [--junit FILE] [--out DIR] [--keep-logs]\n"
        "                     [--set KEY=VALUE ...] [--keep-events] [--filter GLOB]\n"
        "  PATH  a scenario file, or a folder searched recursively for scenario files\n"
        "        with an expect: block",
    .positional = "PATH",
    .min_positional = 1,
    .max_positional = -1,
    .flags = kTestFlags,
    .epilog =
        "Prints a line per scenario as it finishes and ends with \"N passed, M failed\". Exit "
        "status:\n0 every scenario passed, 4 one failed (or did not load), 2 invalid command line, "
        "1\ninterrupted or a file could not be written.\n",
    .run = runTestCommand};

/// At most this many entries are looked at in a folder walk (a bound on input-driven loops).
constexpr std::size_t kMaxWalkEntries = 200000;

int usage(const cli::Args& a, const std::string& msg) {
  return cli::invalid(a, msg + " (see forcelab test --help)");
}

/// The scenario file's top-level keys (from the key table: what comes before '.' or '[').
const std::set<std::string>& scenarioTopKeys() {
  static const std::set<std::string> keys = [] {
    std::set<std::string> k;
    for (const auto& e : scenarioKeys()) {
      const std::string key(e.key);
      k.insert(key.substr(0, key.find_first_of(".[")));
    }
    return k;
  }();
  return keys;
}

/// Why a YAML file is not a test ("" when it is one: a scenario map with `expect`).
std::string notATest(const std::string& path) {
  ConfigError ce;
  const std::optional<std::string> text = readConfigFile(path, kMaxScenarioBytes, "scenario", ce);
  if (!text) return "not a scenario: " + ce.message;
  ConfigError ye;
  const std::optional<YAML::Node> root = loadYamlText(*text, path, kMaxScenarioNesting, ye);
  if (!root) {
    // A scenario broken beyond reading still says it is a test: a line that starts `expect:`.
    const bool says_expect =
        text->rfind("expect:", 0) == 0 || text->find("\nexpect:") != std::string::npos;
    return says_expect ? "" : "not a scenario: YAML that cannot be read";
  }
  if (!root->IsMap()) return "not a scenario: not a map of scenario keys";
  bool expect = false;
  for (auto it = root->begin(); it != root->end(); ++it) {
    if (!it->first.IsScalar()) return "not a scenario: a key that is not a name";
    const std::string k = it->first.Scalar();
    if (k == "expect")
      expect = !it->second.IsNull() && !(it->second.IsSequence() && it->second.size() == 0);
    if (!scenarioTopKeys().count(k)) return "not a scenario: key '" + cfg::shorten(k) + "'";
  }
  return expect ? "" : "no expectations";
}

bool yamlName(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".yaml" || e == ".yml";
}

bool matches(const std::string& glob, const std::string& path) {
  if (glob.empty()) return true;
  if (::fnmatch(glob.c_str(), path.c_str(), 0) == 0) return true;
  return glob.find('/') == std::string::npos &&
         ::fnmatch(glob.c_str(), fs::path(path).filename().c_str(), 0) == 0;
}

using Result = TestResult;

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (const char c : oneLine(s)) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

/// The JUnit XML of the results that ran: a testsuite per folder, a testcase per scenario.
std::string junitXml(const std::vector<Result>& results, const std::string& summary) {
  std::map<std::string, std::vector<const Result*>> suites;
  int tests = 0, failures = 0;
  double total = 0;
  for (const Result& r : results) {
    if (!r.ran) continue;
    std::string folder = fs::path(r.path).parent_path().string();
    if (folder.empty()) folder = ".";
    suites[folder].push_back(&r);
    ++tests;
    failures += r.pass ? 0 : 1;
    total += r.wall_s;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"forcelab test\" tests=\"" + std::to_string(tests) + "\" failures=\"" +
       std::to_string(failures) + "\" errors=\"0\" time=\"" + seconds(total) + "\">\n";
  for (const auto& [folder, rs] : suites) {
    int f = 0;
    double t = 0;
    for (const Result* r : rs) {
      f += r->pass ? 0 : 1;
      t += r->wall_s;
    }
    std::string classname = folder;
    std::replace(classname.begin(), classname.end(), '/', '.');
    x += "  <testsuite name=\"" + xmlEscape(folder) + "\" tests=\"" + std::to_string(rs.size()) +
         "\" failures=\"" + std::to_string(f) + "\" errors=\"0\" skipped=\"0\" time=\"" +
         seconds(t) + "\">\n";
    for (const Result* r : rs) {
      x += "    <testcase classname=\"" + xmlEscape(classname) + "\" name=\"" +
           xmlEscape(fs::path(r->path).filename().string()) + "\" file=\"" + xmlEscape(r->path) +
           "\" time=\"" + seconds(r->wall_s) + "\">\n";
      for (const std::string& m : r->failures)
        x += "      <failure message=\"" + xmlEscape(m) + "\" type=\"expectation\">" +
             xmlEscape(m) + "</failure>\n";
      if (!r->summary_line.empty())
        x += "      <system-out>" + xmlEscape(r->summary_line) + "</system-out>\n";
      x += "    </testcase>\n";
    }
    x += "  </testsuite>\n";
  }
  x += "  <system-out>" + xmlEscape(summary) + "</system-out>\n";
  x += "</testsuites>\n";
  return x;
}

/// The folder a scenario's outputs are kept in: DIR/ and its path without the extension (any
/// leading "/" or "../" dropped).
std::string keptDir(const std::string& out, const std::string& path) {
  fs::path rel;
  fs::path p(path);
  p.replace_extension();
  for (const auto& part : p) {
    const std::string s = part.string();
    if (s == "/" || s == ".." || s == "." || s.empty()) continue;
    rel /= part;
  }
  return (fs::path(out) / rel).string();
}

struct Printer {
  std::mutex mu;
  bool tty = progressTerminal();
  std::size_t total = 0, done = 0, passed = 0, failed = 0, running = 0;
  Clock::time_point t0 = Clock::now();
  bool drawn = false;

  void clear() {
    if (drawn) std::fputs("\r\033[K", stderr);
    drawn = false;
  }
  void draw() {
    if (!tty) return;
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    std::fprintf(stderr, "\r\033[Ktest: %zu/%zu done, %zu running, %zu passed, %zu failed, %.1f s",
                 done, total, running, passed, failed, el);
    std::fflush(stderr);
    drawn = true;
  }
  void line(const std::string& s) {
    std::lock_guard<std::mutex> lock(mu);
    clear();
    std::fflush(stderr);
    sayOut(s + "\n");
    draw();
  }
  void tick(std::size_t running_now) {
    std::lock_guard<std::mutex> lock(mu);
    running = running_now;
    draw();
  }
  void end() {
    std::lock_guard<std::mutex> lock(mu);
    clear();
    std::fflush(stderr);
  }
};

/// One scenario of a suite run and judged (runTestSuite's job).
Result runOne(const std::string& path, const TestOptions& o, PowerUpCache& power_ups) {
  Result r;
  r.path = path;
  const auto t0 = Clock::now();
  auto finish = [&] {
    r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.message = r.failures.empty() ? "" : r.failures.front();
    r.pass = r.ran && r.failures.empty();
    return r;
  };
  ScenarioError se;
  const std::optional<Scenario> sc = parseScenario(
      path, o.asset_dir.empty() ? std::string(FORCELAB_ASSET_DIR) : o.asset_dir, se, o.parse);
  if (!sc) {
    r.ran = true;
    r.failures.push_back(se.str());
    return finish();
  }
  Simulation::Options so;
  so.power_ups = &power_ups;
  auto made = Simulation::create(*sc, so);
  if (!made) {
    r.ran = true;
    r.failures.push_back(oneLine(made.error()));
    return finish();
  }
  std::unique_ptr<Simulation> sim = std::move(*made);
  if (stop_signals::requested() || (o.cancel != nullptr && o.cancel->load())) return finish();
  const auto w0 = Clock::now();
  app::runFast(*sim, o.cancel);
  sim->stats().wall_s = std::chrono::duration<double>(Clock::now() - w0).count();
  if (!sim->finished()) return finish();  // interrupted: not a result
  r.ran = true;
  analysis::Judgement v = analysis::judgeRun(*sim);
  for (const ExpectResult& e : v.results) {
    if (e.state != ExpectState::kFail) continue;
    r.failures.push_back("line " + std::to_string(e.line) + ": " + e.text + "; measured " +
                         e.measured_text + (e.why.empty() ? "" : " (" + e.why + ")"));
  }
  if (sim->stats().safety && !v.stop_expected)
    r.failures.insert(r.failures.begin(),
                      "a safety stop the scenario does not expect: " +
                          std::string(control::safetyReasonName(*sim->stats().safety)) +
                          " at t = " + fmt("%.3f", sim->stats().safety_t) + " s");
  const bool keep = !o.out.empty() && (o.keep_logs || !r.failures.empty());
  const std::string dir = keep ? keptDir(o.out, path) : std::string("DIR");
  r.summary_line = runSummaryLine(*sim, dir, analysis::expectSummary(v.results));
  if (keep) {
    const ExpectReport report{&v.results, v.wall_s};
    std::string err;
    if (!writeRunOutputs(*sim, dir, err, false, nullptr, report))
      r.failures.push_back("cannot keep its outputs: " + oneLine(err));
    else
      r.kept = dir;
  }
  r.expectations = std::move(v.results);
  return finish();
}

}  // namespace

bool collectTestFiles(const std::vector<std::string>& paths, const std::string& filter,
                      TestFiles& out, std::string& err) {
  std::set<std::string> seen;
  std::size_t entries = 0;
  auto consider = [&](const fs::path& p) {
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(p, ec);
    if (!seen.insert(ec ? p.string() : canon.string()).second) return;
    const std::string shown = p.lexically_normal().string();
    if (!matches(filter, shown)) {
      out.skipped.push_back({shown, "filtered out"});
      return;
    }
    const std::string why = notATest(shown);
    if (why.empty())
      out.tests.push_back(shown);
    else
      out.skipped.push_back({shown, why});
  };
  for (const std::string& path : paths) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) {
      err = path + ": found no such file or folder; allowed a scenario file or a folder of them";
      return false;
    }
    if (!fs::is_directory(st)) {
      consider(fs::path(path));
      continue;
    }
    std::vector<fs::path> files;
    fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (++entries > kMaxWalkEntries) {
        err = path + ": found more than " + std::to_string(kMaxWalkEntries) +
              " entries; allowed a smaller folder";
        return false;
      }
      std::error_code fe;
      if (it->is_regular_file(fe) && yamlName(it->path())) files.push_back(it->path());
    }
    if (ec) {
      err = path + ": found a folder that cannot be read (" + ec.message() + ")";
      return false;
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) consider(f);
  }
  return true;
}

bool runTestSuite(const std::vector<std::string>& files, int jobs, const TestOptions& o,
                  std::vector<TestResult>& results,
                  const std::function<void(const TestResult&)>& on_result,
                  const std::function<void(const sweep::PoolStatus&)>& tick, double period_s,
                  std::string& err, const std::function<void(const std::string&)>& notice) {
  results.assign(files.size(), TestResult{});
  PowerUpCache power_ups;  // scenarios of the same arm and world power up once (same bytes)
  auto job = [&](std::size_t k) {
    Result r = runOne(files[k], o, power_ups);
    if (r.ran && on_result) on_result(r);
    results[k] = std::move(r);
    return o.cancel == nullptr || !o.cancel->load();  // a stop signal: the pool stops by itself
  };
  return sweep::runPool(files.size(), jobs, job, tick, period_s, err, notice);
}

namespace {

int runTestCommand(const cli::Args& a) {
  const std::vector<std::string>& paths = a.positional();
  const std::string junit = a.value("--junit"), out = a.value("--out"),
                    filter = a.value("--filter");
  const bool keep_logs = a.has("--keep-logs");
  const int jobs = a.has("--jobs") ? std::stoi(a.value("--jobs")) : 0;
  ParseOptions parse;
  parse.keep_events = a.has("--keep-events");
  if (ConfigError ce; !addOverrides(parse.overrides, a.values("--set"), ce))
    return cli::invalid(a, ce.str());
  if (keep_logs && out.empty()) return usage(a, "--keep-logs needs --out DIR");
  std::string err;
  if (!out.empty() && !checkOutputDir(out, err)) return usage(a, err);
  if (!junit.empty()) {
    const fs::path parent = fs::absolute(fs::path(junit)).parent_path();
    std::error_code ec;
    if (!fs::is_directory(parent, ec) || ::access(parent.c_str(), W_OK | X_OK) != 0 ||
        fs::is_directory(junit, ec))
      return usage(a, "--junit " + junit + ": found no writable folder to write the file in; " +
                          "allowed a file in an existing, writable folder");
  }
  TestFiles files;
  if (!collectTestFiles(paths, filter, files, err)) return usage(a, err);
  if (!files.skipped.empty()) {
    std::map<std::string, std::vector<std::string>> by;
    for (const auto& s : files.skipped)
      by[s.why.rfind("not a scenario", 0) == 0 ? "not a scenario" : s.why].push_back(s.path);
    std::string msg = "skipped " + std::to_string(files.skipped.size()) + " file" +
                      (files.skipped.size() == 1 ? "" : "s") + ":";
    bool first = true;
    for (const auto& [why, list] : by) {
      msg += std::string(first ? " " : "; ") + std::to_string(list.size()) + " " + why + " (";
      for (std::size_t k = 0; k < list.size() && k < 5; ++k) msg += (k ? ", " : "") + list[k];
      if (list.size() > 5) msg += ", ...";
      msg += ")";
      first = false;
    }
    std::fprintf(stderr, "forcelab test: %s\n", oneLine(msg).c_str());
  }
  if (files.tests.empty())
    return usage(a, "found no scenario with expectations under the paths given");

  TestOptions options;
  options.parse = parse;
  options.out = out;
  options.keep_logs = keep_logs;
  std::vector<Result> results;
  Printer printer;
  printer.total = files.tests.size();
  auto report = [&](const Result& r) {
    {
      std::lock_guard<std::mutex> lock(printer.mu);
      ++printer.done;
      (r.pass ? printer.passed : printer.failed) += 1;
    }
    std::string line =
        std::string(r.pass ? "PASS" : "FAIL") + "  " + fmt("%6.2f", r.wall_s) + " s  " + r.path;
    if (!r.pass) line += ": " + r.message;
    if (r.failures.size() > 1) line += " (and " + std::to_string(r.failures.size() - 1) + " more)";
    if (!r.kept.empty() && !r.pass) line += "; kept in " + r.kept;
    printer.line(line);
  };
  auto tick = [&](const sweep::PoolStatus& p) { printer.tick(p.running); };
  std::string pool_err;
  const bool complete = runTestSuite(
      files.tests, jobs, options, results, report, tick, 0.25, pool_err, [](const std::string& n) {
        std::fprintf(stderr, "forcelab test: note: %s\n", oneLine(n).c_str());
      });
  printer.end();
  if (!pool_err.empty()) {
    std::fprintf(stderr, "forcelab test: %s\n", oneLine(pool_err).c_str());
    return 1;
  }
  std::size_t passed = 0, failed = 0, not_run = 0;
  for (const Result& r : results) {
    if (!r.ran)
      ++not_run;
    else
      (r.pass ? passed : failed) += 1;
  }
  const std::string summary =
      std::to_string(passed) + " passed, " + std::to_string(failed) + " failed";
  int status = failed > 0 ? kExitExpectationFailed : 0;
  if (!complete || not_run > 0) {
    std::fprintf(stderr, "forcelab test: interrupted by %s: %zu scenario%s not run\n",
                 stop_signals::name(stop_signals::signal()), not_run, not_run == 1 ? "" : "s");
    if (status == 0) status = 1;
  }
  if (!junit.empty() && !writeFileAtomic(junit, junitXml(results, summary), err)) {
    sayError(err);
    status = 1;
  }
  if (!sayOut(summary + "\n")) status = 1;
  return status;
}

}  // namespace

const cli::Command& testCommand() { return kTest; }

}  // namespace forcelab::app
