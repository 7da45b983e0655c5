// forcelab test PATH... [--jobs N] [--junit FILE] [--out DIR] [--keep-logs] [--set KEY=VALUE]
//                       [--keep-events] [--filter GLOB]
//
// Every scenario with an `expect:` block under the paths (folders searched recursively) runs
// headless through the sweep runner's workers and is judged by its expectations: one line per
// scenario as it finishes (PASS or FAIL, its wall time, the first failed expectation with the
// value measured), then the plain line "N passed, M failed". README, "Scenarios as tests".
#pragma once

#include <string>
#include <vector>

namespace forcelab::app {

/// The command (argv after "test"); returns the exit status: 0 every scenario passed, 4
/// (kExitExpectationFailed) one failed or did not load, 2 invalid command line or no scenario
/// with expectations found, 1 interrupted or a file could not be written.
int runTest(int argc, char** argv);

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

}  // namespace forcelab::app
