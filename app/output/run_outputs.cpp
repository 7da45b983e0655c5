#include "app/output/run_outputs.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/config/validate.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/log_csv.hpp"

namespace forcelab::app {

namespace {

/// summary.json's `expectations`: each check with its line, text, state, pass and measured value.
nlohmann::ordered_json expectationList(const std::vector<ExpectResult>& results) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ExpectResult& r : results) {
    nlohmann::ordered_json e;
    e["line"] = r.line;
    e["text"] = r.text;
    e["state"] = std::string(stateName(r.state));
    e["pass"] = r.state == ExpectState::kPending
                    ? nlohmann::ordered_json(nullptr)
                    : nlohmann::ordered_json(r.state == ExpectState::kPass);
    e["measured"] = r.measured && std::isfinite(*r.measured) ? nlohmann::ordered_json(*r.measured)
                                                             : nlohmann::ordered_json(nullptr);
    e["measured_text"] = r.measured_text;
    if (!r.why.empty()) e["why"] = r.why;
    list.push_back(e);
  }
  return list;
}

}  // namespace

std::string expectationsJson(const std::vector<ExpectResult>& results) {
  return expectationList(results).dump();
}

std::string summaryJson(const Simulation& sim, const SessionSummary* session,
                        const ExpectReport& expect) {
  const RunStats& st = sim.stats();
  nlohmann::ordered_json j;
  j["controller"] = sim.activeController();
  j["controllers"] = sim.controllersUsed();
  // A scenario run's duration is the scenario's; a desktop session's is its own simulated length
  // (it runs until the window closes), and its wall time leaves out the time it spent paused.
  const bool is_session = sim.mode() == RunMode::kSession;
  const double sim_s = static_cast<double>(st.cycles) / sim.scenario().rates.control;
  j["duration"] = is_session ? sim_s : sim.scenario().duration;
  j["cycles"] = st.cycles;
  j["overruns"] = st.overruns;
  j["cycle_us"] = {{"mean", st.cycle_us.mean()},
                   {"p99", st.cycle_us.percentile(0.99)},
                   {"max", st.cycle_us.max()}};
  j["wall_s"] = st.wall_s;
  const double running_s = st.wall_s - st.paused_s;
  j["realtime_factor"] = running_s > 0 ? sim_s / running_s : 0.0;
  if (is_session) j["paused_s"] = st.paused_s;
  j["mode_switches"] = st.mode_switches;
  j["contact_losses"] = st.contact_losses;
  j["max_force"] = st.max_force;
  if (st.safety) {
    j["safety_stop"] = std::string(control::safetyReasonName(*st.safety));
  } else {
    j["safety_stop"] = nullptr;
  }
  j["seed"] = sim.scenario().seed;
  j["control_rate"] = sim.scenario().rates.control;
  j["joints"] = sim.joints();
  j["sensor_sets"] = {{"received", sim.stack().sensor().received()},
                      {"accepted", sim.stack().sensor().accepted()}};
  const auto& f = sim.stack().signals().mez_forc;
  j["final"] = {{"t", sim.time()},
                {"MezForc_z", f[2]},
                {"TrueForc_z", sim.world().truth().contact_wrench_task[2]},
                {"contact", sim.world().truth().contact}};
  j["log_rows"] = sim.log().size();
  j["interrupted"] = sim.mode() == RunMode::kScenario && !sim.finished();
  if (expect.results != nullptr) {
    const nlohmann::ordered_json list = expectationList(*expect.results);
    int met = 0, failed = 0;
    for (const ExpectResult& r : *expect.results) {
      met += r.state == ExpectState::kPass;
      failed += r.state == ExpectState::kFail;
    }
    j["expectations"] = list;
    j["expectations_met"] = met;
    j["expectations_failed"] = failed;
    j["expect_wall_s"] = expect.wall_s;
  }
  if (session != nullptr) {
    nlohmann::ordered_json s, r;
    for (const auto& x : session->routines)
      r[x.name] = {{"mean_us", x.mean_us}, {"p99_us", x.p99_us}, {"max_us", x.max_us}};
    s["routines"] = r;
    s["window_s"] = session->window_s;
    s["ui_frame_ms"] = session->ui_frame_ms;
    s["ui_fps"] = session->ui_fps;
    s["window"] = {session->window_w, session->window_h};
    s["display"] = {session->display_w, session->display_h};
    const SessionSummary::Loop& l = session->loop;
    s["loop"] = {{"cycles", l.cycles},
                 {"overruns", l.overruns},
                 {"missed", l.missed},
                 {"jitter_us",
                  {{"p50", l.jitter_p50_us},
                   {"p99", l.jitter_p99_us},
                   {"p999", l.jitter_p999_us},
                   {"max", l.jitter_max_us}}}};
    j["session"] = s;
  }
  // replace: a name from an input file (an expectation's text) may not be UTF-8; never a throw.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

namespace {

/// The temporary of an output file is its name plus ".tmp-XXXXXX" (AtomicFile).
constexpr std::size_t kTempSuffix = 11;

/// "found ...; allowed ..." about the folder's path as text (its length, its names' lengths), or
/// "".
std::string pathProblem(const std::string& dir, std::initializer_list<const char*> files) {
  std::size_t longest_file = 0;
  for (const char* f : files) longest_file = std::max(longest_file, std::strlen(f));
  const std::size_t max_dir = PATH_MAX - 1 - (1 + longest_file + kTempSuffix);
  if (dir.size() > max_dir)
    return "found a path of " + std::to_string(dir.size()) + " bytes; allowed at most " +
           std::to_string(max_dir) + " (PATH_MAX " + std::to_string(PATH_MAX) +
           ", with the file names and their temporaries)";
  for (const auto& part : std::filesystem::path(dir)) {
    const std::string name = part.string();
    if (name.size() > NAME_MAX)
      return "found a name of " + std::to_string(name.size()) + " bytes ('" + cfg::shorten(name) +
             "'); allowed names of at most " + std::to_string(NAME_MAX) + " bytes (NAME_MAX)";
  }
  return {};
}

/// Creates and removes a probe in `folder` (a file when it is the output folder itself, a folder
/// when the output folder is still to be made below it): the one sure way to know that the kernel
/// lets us (/proc, /sys, a read-only or full mount, an ACL). "" when it could, else why not.
std::string probe(const std::filesystem::path& folder, bool make_folder) {
  std::string tmpl = (folder / ".forcelab-probe-XXXXXX").string();
  if (make_folder) {
    if (::mkdtemp(tmpl.data()) == nullptr) return std::strerror(errno);
    ::rmdir(tmpl.c_str());
    return {};
  }
  const int fd = ::mkostemp(tmpl.data(), O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  ::unlink(tmpl.c_str());
  return {};
}

/// "found ...; allowed ..." about `dir` for --out, or "" when it will do.
std::string outputDirProblem(const std::string& dir, std::initializer_list<const char*> files) {
  namespace fs = std::filesystem;
  if (dir.empty()) return "found an empty folder name; allowed a folder to write log.csv into";
  if (std::string p = pathProblem(dir, files); !p.empty()) return p;
  // The folder itself, or the nearest ancestor that exists (the folders below it are created),
  // found the way the kernel will walk the path: "file/../out" needs `file` to be a folder.
  const fs::path given(dir);
  fs::path prefix, existing = given.is_absolute() ? fs::path("/") : fs::path(".");
  bool complete = true;
  for (const auto& part : given) {
    prefix /= part;
    struct stat st {};
    if (::stat(prefix.c_str(), &st) != 0) {
      if (errno == ENOENT) {
        complete = false;
        break;
      }
      return "found a path the system refuses at " + prefix.string() + " (" + std::strerror(errno) +
             "); allowed a folder, or a path forcelab can create";
    }
    if (!S_ISDIR(st.st_mode))
      return "found " + std::string(prefix == given ? "a file" : "a file at " + prefix.string()) +
             " where a folder should be; allowed a folder, or a path forcelab can create";
    existing = prefix;
  }
  const bool is_final = complete;
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    const std::string why = std::strerror(errno);
    return "found " + std::string(is_final ? "a folder" : "the folder " + existing.string()) +
           " this process cannot write in (" + why + "); allowed a writable folder";
  }
  if (is_final) {
    std::error_code ec;
    for (const char* f : files) {
      if (fs::is_directory(given / f, ec))
        return "found a folder at " + (given / f).string() + "; allowed a file (or nothing) there";
    }
  }
  if (const std::string why = probe(existing, !is_final); !why.empty())
    return "found " + std::string(is_final ? "a folder" : "the folder " + existing.string()) +
           " where " + (is_final ? "no file" : "no folder") + " can be created (" + why +
           "); allowed a folder on a writable file system";
  return {};
}

}  // namespace

bool checkOutputDir(const std::string& dir, std::string& err,
                    std::initializer_list<const char*> files) {
  const std::string problem = outputDirProblem(dir, files);
  if (problem.empty()) return true;
  // A path of thousands of characters is quoted by its ends: the message stays a line.
  const std::string shown =
      dir.size() <= 256 ? dir : dir.substr(0, 120) + "..." + dir.substr(dir.size() - 60);
  err = "--out " + shown + ": " + problem;
  return false;
}

bool makeOutputDir(const std::string& dir, std::string& err,
                   std::initializer_list<const char*> files) {
  if (!checkOutputDir(dir, err, files)) return false;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!ec) return true;
  err = "--out " + dir + ": found a folder that cannot be created (" + ec.message() +
        "); allowed a folder forcelab can create";
  return false;
}

bool writeRunOutputs(const Simulation& sim, const std::string& dir, std::string& err, bool live,
                     const SessionSummary* session, const ExpectReport& expect) {
  return writeRunOutputs(summaryJson(sim, session, expect), sim.log(), sim.joints(), dir, err,
                         live);
}

bool writeRunOutputs(const std::string& summary_json, const RunLog& run_log, int joints,
                     const std::string& dir, std::string& err, bool live) {
  if (!makeOutputDir(dir, err)) return false;
  const std::string summary_path = dir + "/summary.json", log_path = dir + "/log.csv";
  AtomicFile summary, log;
  if (!summary.open(summary_path, err)) return false;
  summary.write(summary_json);
  if (!summary.finish(err)) return false;
  if (!log.open(log_path, err)) return false;
  writeLogRows(log, run_log, joints, live);
  if (!log.finish(err)) return false;
  stop_signals::testPause("write");
  if (!log.commit(err)) return false;
  if (!summary.commit(err)) {
    ::unlink(log_path.c_str());  // not a log.csv without its summary.json
    return false;
  }
  return true;
}

}  // namespace forcelab::app
