#include "app/front/cli.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "app/config/scenario.hpp"
#include "app/config/scenario_keys.hpp"
#include "app/front/figures.hpp"
#include "app/front/headless.hpp"
#include "app/front/report.hpp"
#include "app/front/test_cmd.hpp"
#include "app/input/virtual_pad.hpp"
#include "app/runtime/rt.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::app {

namespace {

constexpr const char* kUsage =
    "usage: forcelab [--scenario FILE]                      open the desktop app\n"
    "       forcelab --headless --scenario FILE --out DIR   run without a window, write\n"
    "                [--realtime] [--screenshot FILE.png]   DIR/log.csv and DIR/summary.json\n"
    "                [--quiet]\n"
    "       forcelab --list-controllers                     every strategy, its gains and ranges\n"
    "       forcelab compare RUN [RUN ...] --out DIR        metrics and forces of runs side by "
    "side\n"
    "       forcelab --list-keys                            every scenario key and its range\n"
    "       forcelab test PATH... [--jobs N] [--junit FILE] run the scenarios' expectations\n"
    "                [--out DIR] [--keep-logs] [--set K=V] [--filter GLOB]\n"
    "       forcelab --help | --version\n"
    "\n"
    "  --scenario FILE     scenario (YAML); default assets/scenarios/default.yaml\n"
    "  --headless          no window; as fast as possible unless --realtime\n"
    "  --out DIR           output folder (created if missing; checked before the run)\n"
    "  --realtime          pace the run by the real-time control thread at the scenario's rates\n"
    "  --screenshot FILE   also save the last frame (3-D view and panels) as a PNG (headless:\n"
    "                      rendered offscreen; desktop app: the window's last frame on close)\n"
    "  --quiet             (headless) no summary line on stdout at the end, no timing line\n"
    "  --list-controllers  print the strategy catalogue\n"
    "  --list-keys         print the scenario keys as a Markdown table (README)\n"
    "  --set KEY=VALUE     override a scenario key (repeatable): surface.stiffness=1e5,\n"
    "                      controller.type=impedance, controller.gains.Kv[2]=150, arm.q0[3]=0.1\n"
    "  --keep-events       with --set controller.type: keep the original strategy's event gains\n"
    "  --no-expect         drop the scenario's expectations (expect:) for this run\n"
    "  --mapping FILE      (desktop app) gamepad and keyboard mapping\n"
    "                      (default assets/mappings/default.yaml)\n"
    "  --gamecontrollerdb FILE  (desktop app) SDL community controller mappings to load\n"
    "  --virtual-gamepad FILE   (desktop app) play a scripted SDL virtual gamepad (tests, demos)\n"
    "  (desktop app) --out DIR  write DIR/log.csv and DIR/summary.json when the window closes\n"
    "  (desktop app) --record-session FILE.yaml  write the session as a scenario when the\n"
    "                      window closes; replayed headless it gives the same log.csv\n"
    "  (desktop app) --reference LOG.csv  a run's log as the reference: ghost lines under the\n"
    "                      live ones in every plot, its metrics beside the live run's\n"
    "  (desktop app) --sweep-results RESULTS.csv  a sweep's stability map in its own window;\n"
    "                      a click on a cell loads that point's scenario into the session\n"
    "  (desktop app) --play-script  play the scenario's input script from the start (else the\n"
    "                      session is live from the gamepad; the Run panel plays it on request)\n"
    "  (desktop app) --log-memory MB  size of the session's log ring (default: the scenario's\n"
    "                      log.memory_mb, 256 MiB)\n"
    "\n"
    "A headless run ends with one line on stdout: controller, simulated and wall time, real-time\n"
    "factor, final force against reference on each force axis, mode switches, contact losses,\n"
    "safety stop, and where the files are.\n"
    "Exit status: 0 finished (also after SIGINT/SIGTERM during the run, with what was logged),\n"
    "1 other error (also SIGINT/SIGTERM before the run started: nothing written), 2 invalid\n"
    "input, 3 a safety stop fired (that the scenario's expectations do not ask for), 4 an\n"
    "expectation failed.\n";

int usageError(const std::string& msg) {
  sayError(msg + " (see forcelab --help)");
  return 2;
}

/// Standard output is the product of --help, --list-*: a failed write (a closed pipe) is an error.
int finishStdout() {
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return 0;
  sayError(std::string("cannot write to standard output: ") + std::strerror(errno));
  return 1;
}

/// A default as a scenario would write it (per axis, per joint of a six-joint arm, or one value);
/// a default per unit of joint inertia is printed as such ("625 x I_j").
void printDefault(const control::ParamSpec& p) {
  const control::GainValue v = control::defaultValue(p, std::max(6, p.min_joints));
  bool same = true;
  for (int i = 1; i < v.size(); ++i) same = same && v[i] == v[0];
  if (same && p.shape != control::GainShape::kVector) {
    std::printf(p.scale == control::GainScale::kJointInertia ? "%g x I_j" : "%g", v[0]);
    return;
  }
  std::printf("[");
  for (int i = 0; i < v.size(); ++i) std::printf(i ? ", %g" : "%g", v[i]);
  std::printf("]");
}

int listControllers() {
  std::printf(
      "forcelab strategies (Volpe & Khosla). Gains take a scalar or a list of six, per task "
      "axis x y z rx ry rz\n(per joint for joint-space laws). Defaults are stable on "
      "forcelab's DD Arm II model; the paper's\nvalues, tuned on the real arm, stay within "
      "range for those who want to see them fail. 'x I_j': per kg m^2\nof each joint's "
      "effective inertia at the start pose, 1/(D^-1)_jj at q0, so the default suits any arm.\n\n");
  for (const auto& s : control::strategies()) {
    std::printf("%s  (eq. %.*s)  %.*s\n", std::string(s.type).c_str(),
                static_cast<int>(s.equation.size()), s.equation.data(),
                static_cast<int>(s.title.size()), s.title.data());
    std::printf("    %.*s\n", static_cast<int>(s.law.size()), s.law.data());
    for (const auto& p : s.params) {
      std::printf("    %-13.*s", static_cast<int>(p.name.size()), p.name.data());
      std::printf(" default ");
      printDefault(p);
      if (!p.default_from.empty())
        std::printf(" (or %.*s)", static_cast<int>(p.default_from.size()), p.default_from.data());
      std::printf("  range [%g, %g]", p.min, p.max);
      if (!p.unit.empty())
        std::printf("  unit %.*s", static_cast<int>(p.unit.size()), p.unit.data());
      if (!p.rot_unit.empty() && p.rot_unit != p.unit)
        std::printf(" (rotational: %.*s)", static_cast<int>(p.rot_unit.size()), p.rot_unit.data());
      if (p.min_joints > 0) std::printf("  (arms of %d joints)", p.min_joints);
      std::printf("\n        %.*s\n", static_cast<int>(p.doc.size()), p.doc.data());
    }
    std::printf("\n");
  }
  return finishStdout();
}

/// Signals for the whole life of the program, set before anything else: SIGINT and SIGTERM only
/// set the stop flag (start-up, run and write each look at it), a closed pipe makes a write fail
/// with EPIPE instead of killing the program, and a file over the size limit (ulimit -f) fails
/// with EFBIG instead of SIGXFSZ killing it.
void programSignals() {
  stop_signals::install();
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

}  // namespace

int runCli(int argc, char** argv) {
  programSignals();
  if (argc > 1 && std::strcmp(argv[1], "compare") == 0) return runCompare(argc - 2, argv + 2);
  if (argc > 1 && std::strcmp(argv[1], "sweep") == 0) return runSweep(argc - 2, argv + 2);
  if (argc > 1 && std::strcmp(argv[1], "test") == 0) return runTest(argc - 2, argv + 2);
  Options o;
  bool list = false, list_keys = false, scenario_given = false, no_expect = false;
  std::string virtual_pad, mapping_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) -> bool {
      if (i + 1 >= argc || std::strncmp(argv[i + 1], "--", 2) == 0) return false;
      dst = argv[++i];
      return true;
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return finishStdout();
    } else if (a == "--version") {
      std::printf("forcelab %s\n", FORCELAB_VERSION);
      return finishStdout();
    } else if (a == "--list-controllers") {
      list = true;
    } else if (a == "--list-keys") {
      list_keys = true;
    } else if (a == "--headless") {
      o.headless = true;
    } else if (a == "--realtime") {
      o.realtime = true;
    } else if (a == "--record-session") {
      if (!value(o.record_session)) return usageError("--record-session needs a FILE.yaml");
    } else if (a == "--reference") {
      if (!value(o.reference)) return usageError("--reference needs a LOG.csv");
    } else if (a == "--sweep-results") {
      if (!value(o.sweep_results)) return usageError("--sweep-results needs a results.csv");
    } else if (a == "--play-script") {
      o.play_script = true;
    } else if (a == "--log-memory") {
      std::string v;
      if (!value(v)) return usageError("--log-memory needs a size in MiB");
      char* end = nullptr;
      o.log_memory_mb = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(o.log_memory_mb >= 1) ||
          !(o.log_memory_mb <= 65536))
        return usageError("--log-memory: found '" + v + "'; allowed a size in MiB in [1, 65536]");
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--scenario") {
      if (!value(o.scenario)) return usageError("--scenario needs a FILE");
      scenario_given = true;
    } else if (a == "--out") {
      if (!value(o.out)) return usageError("--out needs a DIR");
      if (o.out.empty())
        return usageError("--out: found an empty folder name; allowed a folder for the outputs");
    } else if (a == "--mapping") {
      if (!value(mapping_file)) return usageError("--mapping needs a FILE");
      MappingError me;
      auto m = loadMapping(mapping_file, me);
      if (!m) {
        sayError(me.str());
        return 2;
      }
      o.mapping = *m;
    } else if (a == "--virtual-gamepad") {
      if (!value(virtual_pad)) return usageError("--virtual-gamepad needs a FILE");
    } else if (a == "--gamecontrollerdb") {
      if (!value(o.controller_db)) return usageError("--gamecontrollerdb needs a FILE");
      // SDL would read it later, after the window opened: the same checks as every file now.
      ConfigError ce;
      if (!readConfigFile(o.controller_db, kMaxControllerDbBytes,
                          "game controller mapping database", ce)) {
        sayError(ce.str());
        return 2;
      }
    } else if (a == "--set") {
      if (i + 1 >= argc) return usageError("--set needs KEY=VALUE");
      Override ov;
      ConfigError ce;
      if (!parseOverride(argv[++i], ov, ce)) {
        std::fprintf(stderr, "forcelab: %s\n", ce.str().c_str());
        return 2;
      }
      o.parse.overrides.push_back(ov);
    } else if (a == "--keep-events") {
      o.parse.keep_events = true;
    } else if (a == "--no-expect") {
      no_expect = true;
    } else if (a == "--screenshot") {
      if (!value(o.screenshot)) return usageError("--screenshot needs a FILE.png");
    } else {
      return usageError("unknown argument '" + a + "'");
    }
  }
  if (list) return listControllers();
  if (list_keys) {
    std::fputs(scenarioKeyTable().c_str(), stdout);
    return finishStdout();
  }
  if (!o.headless) {
    if (o.realtime || o.quiet) return usageError("--realtime and --quiet go with --headless");
  } else {
    if (!virtual_pad.empty() || !mapping_file.empty() || !o.controller_db.empty())
      return usageError(
          "--virtual-gamepad, --mapping and --gamecontrollerdb go with the desktop app, not "
          "--headless (a headless run plays the scenario's input script)");
    if (o.out.empty()) return usageError("--headless needs --out DIR");
    if (o.play_script || o.log_memory_mb > 0 || !o.record_session.empty() || !o.reference.empty() ||
        !o.sweep_results.empty())
      return usageError(
          "--play-script, --log-memory, --record-session, --reference and --sweep-results go with "
          "the desktop app "
          "(a headless run always plays the script and keeps its whole log; forcelab compare "
          "compares runs)");
  }
  if (!o.screenshot.empty()) {
    const auto ext = std::filesystem::path(o.screenshot).extension().string();
    if (ext != ".png" && ext != ".PNG") return usageError("--screenshot needs a .png file name");
  }
  if (scenario_given && o.scenario.empty())
    return usageError("--scenario: found an empty file name; allowed a path to a scenario file");
  if (!scenario_given) o.scenario = std::string(FORCELAB_ASSET_DIR) + "/scenarios/default.yaml";
  if (!virtual_pad.empty()) {
    std::string err;
    o.pad = VirtualPad::load(virtual_pad, err);
    if (!o.pad) {
      sayError(err);
      return 2;
    }
  }

  if (no_expect) o.parse.overrides.push_back(dropExpectations());  // after every --set
  ScenarioError err;
  auto sc = parseScenario(o.scenario, FORCELAB_ASSET_DIR, err, o.parse);
  if (!sc) {
    sayError(err.str());
    return 2;
  }
  stop_signals::testPause("start-up");
  if (stop_signals::requested()) return interruptedAtStart();
  if (o.headless) return runHeadless(*sc, o);
  return runDesktop(*sc, o);
}

}  // namespace forcelab::app
