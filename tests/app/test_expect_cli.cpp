// Scenarios as tests through the real program: a headless run judged by its expect: block (exit
// status, the stdout line, summary.json), --no-expect and --set on expectations, an expected
// safety stop, invalid expectations (exit 2, nothing written), and `forcelab test` on a folder
// mixing passing, failing, invalid and expectation-free files, its JUnit XML read back by a real
// JUnit reader (Debian's python3-junitparser), Ctrl-C halfway through a suite, and progress
// shown on a terminal only (a pseudo-terminal here), never into a pipe or a file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
namespace fs = std::filesystem;

namespace {

/// The default press (integral control, 10 N on 1e4 N/m, contact at about 0.5 s), `duration` s.
std::string press(double duration, const std::string& expect, const std::string& extra = "") {
  return ft::scenarioText("duration: " + std::to_string(duration) + "\n" + extra +
                          "input:\n  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}\nexpect:\n" + expect);
}

// The press settles on 10 N within 0.2 N by 1.5 s (integral control's slow pole ~ 6 /s: 1 s after
// contact the step's transient is e^-6 of it; seen 9.9-10.05 N); asking for 20 N fails on purpose
// with the value measured near 10 N.
const std::string kPasses =
    "  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.3}\n"
    "  - {count: contact_losses, max: 0}\n"
    "  - {safety_stop: none}\n";
const std::string kFails =
    "  - {count: contact_losses, max: 0}\n"
    "  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 20, tol: 0.1}\n"
    "  - {safety_stop: none}\n";

std::string run(const std::string& scenario, const std::string& out,
                const std::string& extra = "") {
  return "--headless --scenario " + ft::shellQuote(scenario) + " --out " + ft::shellQuote(out) +
         " " + extra;
}

/// junitparser (Debian's python3-junitparser, run by Debian's /usr/bin/python3) reads the file
/// and prints one line per testcase: "SUITE|NAME|result|message" (result pass or failure, the
/// failures' messages joined by " ~ "), then "total TESTS FAILURES".
std::string readJunit(const std::string& path) {
  ft::TempDir d("forcelab-junit");
  ft::writeText(d.file("read.py"),
                "import sys\n"
                "from junitparser import JUnitXml, Failure\n"
                "xml = JUnitXml.fromfile(sys.argv[1])\n"
                "n = f = 0\n"
                "for suite in xml:\n"
                "    for case in suite:\n"
                "        fails = [r for r in case.result if isinstance(r, Failure)]\n"
                "        n += 1\n"
                "        f += 1 if fails else 0\n"
                "        print('%s|%s|%s|%s' % (suite.name, case.name,\n"
                "              'failure' if fails else 'pass',\n"
                "              ' ~ '.join(x.message for x in fails)))\n"
                "print('total %d %d' % (n, f))\n");
  const auto r = ft::runShell("/usr/bin/python3 " + ft::shellQuote(d.file("read.py")) + " " +
                              ft::shellQuote(path));
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

}  // namespace

TEST(ExpectRun, AFailingExpectationHasItsOwnExitStatusAndSaysWhatItMeasured) {
  ft::TempDir d;
  ft::writeText(d.file("s.yaml"), press(2.0, kFails));
  const auto r = ft::runForcelab(run(d.file("s.yaml"), d.file("o")));
  EXPECT_EQ(r.status, 4) << r.err;
  // The line ends with the first failed expectation, its line in the file and the value measured.
  const std::string tail =
      "; expectation failed (line 7): mean TrueForc z over the last 0.5 s = "
      "20 +- 0.1 N; measured ";
  ASSERT_NE(r.out.find(tail), std::string::npos) << r.out;
  const double measured = std::stod(r.out.substr(r.out.find(tail) + tail.size()));
  EXPECT_NEAR(measured, 10.0, 0.3);
  EXPECT_NE(r.err.find("forcelab: expectation failed (line 7)"), std::string::npos) << r.err;
  const auto s = ft::readSummary(d.file("o/summary.json"));
  ASSERT_EQ(s["expectations"].size(), 3u);
  EXPECT_EQ(s["expectations"][0]["line"], 6);
  EXPECT_EQ(s["expectations"][0]["pass"], true);
  EXPECT_EQ(s["expectations"][1]["pass"], false);
  EXPECT_EQ(s["expectations"][1]["state"], "fail");
  EXPECT_NEAR(s["expectations"][1]["measured"].get<double>(), measured, 0.01);
  EXPECT_EQ(s["expectations"][1]["text"], "mean TrueForc z over the last 0.5 s = 20 +- 0.1 N");
  EXPECT_EQ(s["expectations_failed"], 1);
  // The log is the same as without expectations: they only read it.
  const auto plain = ft::runForcelab(run(d.file("s.yaml"), d.file("p"), "--no-expect"));
  EXPECT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(ft::readText(d.file("p/log.csv")), ft::readText(d.file("o/log.csv")));
  EXPECT_EQ(plain.out.find("expectation"), std::string::npos) << plain.out;
  EXPECT_FALSE(ft::readSummary(d.file("p/summary.json")).contains("expectations"));
}

TEST(ExpectRun, MetExpectationsEndTheLineAndSetWorksOnThem) {
  ft::TempDir d;
  ft::writeText(d.file("s.yaml"), press(2.0, kPasses));
  const auto r = ft::runForcelab(run(d.file("s.yaml"), d.file("o")));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("summary.json; 3/3 expectations met\n"), std::string::npos) << r.out;
  // --set edits an expectation like any key; an invalid one is exit 2 naming the override.
  const auto f = ft::runForcelab(run(d.file("s.yaml"), d.file("f"), "--set 'expect[0].near=15'"));
  EXPECT_EQ(f.status, 4) << f.err;
  const auto bad = ft::runForcelab(run(d.file("s.yaml"), d.file("b"), "--set 'expect[0].tol=-1'"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err,
            "forcelab: --set expect[0].tol=-1: key 'expect[0].tol': found -1; allowed a number "
            ">= 0\n");
  EXPECT_FALSE(fs::exists(d.file("b")));
  // Another strategy held to the same expectations: impedance control never force-controls z
  // (and the held deflection keeps driving its reference into the table until the measured force
  // stops it: a stop nothing expects, so the exit status is 3, the contract's, not 4).
  ft::writeText(d.file("m.yaml"), press(2.0,
                                        "  - {metric: steady_error, axis: z, near: 0, "
                                        "tol: 0.5}\n"));
  const auto imp =
      ft::runForcelab(run(d.file("m.yaml"), d.file("i"), "--set controller.type=impedance"));
  EXPECT_EQ(imp.status, 3) << imp.err;
  EXPECT_NE(imp.out.find("measured none (z was never force controlled)"), std::string::npos)
      << imp.out;
}

// An operator stop at 1 s: exit 3 unless the file expects it; expected in a window it is not a
// failure (exit 0); expected elsewhere, the stop is unexpected again (3).
TEST(ExpectRun, ASafetyStopTheFileExpectsIsNotAFailure) {
  ft::TempDir d;
  const std::string stop = "events:\n  - {t: 1.0, safety_stop: operator}\n";
  ft::writeText(d.file("a.yaml"),
                press(1.5, "  - {safety_stop: operator stop, from: 0.9, to: 1.1}\n", stop));
  ft::writeText(d.file("b.yaml"),
                press(1.5, "  - {safety_stop: operator stop, from: 1.2, to: 1.4}\n", stop));
  const auto a = ft::runForcelab(run(d.file("a.yaml"), d.file("a")));
  EXPECT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.err.find("safety stop: operator stop (t = 1.000 s), as the scenario expects"),
            std::string::npos)
      << a.err;
  EXPECT_NE(a.out.find("1/1 expectations met"), std::string::npos) << a.out;
  const auto b = ft::runForcelab(run(d.file("b.yaml"), d.file("b")));
  EXPECT_EQ(b.status, 3) << b.err;
  EXPECT_NE(b.out.find("measured none (no safety stop in the window)"), std::string::npos) << b.out;
}

TEST(ExpectRun, AnInvalidExpectationIsExit2WithNothingWritten) {
  ft::TempDir d;
  ft::writeText(d.file("s.yaml"), press(2.0,
                                        "  - {signal: TrueForce, axis: z, stat: mean, "
                                        "min: 0}\n"));
  const auto r = ft::runForcelab(run(d.file("s.yaml"), d.file("o")));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("forcelab: " + d.file("s.yaml") +
                            ":6: key 'expect[0].signal': found TrueForce; allowed a log column",
                        0),
            0u)
      << r.err;
  EXPECT_FALSE(fs::exists(d.file("o")));
}

// ---- forcelab test ------------------------------------------------------------------------------

namespace {

/// A folder with: two passing scenarios (one in a subfolder), a failing one, one whose
/// expectations do not load, one broken beyond YAML that says expect:, a scenario without
/// expectations, and a sweep spec (not a scenario).
void mixedFolder(const ft::TempDir& d) {
  fs::create_directories(d.path / "suite/sub");
  ft::writeText(d.file("suite/pass.yaml"), press(2.0, kPasses));
  ft::writeText(d.file("suite/sub/pass2.yaml"), press(2.0, kPasses));
  ft::writeText(d.file("suite/fail.yaml"), press(2.0, kFails));
  ft::writeText(d.file("suite/invalid.yaml"),
                press(2.0, "  - {metric: overshoot, axis: q, max: 1}\n"));
  ft::writeText(d.file("suite/broken.yaml"), "duration: [1\nexpect:\n  - {count: contacts}\n");
  ft::writeText(d.file("suite/plain.yaml"), ft::scenarioText("duration: 1.0\n"));
  ft::writeText(d.file("suite/spec.yaml"),
                "scenario: plain.yaml\naxes:\n  surface.stiffness: [1e3, 1e4]\n");
}

}  // namespace

TEST(ExpectTest, AMixedFolderPassesFailsAndSkipsEachForItsReason) {
  ft::TempDir d;
  mixedFolder(d);
  const auto r =
      ft::runForcelab("test " + ft::shellQuote(d.file("suite")) + " --jobs 2 --junit " +
                      ft::shellQuote(d.file("j.xml")) + " --out " + ft::shellQuote(d.file("kept")));
  EXPECT_EQ(r.status, 4) << r.err;
  // One line per scenario, then the plain line CI systems read.
  EXPECT_NE(r.out.find("PASS "), std::string::npos);
  for (const char* name : {"suite/pass.yaml", "suite/sub/pass2.yaml"})
    EXPECT_NE(r.out.find(std::string(" s  ") + d.file(name) + "\n"), std::string::npos)
        << name << "\n"
        << r.out;
  EXPECT_NE(r.out.find("/suite/fail.yaml: line 7: mean TrueForc z over the last 0.5 s = 20 +- "
                       "0.1 N; measured "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("/suite/invalid.yaml: " + d.file("suite/invalid.yaml") +
                       ":6: key 'expect[0].axis': found q"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("/suite/broken.yaml: " + d.file("suite/broken.yaml") + ":"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1), "2 passed, 3 failed\n") << r.out;
  EXPECT_NE(r.err.find("skipped 2 files: 1 no expectations (" + d.file("suite/plain.yaml") +
                       "); 1 not a scenario (" + d.file("suite/spec.yaml") + ")"),
            std::string::npos)
      << r.err;
  // The failed scenario's outputs are kept (to open in forcelab compare), not the passing ones'.
  const std::string kept = d.file("kept") + d.path.string() + "/suite/fail";
  EXPECT_TRUE(fs::exists(kept + "/log.csv")) << kept;
  EXPECT_EQ(ft::readSummary(kept + "/summary.json")["expectations_failed"], 1);
  EXPECT_FALSE(fs::exists(d.file("kept") + d.path.string() + "/suite/pass"));
  // JUnit, read back by junitparser: a suite per folder, a case per scenario, the failures with
  // the value measured.
  const std::string j = readJunit(d.file("j.xml"));
  EXPECT_NE(j.find(d.file("suite") + "|pass.yaml|pass|\n"), std::string::npos) << j;
  EXPECT_NE(j.find(d.file("suite/sub") + "|pass2.yaml|pass|\n"), std::string::npos) << j;
  EXPECT_NE(j.find(d.file("suite") + "|fail.yaml|failure|line 7: mean TrueForc z over the last "
                                     "0.5 s = 20 +- 0.1 N; measured "),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("|invalid.yaml|failure|" + d.file("suite/invalid.yaml") + ":6:"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("total 5 3\n"), std::string::npos) << j;
  // --filter keeps what matches; --keep-logs keeps every scenario's outputs.
  const auto f =
      ft::runForcelab("test " + ft::shellQuote(d.file("suite")) + " --filter 'pass*.yaml' --out " +
                      ft::shellQuote(d.file("all")) + " --keep-logs");
  EXPECT_EQ(f.status, 0) << f.err;
  EXPECT_NE(f.out.find("2 passed, 0 failed\n"), std::string::npos) << f.out;
  EXPECT_TRUE(fs::exists(d.file("all") + d.path.string() + "/suite/pass/log.csv"));
  // --set applies to every scenario: the passing ones now ask for 15 N.
  const auto s = ft::runForcelab("test " + ft::shellQuote(d.file("suite/pass.yaml")) +
                                 " --set 'expect[0].near=15'");
  EXPECT_EQ(s.status, 4) << s.err;
  EXPECT_NE(s.out.find("0 passed, 1 failed\n"), std::string::npos) << s.out;
}

// Ctrl-C halfway: six 3 s presses on one worker; SIGINT after the first has passed stops the
// rest, and the JUnit file and the summary line still say what finished.
TEST(ExpectTest, CtrlCHalfwayStillWritesTheJunitFileAndTheSummary) {
  ft::TempDir d;
  fs::create_directories(d.path / "suite");
  for (int i = 0; i < 6; ++i)
    ft::writeText(d.file("suite/p" + std::to_string(i) + ".yaml"), press(3.0, kPasses));
  const std::string out = ft::shellQuote(d.file("out")), j = ft::shellQuote(d.file("j.xml"));
  const auto r =
      ft::runShell(ft::shellQuote(ft::forcelabBin()) + " test " + ft::shellQuote(d.file("suite")) +
                   " --jobs 1 --junit " + j + " >" + out + " 2>" + ft::shellQuote(d.file("err")) +
                   " & p=$!\n" + "i=0; until grep -q PASS " + out +
                   "; do sleep 0.02; i=$((i+1)); [ $i -gt 1500 ] && break; done\n" +
                   "kill -INT $p; wait $p; echo $?");
  EXPECT_EQ(std::stoi(r.out), 1) << ft::readText(d.file("err"));
  const std::string o = ft::readText(d.file("out"));
  const std::string err = ft::readText(d.file("err"));
  EXPECT_NE(err.find("forcelab test: interrupted by SIGINT: "), std::string::npos) << err;
  const std::string j_read = readJunit(d.file("j.xml"));
  const auto total = j_read.find("total ");
  ASSERT_NE(total, std::string::npos) << j_read;
  const int finished = std::stoi(j_read.substr(total + 6));
  EXPECT_GE(finished, 1);
  EXPECT_LT(finished, 6);
  EXPECT_NE(o.find(std::to_string(finished) + " passed, 0 failed\n"), std::string::npos) << o;
}

namespace {

/// Runs forcelab with `args` on a pseudo-terminal (stdout and stderr both on it) and returns
/// everything it wrote there.
std::string onTerminal(const std::vector<std::string>& args) {
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    std::vector<char*> argv;
    const std::string bin = ft::forcelabBin();
    argv.push_back(const_cast<char*>(bin.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has closed the terminal
    out.append(buf, static_cast<std::size_t>(n));
  }
  int st = 0;
  waitpid(pid, &st, 0);
  close(master);
  return out;
}

}  // namespace

// The progress line: on a terminal it stays current ("\r" and erased at the end); into a pipe or
// a file, none. Both for `forcelab test` and for a long headless run (first drawn after 1 s of
// wall time: a 45 s press runs about 1.5 s at the default press's 30x real time).
TEST(ExpectTest, ProgressOnATerminalOnlyNeverIntoAPipeOrAFile) {
  ft::TempDir d;
  fs::create_directories(d.path / "suite");
  for (int i = 0; i < 4; ++i)
    ft::writeText(d.file("suite/p" + std::to_string(i) + ".yaml"), press(3.0, kPasses));
  const std::string tty = onTerminal({"test", d.file("suite"), "--jobs", "1"});
  EXPECT_NE(tty.find("\r\033[Ktest: "), std::string::npos) << tty;
  EXPECT_NE(tty.find(" running, "), std::string::npos) << tty;
  EXPECT_NE(tty.find("4 passed, 0 failed"), std::string::npos) << tty;
  const auto piped = ft::runForcelab("test " + ft::shellQuote(d.file("suite")) + " --jobs 1");
  EXPECT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.err.find('\r'), std::string::npos) << piped.err;
  EXPECT_EQ(piped.out.find('\r'), std::string::npos) << piped.out;
  EXPECT_EQ(piped.err.find("running"), std::string::npos) << piped.err;

  ft::writeText(d.file("long.yaml"), press(45.0, "  - {count: contact_losses, max: 0}\n"));
  const std::string run_tty =
      onTerminal({"--headless", "--scenario", d.file("long.yaml"), "--out", d.file("lo")});
  EXPECT_NE(run_tty.find(" s simulated, "), std::string::npos) << run_tty;
  EXPECT_NE(run_tty.find("x real time"), std::string::npos) << run_tty;
  const auto run_pipe = ft::runForcelab(run(d.file("long.yaml"), d.file("lp")));
  EXPECT_EQ(run_pipe.status, 0) << run_pipe.err;
  EXPECT_EQ(run_pipe.err.find("simulated"), std::string::npos) << run_pipe.err;
}
