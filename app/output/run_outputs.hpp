// What a run writes: DIR/log.csv (app/output/log_csv.hpp) and DIR/summary.json.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "app/runtime/simulation.hpp"

namespace forcelab::app {

/// What a desktop session adds to summary.json ("session"): the live Figure 3 over its last
/// window, the UI's frame rate, the window and display sizes.
struct SessionSummary {
  struct Routine {
    std::string name;
    double mean_us = 0, p99_us = 0, max_us = 0;
  };
  std::vector<Routine> routines;
  double window_s = 0;
  double ui_frame_ms = 0, ui_fps = 0;
  int window_w = 0, window_h = 0, display_w = 0, display_h = 0;
  /// The control thread over the whole session (its TimingStats): cycles, overruns, deadlines
  /// missed after them, and the period jitter's percentiles (start - deadline).
  struct Loop {
    std::uint64_t cycles = 0, overruns = 0, missed = 0;
    double jitter_p50_us = 0, jitter_p99_us = 0, jitter_p999_us = 0, jitter_max_us = 0;
  };
  Loop loop;
};

/// The run's expectations as judged (app/analysis/run_judge.hpp), for summary.json.
struct ExpectReport {
  const std::vector<ExpectResult>* results = nullptr;
  double wall_s = 0;  // s the evaluation took
};

/// summary.json's `expectations` list alone, as JSON text (forcelab.test's per-scenario results).
std::string expectationsJson(const std::vector<ExpectResult>& results);

/// summary.json's text (the contract's keys and forcelab's additions; `expectations` lists each
/// check with its line, text, state, pass and measured value).
std::string summaryJson(const Simulation& sim, const SessionSummary* session = nullptr,
                        const ExpectReport& expect = {});

/// Creates `dir` if missing and writes summary.json and log.csv into it: both are written, synced
/// and closed into their temporaries first (a full disk or a file-size limit fails here, leaving
/// the folder as it was), then renamed (should the second rename fail, the first file is removed
/// again: never a log.csv without its summary.json). `live`: the control thread is still running
/// (an export). False with `err` (one line naming the file).
bool writeRunOutputs(const Simulation& sim, const std::string& dir, std::string& err,
                     bool live = false, const SessionSummary* session = nullptr,
                     const ExpectReport& expect = {});

/// The same from a run's summary.json text and its log, once the simulation is gone (the Python
/// module's Run.write).
bool writeRunOutputs(const std::string& summary_json, const RunLog& log, int joints,
                     const std::string& dir, std::string& err, bool live = false);

/// Checks, before a run, that `dir` can hold the outputs: its path fits the system's limits
/// (PATH_MAX, NAME_MAX), each folder on it as the kernel walks it is a folder ("file/../out" is
/// refused), it is a folder the process may write in or it can be created (its nearest existing
/// ancestor is such a folder), none of `files` in it is a folder, and a probe file (or folder)
/// can really be created and removed there (/proc, /sys, a read-only mount). Creates nothing else.
/// False with `err` ("--out DIR: found ...; allowed ...").
bool checkOutputDir(const std::string& dir, std::string& err,
                    std::initializer_list<const char*> files = {"log.csv", "summary.json"});

/// checkOutputDir, then creates `dir` (and the folders above it) if missing: just before the
/// outputs are written.
bool makeOutputDir(const std::string& dir, std::string& err,
                   std::initializer_list<const char*> files = {"log.csv", "summary.json"});

}  // namespace forcelab::app
