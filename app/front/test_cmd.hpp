// forcelab test PATH... [--jobs N] [--junit FILE] [--out DIR] [--keep-logs] [--set KEY=VALUE]
//                       [--keep-events] [--filter GLOB]
//
// Every scenario with an `expect:` block under the paths (folders searched recursively) runs
// headless through the sweep runner's workers and is judged by its expectations: one line per
// scenario as it finishes (PASS or FAIL, its wall time, the first failed expectation with the
// value measured), then the plain line "N passed, M failed". README, "Scenarios as tests".
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "app/config/expectations.hpp"
#include "app/config/overrides.hpp"
#include "app/front/args.hpp"
#include "app/sweep/pool.hpp"

namespace forcelab::app {

/// `forcelab test PATH...`: its flags, its usage and what runs it (cli::dispatch). Its exit
/// status: 0 every scenario passed, 4 (kExitExpectationFailed) one failed or did not load, 2
/// invalid command line or no scenario with expectations found, 1 interrupted or a file could not
/// be written.
const cli::Command& testCommand();

/// What a folder walk found: the scenario files with expectations, and every other YAML file
/// with why it was skipped ("no expectations", "not a scenario: ...", "filtered out").
struct TestFiles {
  std::vector<std::string> tests;
  struct Skipped {
    std::string path, why;
  };
  std::vector<Skipped> skipped;
};
/// Collects the files under `paths` (folders recursed, sorted; each file once), keeping those
/// whose path or name matches `filter` (a shell glob; empty: all). False with `err` when a path
/// does not exist.
bool collectTestFiles(const std::vector<std::string>& paths, const std::string& filter,
                      TestFiles& out, std::string& err);

/// How the scenarios of a suite run (forcelab test's options; the Python module's forcelab.test).
struct TestOptions {
  ParseOptions parse;      // --set, --keep-events: applied to every scenario
  std::string out;         // "": keep nothing; else each failed scenario's outputs in out/PATH/
  bool keep_logs = false;  // ... and every passed one's
  std::string asset_dir;   // where relative arm and mesh paths are looked up ("": the build's)
  const std::atomic<bool>* cancel = nullptr;  // a front end's own stop (the Python Ctrl-C)
};

/// One scenario run as a test and judged by its expectations.
struct TestResult {
  std::string path;
  bool ran = false;  // finished (an interrupted run is not reported)
  bool pass = false;
  double wall_s = 0;
  std::string message;                     // a failure's first line ("" when it passed)
  std::vector<std::string> failures;       // every failed expectation (or the load error, the stop)
  std::string summary_line;                // the headless run's stdout line
  std::string kept;                        // the folder its outputs went to
  std::vector<ExpectResult> expectations;  // each expectation judged, in the file's order
};

/// Runs `files` on the sweep runner's workers (sweep::runPool: `jobs` threads, 0 every core),
/// each as forcelab test runs it; `results` has one entry per file, in order. `on_result` is
/// called on a worker as each scenario finishes (not for one interrupted), `tick` on the calling
/// thread every `period_s`, `notice` with a line for the user (fewer workers than asked). True
/// when every scenario ran (false: a stop signal or o.cancel, or no worker thread: `err`).
bool runTestSuite(const std::vector<std::string>& files, int jobs, const TestOptions& o,
                  std::vector<TestResult>& results,
                  const std::function<void(const TestResult&)>& on_result,
                  const std::function<void(const sweep::PoolStatus&)>& tick, double period_s,
                  std::string& err, const std::function<void(const std::string&)>& notice = {});

}  // namespace forcelab::app
