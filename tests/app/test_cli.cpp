// The program as users and scripts call it: command line, exit status, outputs, determinism and
// bad input (README.md, "Command line"). Every test runs the real build/bin/forcelab.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <regex>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
namespace fs = std::filesystem;

namespace {

const char* kTypes[] = {"proportional", "integral", "pi",           "pd",
                        "pd_filtered",  "lowpass2", "cartesian_pd", "impact"};

std::string shortPress(const std::string& controller, double duration = 1.5, int seed = 1) {
  return ft::scenarioText("duration: " + std::to_string(duration) +
                          "\nseed: " + std::to_string(seed) + "\ncontroller: " + controller +
                          "\ninput:\n  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}\n");
}

TEST(Cli, HelpAndVersion) {
  auto h = ft::runForcelab("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("--headless"), std::string::npos);
  EXPECT_NE(h.out.find("--list-controllers"), std::string::npos);
  auto v = ft::runForcelab("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out.rfind("forcelab ", 0), 0u);
}

TEST(Cli, UnknownFlagIsInvalidInput) {
  auto r = ft::runForcelab("--frobnicate");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos);
  auto r2 = ft::runForcelab("--headless --scenario x.yaml");  // no --out
  EXPECT_EQ(r2.status, 2);
  EXPECT_NE(r2.err.find("--out"), std::string::npos);
}

TEST(Cli, ListControllersShowsEveryStrategyWithGains) {
  auto r = ft::runForcelab("--list-controllers");
  ASSERT_EQ(r.status, 0);
  for (const char* t : kTypes)
    EXPECT_NE(r.out.find(std::string(t) + "  (eq."), std::string::npos) << t;
  for (const char* g : {"Kfp", "Kfi", "Kfd", "Kv", "Kp", "t_impact", "t_transition"})
    EXPECT_NE(r.out.find(g), std::string::npos) << g;
  EXPECT_NE(r.out.find("range ["), std::string::npos);
  EXPECT_NE(r.out.find("unit 1/s"), std::string::npos);
}

TEST(Headless, DefaultScenarioWritesContractOutputs) {
  ft::TempDir d;
  auto r = ft::runForcelab("--headless --scenario '" + ft::assetDir() +
                           "/scenarios/default.yaml' --out '" + d.file("out") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto log = ft::readLog(d.file("out/log.csv"));
  for (const char* base :
       {"RefForc", "MezForc", "Filter_Forc", "Fdot", "MezXVel", "MezP", "SHybrid", "TrueForc"}) {
    for (int i = 0; i < 6; ++i) {
      const std::string n = std::string(base) + "[" + std::to_string(i) + "]";
      EXPECT_TRUE(log.col.count(n)) << n;
    }
  }
  EXPECT_TRUE(log.col.count("t"));
  EXPECT_TRUE(log.col.count("contact"));
  ASSERT_EQ(log.controller.size(), log.rows);
  EXPECT_EQ(log.controller.front(), "integral");
  // One row per control cycle: 4 s at 300 Hz, both ends included.
  EXPECT_EQ(log.rows, 1201u);
  const auto s = ft::readSummary(d.file("out/summary.json"));
  for (const char* k :
       {"controller", "duration", "cycles", "overruns", "cycle_us", "wall_s", "realtime_factor",
        "mode_switches", "contact_losses", "max_force", "safety_stop"})
    EXPECT_TRUE(s.contains(k)) << k;
  for (const char* k : {"mean", "p99", "max"}) EXPECT_TRUE(s["cycle_us"].contains(k)) << k;
  EXPECT_TRUE(s["safety_stop"].is_null());
  EXPECT_EQ(s["cycles"].get<long>(), 1201);
  // The default scenario presses with 10 N (deflection 0.5 x max_force 20 N) and gets there: the
  // simulator's own contact force ends within 0.3 N (3 sigma of the 0.1 N sensor noise the integral
  // law averages) of the reference.
  EXPECT_NEAR(log["TrueForc[2]"].back(), 10.0, 0.3);
  EXPECT_EQ(log["contact"].back(), 1.0);
}

TEST(Headless, SameSeedGivesIdenticalBytesOtherSeedDiffers) {
  ft::TempDir a, b, c;
  ASSERT_EQ(ft::runScenario(a, shortPress("{type: integral}", 1.0, 7)).result.status, 0);
  ASSERT_EQ(ft::runScenario(b, shortPress("{type: integral}", 1.0, 7)).result.status, 0);
  ASSERT_EQ(ft::runScenario(c, shortPress("{type: integral}", 1.0, 8)).result.status, 0);
  const std::string la = ft::readText(a.file("out/log.csv"));
  EXPECT_FALSE(la.empty());
  EXPECT_EQ(la, ft::readText(b.file("out/log.csv")));
  EXPECT_NE(la, ft::readText(c.file("out/log.csv")));
}

TEST(Headless, EveryStrategyRunsTheShortPressWithoutNaN) {
  for (const char* t : kTypes) {
    ft::TempDir d;
    auto r = ft::runScenario(d, shortPress(std::string("{type: ") + t + "}", 1.0));
    ASSERT_TRUE(r.result.status == 0 || r.result.status == 3) << t << ": " << r.result.err;
    ASSERT_GT(r.log.rows, 0u) << t;
    for (const auto& [name, v] : r.log.col)
      for (double x : v) ASSERT_TRUE(std::isfinite(x)) << t << " " << name;
  }
}

struct BadCase {
  const char* what;
  std::string yaml;
  const char* key;  // must appear in the message
};

TEST(Headless, InvalidScenarioExits2WithOneMessageAndWritesNothing) {
  ft::TempDir urdf;
  ft::writeText(urdf.file("bad.urdf"), "<robot name='x'><link name='a'/></robot>");
  const std::vector<BadCase> cases = {
      {"unknown key", ft::scenarioText("durration: 2\n"), "durration"},
      {"wrong type", ft::scenarioText("duration: soon\n"), "duration"},
      {"out of range", ft::scenarioText("surface: {stiffness: -5}\n"), "surface.stiffness"},
      {"NaN", ft::scenarioText("sensor: {noise: .nan}\n"), "sensor.noise"},
      {"malformed YAML", ft::scenarioText("rates: {control: [300\n"), "scenario"},
      {"unknown strategy", ft::scenarioText("controller: {type: telepathy}\n"), "controller.type"},
      {"unknown gain", ft::scenarioText("controller: {type: integral, gains: {Kfx: 1}}\n"), "Kfx"},
      {"gain out of range", ft::scenarioText("controller: {type: integral, gains: {Kfi: -3}}\n"),
       "Kfi"},
      {"bad URDF", "arm: {model: " + urdf.file("bad.urdf") + "}\n", "bad.urdf"},
      {"missing URDF", "arm: {model: /nonexistent/arm.urdf}\n", "arm.model"},
  };
  for (const auto& c : cases) {
    ft::TempDir d;
    auto r = ft::runScenario(d, c.yaml);
    EXPECT_EQ(r.result.status, 2) << c.what << ": " << r.result.err;
    EXPECT_NE(r.result.err.find(c.key), std::string::npos) << c.what << ": " << r.result.err;
    // One message: a single line on stderr.
    EXPECT_EQ(std::count(r.result.err.begin(), r.result.err.end(), '\n'), 1)
        << c.what << ": " << r.result.err;
    EXPECT_FALSE(fs::exists(d.file("out/log.csv"))) << c.what;
    EXPECT_FALSE(fs::exists(d.file("out/summary.json"))) << c.what;
  }
  ft::TempDir d;
  auto r = ft::runForcelab("--headless --scenario /nonexistent.yaml --out '" + d.file("out") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent.yaml"), std::string::npos);
  EXPECT_FALSE(fs::exists(d.file("out")));
}

TEST(Headless, SafetyStopExits3AndSaysWhy) {
  // Cartesian PD commanded 0.1 m/s into the table never stops pushing: the contact force grows
  // with the position error (Kp 1500 N/m) until the safety filter's 150 N measured-force limit
  // stops the run.
  ft::TempDir d;
  auto r =
      ft::runScenario(d, ft::scenarioText("duration: 3\ncontroller: {type: cartesian_pd}\n"
                                          "input:\n  - {t: 0.0, axes: [0, 0, 1.0, 0, 0, 0]}\n"));
  EXPECT_EQ(r.result.status, 3) << r.result.err;
  ASSERT_TRUE(r.summary.contains("safety_stop"));
  EXPECT_EQ(r.summary["safety_stop"], "measured force limit");
  // The stop holds the arm: the last logged force stays near the limit instead of growing.
  EXPECT_LT(r.log["TrueForc[2]"].back(), 250.0);
}

TEST(Headless, ProgramNeverDiesOfASignalOnGarbage) {
  ft::TempDir d;
  const std::vector<std::string> garbage = {
      "",         "\x01\x02\x03",      "[[[[[[[[", "duration: [1, {",
      "input: 5", "events: [{t: -1}]", "- - - -"};
  for (const auto& g : garbage) {
    auto r = ft::runScenario(d, g);
    EXPECT_EQ(r.result.signal, 0) << g;
    EXPECT_TRUE(r.result.status == 0 || r.result.status == 2) << g << ": " << r.result.err;
  }
}

}  // namespace

namespace {
TEST(Headless, EveryShippedScenarioRuns) {
  // Users learn from these files: each must parse and run. The one that shows the paper's gains
  // failing on our arm ends in a safety stop by design, which its expectations ask for (so exit
  // 0, not 3); all others press on a surface (or, resolved_accel, move past an obstacle) and
  // finish cleanly, meeting their expectations.
  int n = 0;
  for (const auto& e : fs::directory_iterator(ft::assetDir() + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    ft::TempDir d;
    auto r = ft::runForcelab("--headless --scenario '" + e.path().string() + "' --out '" +
                             d.file("out") + "'");
    const bool fails_by_design = e.path().filename() == "paper_gains_integral.yaml";
    EXPECT_EQ(r.status, 0) << e.path() << ": " << r.err;
    const auto s = ft::readSummary(d.file("out/summary.json"));
    ASSERT_FALSE(s.is_discarded()) << e.path();
    if (fails_by_design) {
      EXPECT_EQ(s["safety_stop"], "measured force limit");
    }
  }
  EXPECT_GE(n, 13);
}
}  // namespace

namespace {

/// The stderr of a run that must fail with exit 2 and one line; returns that line.
std::string oneLineError(const ft::RunResult& r, const std::string& what) {
  EXPECT_EQ(r.signal, 0) << what;
  EXPECT_EQ(r.status, 2) << what << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
  return r.err;
}

TEST(Cli, EmptyScenarioNameIsAnError) {
  // It used to run default.yaml silently.
  ft::TempDir d;
  const std::string e = oneLineError(
      ft::runForcelab("--headless --scenario '' --out '" + d.file("out") + "'"), "empty");
  EXPECT_NE(e.find("--scenario: found an empty file name"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(d.file("out")));
}

TEST(Cli, DesktopOnlyFlagsAreRefusedWithHeadless) {
  ft::TempDir d;
  ft::writeText(d.file("pad.txt"), "0 quit\n");
  const std::string sc = ft::assetDir() + "/scenarios/default.yaml";
  for (const std::string& flag :
       std::vector<std::string>{"--virtual-gamepad '" + d.file("pad.txt") + "'",
                                "--virtual-gamepad /nonexistent/pad.txt",
                                "--mapping '" + ft::assetDir() + "/mappings/default.yaml'"}) {
    const std::string e = oneLineError(
        ft::runForcelab("--headless --scenario '" + sc + "' --out '" + d.file("out") + "' " + flag),
        flag);
    EXPECT_NE(e.find("go with the desktop app, not --headless"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(d.file("out"))) << flag;
  }
  // --quiet is headless only.
  EXPECT_NE(oneLineError(ft::runForcelab("--quiet"), "quiet").find("go with --headless"),
            std::string::npos);
}

TEST(Cli, MissingVirtualGamepadFileIsAnErrorBeforeAnyWindow) {
  // Parsed first, before the window opens: the same exit 2 with or without a display.
  const std::string e = oneLineError(
      ft::runForcelab("--virtual-gamepad /nonexistent/pad.txt", "DISPLAY="), "missing pad");
  EXPECT_NE(e.find("/nonexistent/pad.txt: found no file there"), std::string::npos) << e;
}

TEST(Cli, UnknownFlagWithControlCharactersPrintsOneLine) {
  // A newline and an escape sequence in the argument: quoted escaped, on one line.
  const std::string e = oneLineError(
      ft::runForcelab("\"$(printf '%b' '--frob\\nnicate\\033[31m')\""), "newline flag");
  EXPECT_NE(e.find("--frob\\nnicate\\x1b[31m: found an unknown flag"), std::string::npos) << e;
  EXPECT_EQ(e.find('\033'), std::string::npos) << e;
}

// Every file forcelab reads is checked before it is opened: a device or a FIFO is refused at once
// (`timeout` turns a block into status 124, which fails the test instead of hanging it).
TEST(Cli, DevicesAndFifosAreRefusedAtOnce) {
  ft::TempDir d;
  const std::string fifo = d.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string sc = "--scenario '" + ft::assetDir() + "/scenarios/default.yaml'";
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--mapping /dev/zero",
       "/dev/zero: found a character device; allowed a regular gamepad "
       "mapping file"},
      {"--mapping '" + fifo + "'", "found a FIFO; allowed a regular gamepad mapping file"},
      {"--headless --out '" + d.file("out") + "' --scenario '" + fifo + "'",
       "found a FIFO; allowed a regular scenario file"},
      {"--gamecontrollerdb '" + fifo + "' " + sc,
       "found a FIFO; allowed a regular game controller mapping database file"},
      {"--virtual-gamepad '" + fifo + "' " + sc,
       "found a FIFO; allowed a regular virtual gamepad script file"},
  };
  for (const auto& c : cases) {
    const auto r = ft::runForcelab(c.args, "DISPLAY= timeout 20");
    const std::string e = oneLineError(r, c.args);
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.args << ": " << e;
  }
}

TEST(Headless, TheIssuesHangScenarioIsRefused) {
  // One cycle at 1e-4 Hz simulated 1e4 s of physics and ignored SIGTERM; now exit 2 at once.
  // (`timeout`: a regression fails with status 124 instead of hanging the suite.)
  ft::TempDir d;
  ft::writeText(d.file("s.yaml"),
                ft::scenarioText("rates: {control: 1e-4, joystick: 1e-4, interpolator: 1e-4}\n"));
  const auto r = ft::runForcelab(
      "--headless --scenario '" + d.file("s.yaml") + "' --out '" + d.file("out") + "'",
      "timeout 60");
  const std::string e = oneLineError(r, "hang");
  EXPECT_NE(e.find("key 'rates.control': found 1e-4; allowed a number in [10, 20000] Hz"),
            std::string::npos)
      << e;
  EXPECT_FALSE(fs::exists(d.file("out")));
}

TEST(Headless, DeeplyNestedUrdfExits2) {
  // The issue's reproduction: exit 139 (a stack overflow in TinyXML) before.
  ft::TempDir d;
  std::string deep = "<robot name=\"r\">";
  for (int i = 0; i < 50000; ++i) deep += "<a>";
  for (int i = 0; i < 50000; ++i) deep += "</a>";
  ft::writeText(d.file("d.urdf"), deep + "</robot>");
  const auto r = ft::runScenario(d, "arm: {model: d.urdf}\n");
  const std::string e = oneLineError(r.result, "deep URDF");
  EXPECT_NE(e.find(d.file("d.urdf") + ": found XML elements nested more than 32 deep"),
            std::string::npos)
      << e;
}

// One line on stdout at the end of a headless run; --quiet turns it off.
TEST(Headless, PrintsOneSummaryLineUnlessQuiet) {
  ft::TempDir d;
  const std::string out = d.file("out");
  auto r = ft::runForcelab("--headless --scenario '" + ft::assetDir() +
                           "/scenarios/default.yaml' --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const auto s = ft::readSummary(d.file("out/summary.json"));
  const auto log = ft::readLog(d.file("out/log.csv"));
  // integral: 4.000 s simulated in 0.081 s wall (49.4x real time); final force z 9.84 N against
  // reference 10.00 N; 1 mode switch, 0 contact losses; no safety stop; wrote D/log.csv and
  // D/summary.json; 6/6 expectations met (default.yaml's expect: block)
  const std::regex line(
      R"(^integral: 4\.000 s simulated in ([0-9.]+) s wall \(([0-9.e+]+)x real time\); final )"
      R"(force z (-?[0-9.]+) N against reference (-?[0-9.]+) N; 1 mode switch, 0 contact )"
      R"(losses; no safety stop; wrote (.+)/log\.csv and (.+)/summary\.json; 6/6 expectations )"
      R"(met\n$)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(r.out, m, line)) << r.out;
  // The figures are the run's: the same as summary.json and the log's last row (two decimals).
  EXPECT_NEAR(std::stod(m[1]), s["wall_s"].get<double>(), 0.0005 + 1e-9);
  EXPECT_NEAR(std::stod(m[2]), s["realtime_factor"].get<double>(),
              0.005 * s["realtime_factor"].get<double>());
  EXPECT_NEAR(std::stod(m[3]), s["final"]["TrueForc_z"].get<double>(), 0.005 + 1e-9);
  EXPECT_NEAR(std::stod(m[4]), log["RefForc[2]"].back(), 0.005 + 1e-9);
  EXPECT_EQ(m[5].str(), out);
  EXPECT_EQ(m[6].str(), out);
  EXPECT_EQ(s["mode_switches"].get<long>(), 1);
  // A safety stop and the force axes are said; --quiet prints nothing on stdout.
  ft::TempDir q;
  auto stop =
      ft::runScenario(q, ft::scenarioText("duration: 3\ncontroller: {type: cartesian_pd}\n"
                                          "hybrid: {force_axes: [z, rx]}\n"
                                          "input:\n  - {t: 0.0, axes: [0, 0, 1.0, 0, 0, 0]}\n"));
  ASSERT_EQ(stop.result.status, 3) << stop.result.err;
  EXPECT_NE(stop.result.out.find("; safety stop: measured force limit at t = "), std::string::npos)
      << stop.result.out;
  EXPECT_NE(stop.result.out.find(", final force rx "), std::string::npos) << stop.result.out;
  ft::TempDir e;
  auto quiet = ft::runScenario(e, shortPress("{type: integral}", 0.5), "--quiet");
  ASSERT_EQ(quiet.result.status, 0) << quiet.result.err;
  EXPECT_EQ(quiet.result.out, "");
  EXPECT_EQ(quiet.log.rows, 151u);
}

// Issue 21's command-line cases (issue 19's one parser): every subcommand accepts --flag=VALUE, and
// an error names what is allowed: the nearest flag when one is near, else every flag of that
// subcommand; a missing value, a value for a switch and a flag given twice say so. Each is one
// line, exit 2, nothing written.
TEST(Cli, OneParserForEverySubcommandNamesWhatIsAllowed) {
  ft::TempDir d;
  const std::string sc = "'" + ft::assetDir() + "/scenarios/default.yaml'";
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--bogus", "--bogus: found an unknown flag; allowed --scenario, --headless, --out"},
      {"--scenaro x.yaml",
       "--scenaro: found an unknown flag; allowed --scenario FILE (the nearest"},
      {"--headless --scenario " + sc,
       "--headless: found no --out DIR; allowed --headless --scenario FILE --out DIR"},
      {"--headless --out " + d.file("o") + " --scenario",
       "--scenario: found no FILE after it; allowed --scenario FILE or --scenario=FILE"},
      {"--scenario --headless", "--scenario: found the flag '--headless' where its FILE should be"},
      {"--headless=yes", "--headless: found the value 'yes' for a flag that takes none"},
      {"--headless --out a --out b --scenario " + sc, "--out: found it a second time"},
      {"default.yaml", "(a scenario is given with --scenario default.yaml)"},
      {"--log-memory=0", "--log-memory: found '0'; allowed a size in MiB in [1, 65536]"},
      {"--screenshot=x.jpg", "--screenshot: found 'x.jpg'; allowed a file name ending in .png"},
      {"compare --bogus",
       "forcelab compare: --bogus: found an unknown flag for forcelab compare; "
       "allowed --out or --help"},
      {"compare " + d.file("r"), "found no --out DIR; allowed forcelab compare RUN"},
      {"sweep", "forcelab sweep: found no SPEC.yaml; allowed forcelab sweep SPEC.yaml --out DIR"},
      {"sweep a.yaml b.yaml", "'b.yaml': found a second SPEC.yaml"},
      {"sweep a.yaml --jobs=x", "--jobs: found 'x'; allowed a number of worker threads in 1..4096"},
      {"sweep a.yaml --shrad 0/2",
       "--shrad: found an unknown flag for forcelab sweep; allowed "
       "--shard K/N (the nearest"},
      {"sweep --merge a --jobs 2",
       "--jobs: found an unknown flag for forcelab sweep --merge; allowed --out or --help"},
      {"sweep --merge --out " + d.file("m"), "found no SHARD_DIR; allowed forcelab sweep --merge"},
      {"test", "forcelab test: found no PATH; allowed forcelab test PATH"},
      {"test a.yaml --jobs=0", "--jobs: found '0'; allowed a number of worker threads in 1..4096"},
      {"test a.yaml --filtr '*.yaml'",
       "--filtr: found an unknown flag for forcelab test; allowed --filter GLOB (the nearest"},
      {"test a.yaml --keep-logs=yes", "--keep-logs: found the value 'yes' for a flag that takes"},
  };
  for (const auto& c : cases) {
    const std::string e = oneLineError(ft::runForcelab(c.args), c.args);
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.args << "\n" << e;
    EXPECT_NE(e.find("--help)"), std::string::npos) << e;  // "(see forcelab ... --help)"
  }
  EXPECT_TRUE(fs::is_empty(d.path));
  // --flag=VALUE runs as --flag VALUE does, byte for byte (a short press: without the
  // default scenario's expectations, which ask for its whole length).
  const auto a = ft::runForcelab("--headless --quiet --no-expect --scenario=" + sc +
                                 " --set=duration=0.5 --out=" + ft::shellQuote(d.file("eq")));
  const auto b = ft::runForcelab("--headless --quiet --no-expect --scenario " + sc +
                                 " --set duration=0.5 --out " + ft::shellQuote(d.file("sp")));
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(ft::readText(d.file("eq/log.csv")), ft::readText(d.file("sp/log.csv")));
}

// --help for each subcommand lists that subcommand's flags, from the same table the parser reads.
TEST(Cli, EverySubcommandHasItsHelp) {
  struct Case {
    std::string args;
    std::vector<std::string> flags;
  };
  for (const Case& c : std::vector<Case>{
           {"--help",
            {"--scenario FILE", "--headless", "--out DIR", "--set KEY=VALUE", "--log-memory MB",
             "forcelab compare RUN", "forcelab sweep SPEC.yaml"}},
           {"compare --help", {"usage: forcelab compare RUN [RUN ...] --out DIR", "--out DIR"}},
           {"sweep -h",
            {"usage: forcelab sweep SPEC.yaml", "--jobs N", "--shard K/N", "--keep-logs",
             "--set KEY=VALUE", "--points"}},
           {"sweep --merge --help", {"usage: forcelab sweep --merge SHARD_DIR... --out DIR"}},
           {"test --help",
            {"usage: forcelab test PATH...", "--jobs N", "--junit FILE", "--out DIR", "--keep-logs",
             "--set KEY=VALUE", "--filter GLOB"}}}) {
    const auto r = ft::runForcelab(c.args);
    EXPECT_EQ(r.status, 0) << c.args << ": " << r.err;
    for (const auto& f : c.flags)
      EXPECT_NE(r.out.find(f), std::string::npos) << c.args << ": " << f;
  }
  // The merge's help lists no flag a merge refuses.
  EXPECT_EQ(ft::runForcelab("sweep --merge --help").out.find("--jobs"), std::string::npos);
}

// Issue 21: without a display the desktop app printed "XDG_RUNTIME_DIR is invalid or not set" and
// waited forever (and SIGTERM took 3-5 s). It exits 2 at once with one line saying so and how to
// run without one; --screenshot without --headless is the desktop app too. `timeout` turns a
// hang into 124, which fails the test instead of hanging it.
TEST(Cli, WithoutADisplayTheDesktopAppExitsAtOnce) {
  for (const std::string& args : {std::string(), std::string("--screenshot x.png"),
                                  "--scenario '" + ft::assetDir() + "/scenarios/impact.yaml'"}) {
    const auto r = ft::runShell("env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER timeout 20 " +
                                ft::shellQuote(ft::forcelabBin()) + " " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("found no display"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--headless"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
  }
  // A headless run needs no display.
  ft::TempDir d;
  const auto h = ft::runShell(
      "env -u DISPLAY -u WAYLAND_DISPLAY " + ft::shellQuote(ft::forcelabBin()) +
      " --headless --quiet --no-expect --scenario '" + ft::assetDir() +
      "/scenarios/default.yaml' --set duration=0.2 --out " + ft::shellQuote(d.file("o")));
  EXPECT_EQ(h.status, 0) << h.err;
}

}  // namespace
