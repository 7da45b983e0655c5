#include "app/front/cli.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "app/config/expectations.hpp"
#include "app/config/scenario.hpp"
#include "app/config/scenario_keys.hpp"
#include "app/front/compare.hpp"
#include "app/front/desktop_app.hpp"
#include "app/front/display.hpp"
#include "app/front/headless.hpp"
#include "app/front/report.hpp"
#include "app/front/sweep_cmd.hpp"
#include "app/front/test_cmd.hpp"
#include "app/input/gamepad.hpp"
#include "app/input/virtual_pad.hpp"
#include "app/runtime/rt.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::app {

namespace {

std::string logMemory(std::string_view v) {
  double mb = 0;
  return cfg::parseDouble(std::string(v), mb) && mb >= 1 && mb <= 65536
             ? ""
             : cli::refused(v, "a size in MiB in [1, 65536]");
}

constexpr cli::Flag kProgramFlags[] = {
    {"--scenario", "FILE", "scenario (YAML); default assets/scenarios/default.yaml", false,
     cli::fileName},
    {"--headless", "", "no window; as fast as possible unless --realtime"},
    {"--out", "DIR", "output folder (created if missing; checked before the run)", false,
     cli::folderName},
    {"--realtime", "", "pace the run by the real-time control thread at the scenario's rates"},
    {"--screenshot", "FILE.png",
     "also save the last frame (3-D view and panels) as a PNG (headless:\nrendered offscreen; "
     "desktop app: the window's last frame on close)",
     false, cli::pngFile},
    {"--quiet", "", "(headless) no summary line on stdout at the end, no timing line"},
    {"--set", "KEY=VALUE",
     "override a scenario key (repeatable): surface.stiffness=1e5,\ncontroller.type=impedance, "
     "controller.gains.Kv[2]=150, arm.q0[3]=0.1",
     true},
    {"--keep-events", "", "with --set controller.type: keep the original strategy's event gains"},
    {"--no-expect", "", "drop the scenario's expectations (expect:) for this run"},
    {"--list-controllers", "", "print the strategy catalogue"},
    {"--list-keys", "", "print the scenario keys as a Markdown table (README)"},
    {"--version", "", "print the version"},
    {"--mapping", "FILE",
     "(desktop app) gamepad and keyboard mapping\n(default assets/mappings/default.yaml)", false,
     cli::fileName},
    {"--gamecontrollerdb", "FILE", "(desktop app) SDL community controller mappings to load", false,
     cli::fileName},
    {"--virtual-gamepad", "FILE",
     "(desktop app) play a scripted SDL virtual gamepad (tests, demos)", false, cli::fileName},
    {"--record-session", "FILE.yaml",
     "(desktop app) write the session as a scenario when the window\ncloses; replayed headless "
     "it gives the same log.csv",
     false, cli::fileName},
    {"--reference", "LOG.csv",
     "(desktop app) a run's log as the reference: ghost lines under the\nlive ones in every "
     "plot, its metrics beside the live run's",
     false, cli::fileName},
    {"--sweep-results", "RESULTS.csv",
     "(desktop app) a sweep's stability map in its own window; a click\non a cell loads that "
     "point's scenario into the session",
     false, cli::fileName},
    {"--play-script", "",
     "(desktop app) play the scenario's input script from the start (else\nthe session is live "
     "from the gamepad; the Run panel plays it on request)"},
    {"--log-memory", "MB",
     "(desktop app) size of the session's log ring (default: the\nscenario's log.memory_mb, "
     "256 MiB)",
     false, logMemory},
};

constexpr const char* kProgramSynopsis =
    "forcelab [--scenario FILE]                      open the desktop app\n"
    "       forcelab --headless --scenario FILE --out DIR   run without a window, write\n"
    "                [--realtime] [--screenshot FILE.png]   DIR/log.csv and DIR/summary.json\n"
    "                [--quiet]\n"
    "       forcelab --list-controllers                     every strategy, its gains and ranges\n"
    "       forcelab --list-keys                            every scenario key and its range\n"
    "       forcelab compare RUN [RUN ...] --out DIR        metrics and forces of runs side by "
    "side\n"
    "       forcelab sweep SPEC.yaml --out DIR              a parameter sweep and its map\n"
    "       forcelab sweep --merge SHARD_DIR... --out DIR   a sharded sweep, joined\n"
    "       forcelab test PATH... [--jobs N] [--junit FILE] run the scenarios' expectations\n"
    "                [--out DIR] [--keep-logs] [--set K=V] [--filter GLOB]\n"
    "       forcelab --help | --version                     (and forcelab COMMAND --help)";

constexpr const char* kProgramEpilog =
    "Every flag that takes a value accepts --flag VALUE and --flag=VALUE.\n"
    "A headless run ends with one line on stdout: controller, simulated and wall time, real-time\n"
    "factor, final force against reference on each force axis, mode switches, contact losses,\n"
    "safety stop, and where the files are.\n"
    "Exit status: 0 finished (also after SIGINT/SIGTERM/SIGHUP during the run, with what was\n"
    "logged), 1 other error (also SIGINT/SIGTERM/SIGHUP before the run started: nothing "
    "written),\n2 invalid input, 3 a safety stop fired (that the scenario's expectations do not "
    "ask\n"
    "for), 4 an expectation failed.\n";

int runProgram(const cli::Args& a);

constexpr cli::Command kProgram{.name = "",
                                .mode = "",
                                .synopsis = kProgramSynopsis,
                                .positional = "",
                                .min_positional = 0,
                                .max_positional = 0,
                                .flags = kProgramFlags,
                                .epilog = kProgramEpilog,
                                .run = runProgram};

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

/// Signals for the whole life of the program, set before anything else: SIGINT, SIGTERM and
/// SIGHUP only set the stop flag (start-up, run and write each look at it), a closed pipe makes a
/// write fail with EPIPE instead of killing the program, and a file over the size limit (ulimit
/// -f) fails with EFBIG instead of SIGXFSZ killing it.
void programSignals() {
  stop_signals::install();
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

/// The flags that print something and exit (--version, --list-*): -1 when none was given.
int printRequested(const cli::Args& a) {
  if (a.has("--version")) {
    std::printf("forcelab %s\n", FORCELAB_VERSION);
    return finishStdout();
  }
  if (a.has("--list-controllers")) return listControllers();
  if (a.has("--list-keys")) {
    std::fputs(scenarioKeyTable().c_str(), stdout);
    return finishStdout();
  }
  return -1;
}

/// The flags that belong to one way of running only: "" when the combination will do.
std::string modeProblem(const cli::Args& a) {
  auto any = [&](std::initializer_list<const char*> flags) {
    std::string s;
    for (const char* f : flags)
      if (a.has(f)) s += std::string(s.empty() ? "" : ", ") + f;
    return s;
  };
  if (!a.has("--headless")) {
    const std::string hl = any({"--realtime", "--quiet"});
    if (!hl.empty())
      return hl +
             ": found without --headless; allowed with --headless only (--realtime and "
             "--quiet go with --headless)";
    return {};
  }
  const std::string input = any({"--virtual-gamepad", "--mapping", "--gamecontrollerdb"});
  if (!input.empty())
    return input +
           ": found with --headless; allowed --virtual-gamepad, --mapping and --gamecontrollerdb "
           "go with the desktop app, not --headless (a headless run plays the scenario's input "
           "script)";
  const std::string desk =
      any({"--play-script", "--log-memory", "--record-session", "--reference", "--sweep-results"});
  if (!desk.empty())
    return desk +
           ": found with --headless; allowed --play-script, --log-memory, --record-session, "
           "--reference and --sweep-results go with the desktop app (a headless run always plays "
           "the script and keeps its whole log; forcelab compare compares runs)";
  if (!a.has("--out"))
    return "--headless: found no --out DIR; allowed --headless --scenario FILE --out DIR";
  return {};
}

/// The run's Options from the flags, with the files they name read and checked now (before any
/// window, before the scenario): 0, or the exit status of a problem already reported.
int readOptions(const cli::Args& a, Options& o) {
  o.headless = a.has("--headless");
  o.realtime = a.has("--realtime");
  o.quiet = a.has("--quiet");
  o.play_script = a.has("--play-script");
  o.out = a.value("--out");
  o.screenshot = a.value("--screenshot");
  o.record_session = a.value("--record-session");
  o.reference = a.value("--reference");
  o.sweep_results = a.value("--sweep-results");
  o.controller_db = a.value("--gamecontrollerdb");
  o.parse.keep_events = a.has("--keep-events");
  o.scenario = a.has("--scenario") ? a.value("--scenario")
                                   : std::string(FORCELAB_ASSET_DIR) + "/scenarios/default.yaml";
  if (a.has("--log-memory")) cfg::parseDouble(a.value("--log-memory"), o.log_memory_mb);
  if (ConfigError ce; !addOverrides(o.parse.overrides, a.values("--set"), ce))
    return cli::invalid(a, ce.str());
  if (a.has("--no-expect")) o.parse.overrides.push_back(dropExpectations());  // after every --set
  if (a.has("--mapping")) {
    MappingError me;
    auto m = loadMapping(a.value("--mapping"), me);
    if (!m) return cli::invalid(a, me.str());
    o.mapping = *m;
  }
  if (!o.controller_db.empty()) {
    // SDL would read it later, after the window opened: the same checks as every file now.
    ConfigError ce;
    if (!readConfigFile(o.controller_db, kMaxControllerDbBytes, "game controller mapping database",
                        ce))
      return cli::invalid(a, ce.str());
  }
  if (a.has("--virtual-gamepad")) {
    std::string err;
    o.pad = VirtualPad::load(a.value("--virtual-gamepad"), err);
    if (!o.pad) return cli::invalid(a, err);
  }
  return 0;
}

/// forcelab [flags]: the desktop app or a headless run of a scenario.
int runProgram(const cli::Args& a) {
  if (const int printed = printRequested(a); printed >= 0) return printed;
  if (const std::string p = modeProblem(a); !p.empty())
    return cli::invalid(a, p + " (see forcelab --help)");
  Options o;
  if (const int rc = readOptions(a, o); rc != 0) return rc;
  ScenarioError err;
  auto sc = parseScenario(o.scenario, FORCELAB_ASSET_DIR, err, o.parse);
  if (!sc) {
    if (stop_signals::requested()) return interruptedAtStart();  // the parse was cut short
    return cli::invalid(a, err.str());
  }
  // The inputs are checked as with a display (the same exit 2 for a bad file either way); then,
  // before any window is made, a desktop app without a display ends at once.
  if (!o.headless) {
    if (const std::string p = noDisplayProblem(); !p.empty()) return cli::invalid(a, p);
  }
  stop_signals::testPause("start-up");
  if (stop_signals::requested()) return interruptedAtStart();
  if (o.headless) return runHeadless(*sc, o);
  return runDesktop(*sc, o);
}

}  // namespace

int runCli(int argc, char** argv) {
  programSignals();
  // The first whose name (and mode switch) the arguments give; the program itself last.
  static const cli::Command* const kCommands[] = {&sweepMergeCommand(), &sweepCommand(),
                                                  &compareCommand(), &testCommand(), &kProgram};
  return cli::dispatch(kCommands, argc, argv);
}

}  // namespace forcelab::app
