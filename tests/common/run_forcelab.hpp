// Helpers for tests that run the real forcelab program: write a scenario, run it, read its outputs.
// Where the program and assets are is compiled in; FORCELAB_BIN, FORCELAB_ASSETS and
// FORCELAB_SOURCE override it.
#pragma once

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace forcelab::testing {

inline std::string env(const char* name, const char* fallback = "") {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}
// The build compiles in where the program and the assets are (tests/CMakeLists.txt); the
// environment variables override them (to test another build of the program).
#ifndef FORCELAB_TEST_BIN
#define FORCELAB_TEST_BIN "build/bin/forcelab"
#endif
#ifndef FORCELAB_TEST_SOURCE
#define FORCELAB_TEST_SOURCE "."
#endif
inline std::string forcelabBin() { return env("FORCELAB_BIN", FORCELAB_TEST_BIN); }
inline std::string assetDir() { return env("FORCELAB_ASSETS", FORCELAB_ASSET_DIR); }
inline std::string sourceDir() { return env("FORCELAB_SOURCE", FORCELAB_TEST_SOURCE); }

/// A fresh temporary folder, removed at destruction.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag = "forcelab") {
    std::string tmpl = (std::filesystem::temp_directory_path() / (tag + "-XXXXXX")).string();
    char* p = mkdtemp(tmpl.data());
    path = p ? p : tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
inline std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct RunResult {
  int status = -1;  // exit status; -1 if killed by a signal
  int signal = 0;
  std::string err;  // stderr
  std::string out;  // stdout
};

/// Runs the shell command `cmd` with stdout and stderr captured into `io`'s files.
inline RunResult runCaptured(const TempDir& io, const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  RunResult r;
  if (WIFEXITED(rc)) {
    r.status = WEXITSTATUS(rc);
  } else if (WIFSIGNALED(rc)) {
    r.signal = WTERMSIG(rc);
  }
  r.out = readText(io.file("out"));
  r.err = readText(io.file("err"));
  return r;
}

/// Runs forcelab with `args` (already shell-quoted as needed).
inline RunResult runForcelab(const std::string& args, const std::string& env_prefix = "") {
  TempDir io("forcelab-io");
  return runCaptured(io, env_prefix + " '" + forcelabBin() + "' " + args + " >'" + io.file("out") +
                             "' 2>'" + io.file("err") + "'");
}

/// Runs a shell command line (/bin/sh -c) with stdout and stderr captured; `status` is the shell's
/// exit status (a process the shell waited for and that died of signal N gives 128 + N).
inline RunResult runShell(const std::string& command) {
  TempDir io("forcelab-io");
  return runCaptured(io,
                     "{ " + command + "\n} >'" + io.file("out") + "' 2>'" + io.file("err") + "'");
}

/// `s` quoted for the shell.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// log.csv as columns by name.
struct Log {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> col;
  std::vector<std::string> controller;  // the text columns
  std::vector<std::string> event;
  std::vector<std::string> safety;  // the safety column (empty, or the stop's reason)
  size_t rows = 0;
  const std::vector<double>& operator[](const std::string& n) const { return col.at(n); }
};

inline Log readLog(const std::string& path) {
  Log log;
  std::ifstream f(path);
  std::string line;
  if (!std::getline(f, line)) return log;
  {
    std::stringstream ss(line);
    std::string n;
    while (std::getline(ss, n, ',')) log.names.push_back(n);
  }
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string v;
    const std::size_t safety_rows = log.safety.size();
    for (size_t i = 0; i < log.names.size() && std::getline(ss, v, ','); ++i) {
      if (log.names[i] == "controller") {
        log.controller.push_back(v);
      } else if (log.names[i] == "event") {
        log.event.push_back(v);
      } else if (log.names[i] == "safety") {
        log.safety.push_back(v);
      } else {
        log.col[log.names[i]].push_back(v.empty() ? 0.0 : std::strtod(v.c_str(), nullptr));
      }
    }
    if (log.safety.size() == safety_rows) log.safety.emplace_back();  // an empty last field
    ++log.rows;
    // A trailing empty field (no event) is not read by getline: keep the column aligned.
    if (log.event.size() < log.rows) log.event.emplace_back();
  }
  return log;
}

inline nlohmann::json readSummary(const std::string& path) {
  return nlohmann::json::parse(readText(path), nullptr, false);
}

/// A scenario in a few lines: the arm line (absolute URDF path, start pose above the table) plus
/// `body`; every other key takes its documented default.
inline std::string scenarioText(const std::string& body) {
  return "arm: {model: " + assetDir() +
         "/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}\n" + body;
}

/// Writes a scenario into dir and runs it headless; the outputs land in dir/out.
struct ScenarioRun {
  RunResult result;
  Log log;
  nlohmann::json summary;
};

inline ScenarioRun runScenario(const TempDir& dir, const std::string& yaml,
                               const std::string& extra_args = "") {
  const std::string sc = dir.file("scenario.yaml");
  writeText(sc, yaml);
  ScenarioRun r;
  r.result = runForcelab("--headless --scenario '" + sc + "' --out '" + dir.file("out") + "' " +
                         extra_args);
  if (std::filesystem::exists(dir.file("out/log.csv"))) r.log = readLog(dir.file("out/log.csv"));
  if (std::filesystem::exists(dir.file("out/summary.json")))
    r.summary = readSummary(dir.file("out/summary.json"));
  return r;
}

}  // namespace forcelab::testing

// ---- Signal analysis on a Log (for the findings tests) ---------------------------------------
namespace forcelab::testing {

/// Samples of column `name` with t in [t0, t1).
inline std::vector<double> window(const Log& log, const std::string& name, double t0, double t1) {
  std::vector<double> out;
  const auto& t = log["t"];
  const auto& v = log[name];
  for (size_t i = 0; i < t.size() && i < v.size(); ++i) {
    if (t[i] >= t0 && t[i] < t1) out.push_back(v[i]);
  }
  return out;
}
inline double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}
inline double stddev(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return x.empty() ? 0.0 : std::sqrt(s / static_cast<double>(x.size()));
}
inline double maxOf(const std::vector<double>& x) {
  double m = -1e300;
  for (double v : x) m = std::max(m, v);
  return m;
}
/// Time of the first row where column `name` is >= `level`; -1 if none.
inline double firstTime(const Log& log, const std::string& name, double level = 0.5) {
  const auto& t = log["t"];
  const auto& v = log[name];
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] >= level) return t[i];
  }
  return -1;
}
/// Linear interpolation of column `name` at time tq (clamped to the log).
inline double at(const Log& log, const std::string& name, double tq) {
  const auto& t = log["t"];
  const auto& v = log[name];
  if (t.empty()) return 0;
  if (tq <= t.front()) return v.front();
  if (tq >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), tq);
  const size_t i = static_cast<size_t>(it - t.begin());
  const double w = (tq - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}
/// The delay d in [0, max_delay] that best explains `lagging`(t) = `leading`(t - d) over the rows
/// with t in [t0, t1), by least squares on a grid of step `res` (the peak of the cross-correlation
/// for signals of equal amplitude). `leading` is interpolated between rows, so d need not be a
/// whole number of cycles.
inline double delayBetween(const Log& log, const std::string& leading, const std::string& lagging,
                           double t0, double t1, double max_delay, double res) {
  const auto& t = log["t"];
  const auto& y = log[lagging];
  double best_d = 0, best = 1e300;
  for (double d = 0; d <= max_delay + 1e-12; d += res) {
    double s = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] < t0 || t[i] >= t1) continue;
      const double e = y[i] - at(log, leading, t[i] - d);
      s += e * e;
    }
    if (s < best) {
      best = s;
      best_d = d;
    }
  }
  return best_d;
}
/// Number of 1 -> 0 transitions of the contact column from row time t0 on.
inline int contactLossesAfter(const Log& log, double t0) {
  const auto& t = log["t"];
  const auto& c = log["contact"];
  int n = 0;
  for (size_t i = 1; i < c.size(); ++i) {
    if (t[i] >= t0 && c[i - 1] > 0.5 && c[i] < 0.5) ++n;
  }
  return n;
}

/// A scenario input entry: at time t, the z deflection d and every other axis at rest.
inline std::string stickZ(double t, double d) {
  char b[96];
  std::snprintf(b, sizeof b, "  - {t: %g, axes: [0, 0, %g, 0, 0, 0]}\n", t, d);
  return b;
}
/// summary.json's contact losses (-1 when absent).
inline int losses(const ScenarioRun& r) { return r.summary.value("contact_losses", -1); }
/// Whether the run ended in a safety stop (summary.json's safety_stop is not null).
inline bool safetyStopped(const ScenarioRun& r) {
  return r.summary.contains("safety_stop") && !r.summary["safety_stop"].is_null();
}

}  // namespace forcelab::testing
