// What a run writes, when writing goes wrong: a file-size limit (the disk-full case, made real with
// RLIMIT_FSIZE through `ulimit -f`), planted symbolic links, --out problems found before the run,
// and a log too large for the machine's memory. Every test runs the real program.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
namespace fs = std::filesystem;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

std::string defaultScenario() { return ft::assetDir() + "/scenarios/default.yaml"; }

std::set<std::string> listing(const std::string& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.insert(e.path().filename().string());
  return names;
}

/// Runs forcelab under `limits` (shell `ulimit` commands) in a subshell whose stderr goes through
/// a pipe (a file-size limit does not apply to pipes, so the message itself is never cut); returns
/// the program's exit status and its stderr.
struct Limited {
  int status = -1;
  std::string err;
};
Limited runLimited(const std::string& limits, const std::string& args) {
  const auto r = ft::runShell("( " + limits + "; " + ft::shellQuote(ft::forcelabBin()) + " " +
                              args + " >/dev/null; echo \"status $?\" >&2 ) 2>&1 | cat");
  Limited l;
  const auto k = r.out.rfind("status ");
  if (k != std::string::npos) {
    l.status = std::stoi(r.out.substr(k + 7));
    l.err = r.out.substr(0, k);
  }
  return l;
}

// A full disk, made real: RLIMIT_FSIZE. SIGXFSZ is ignored by the program, so the write fails with
// EFBIG. Each output is written, synced and closed into a temporary before anything is renamed,
// so the outputs of an earlier run in the folder stay exactly as they were.
TEST(Outputs, FileSizeLimitFailsTheRunAndLeavesTheFolderAsItWas) {
  ft::TempDir d;
  const std::string out = d.file("out");
  ASSERT_EQ(ft::runForcelab("--headless --scenario '" + defaultScenario() + "' --out '" + out + "'")
                .status,
            0);
  const std::string old_log = ft::readText(out + "/log.csv"),
                    old_summary = ft::readText(out + "/summary.json");
  ASSERT_GT(old_log.size(), 100000u);    // about 600 KB
  ASSERT_LT(old_summary.size(), 4000u);  // about 1.9 KB with default.yaml's six expectations
  // Another seed, so a successful write would change the bytes.
  ft::writeText(d.file("seed2.yaml"), ft::scenarioText("seed: 2\ninput:\n  - {t: 0.0, axes: [0, "
                                                       "0, 0.5, 0, 0, 0]}\n"));
  const std::string args =
      "--headless --scenario '" + d.file("seed2.yaml") + "' --out '" + out + "'";
  struct Case {
    const char*
        limit;  // 200 blocks of 512 B (dash) or 1 KiB (bash): summary.json fits, log.csv not
    const char* file;
  };
  for (const Case c : {Case{"ulimit -f 200", "/log.csv"}, Case{"ulimit -f 0", "/summary.json"}}) {
    const Limited r = runLimited(c.limit, args);
    EXPECT_EQ(r.status, 1) << c.limit << ": " << r.err;
    EXPECT_EQ(r.err, "forcelab: cannot write " + out + c.file + ": File too large\n") << c.limit;
    EXPECT_EQ(listing(out), (std::set<std::string>{"log.csv", "summary.json"})) << c.limit;
    EXPECT_EQ(ft::readText(out + "/log.csv"), old_log) << c.limit;
    EXPECT_EQ(ft::readText(out + "/summary.json"), old_summary) << c.limit;
  }
  // Into a fresh folder: nothing at all is left, not even a temporary.
  const Limited r = runLimited("ulimit -f 200", "--headless --scenario '" + defaultScenario() +
                                                    "' --out '" + d.file("fresh") + "'");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(listing(d.file("fresh")).empty());
}

// Temporaries are created exclusively with random names next to the target and never through a
// link; the target itself, if it is a link, is replaced and not followed.
TEST(Outputs, PlantedSymlinksAreNeverFollowed) {
  ft::TempDir d;
  const std::string out = d.file("out"), victim = d.file("victim.txt"),
                    victim2 = d.file("victim2.txt");
  fs::create_directories(out);
  ft::writeText(victim, "precious\n");
  ft::writeText(victim2, "also precious\n");
  const std::vector<std::string> planted = {"log.csv.part",
                                            "summary.json.part",
                                            "log.csv.tmp",
                                            "log.csv.tmp-AAAAAA",
                                            "log.csv.tmp-XXXXXX",
                                            "log.csv.tmp-000000",
                                            "summary.json.tmp-AAAAAA",
                                            "summary.json.tmp-XXXXXX"};
  for (const auto& p : planted) fs::create_symlink(victim, out + "/" + p);
  fs::create_symlink(victim2, out + "/log.csv");
  const auto r =
      ft::runForcelab("--headless --scenario '" + defaultScenario() + "' --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ft::readText(victim), "precious\n");
  EXPECT_EQ(ft::readText(victim2), "also precious\n");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out + "/log.csv")));
  EXPECT_EQ(ft::readText(out + "/log.csv").rfind("t,RefForc[0]", 0), 0u);
  std::set<std::string> expect(planted.begin(), planted.end());
  expect.insert("log.csv");
  expect.insert("summary.json");
  EXPECT_EQ(listing(out), expect);  // no temporary of ours left, the planted links untouched
}

// mkstemp creates 0600; the outputs get what a new file gets (0666 less the umask).
TEST(Outputs, FilesGetTheUsualMode) {
  for (const auto& [mask, mode] : {std::pair{"022", 0644}, std::pair{"077", 0600}}) {
    ft::TempDir d;
    const auto r = ft::runShell(
        std::string("umask ") + mask + "; " + ft::shellQuote(ft::forcelabBin()) +
        " --headless --quiet --scenario '" + defaultScenario() + "' --out '" + d.file("out") + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* f : {"/log.csv", "/summary.json"}) {
      struct stat st {};
      ASSERT_EQ(::stat((d.file("out") + f).c_str(), &st), 0);
      EXPECT_EQ(st.st_mode & 0777, static_cast<unsigned>(mode)) << mask << f;
    }
  }
}

// --out is checked before the simulation is built: exit 2 (a bad flag), one line, no run (no
// summary line), nothing created. It used to be found only after the whole run (exit 1), also
// (issue 21) under /proc or /sys, for a 4096-character path, a 300-character name and
// "file/../dd" (the kernel needs `file` to be a folder to walk through it, whatever ".." says).
TEST(Outputs, OutProblemsAreFoundBeforeTheRun) {
  ft::TempDir d;
  ft::writeText(d.file("file"), "x");
  fs::create_directories(d.file("taken/log.csv"));
  struct Case {
    std::string out, expect;
  };
  const std::vector<Case> cases = {
      {d.file("file"), "--out " + d.file("file") + ": found a file where a folder should be"},
      {d.file("file") + "/sub",
       ": found a file at " + d.file("file") + " where a folder should be"},
      {d.file("taken"), "found a folder at " + d.file("taken") + "/log.csv; allowed a file"},
      {"", "--out: found an empty folder name"},
      {d.file("file") + "/../dd", ": found a file at " + d.file("file") + " where a folder"},
      {d.file(std::string(300, 'n')), "found a name of 300 bytes"},
      {d.file(std::string(4096, 'p')), "found a path of "},
      // Root may write in /proc's folders by their mode; only creating a file there tells.
      {"/proc/forcelab-out", "--out /proc/forcelab-out: found the folder /proc "},
      {"/proc/self", "--out /proc/self: found a folder "},
  };
  for (const auto& c : cases) {
    const auto r =
        ft::runForcelab("--headless --scenario '" + defaultScenario() + "' --out '" + c.out + "'");
    EXPECT_EQ(r.status, 2) << c.out << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << c.out;
  }
  EXPECT_EQ(listing(d.path.string()), (std::set<std::string>{"file", "taken"}));
}

/// The program and a scenario that an unprivileged user can run, in a world-readable folder of
/// their own: the checkout may lie in a folder other users cannot enter (a home of mode 0700,
/// /root, a mktemp -d folder), where user 65534 could read neither the program nor the assets.
struct Unprivileged {
  std::string as_user;   // the command's prefix ("" when not root: the test's own user will do)
  std::string bin;       // the program
  std::string scenario;  // a short press on a copy of the DD Arm II
  explicit Unprivileged(const ft::TempDir& d) {
    fs::permissions(d.path, fs::perms(0755));
    bin = ft::forcelabBin();
    scenario = d.file("press.yaml");
    ft::writeText(scenario,
                  "arm: {model: ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, "
                  "0.0]}\nduration: 0.3\n");
    fs::copy_file(ft::assetDir() + "/arms/ddarm2.urdf", d.file("ddarm2.urdf"));
    if (::geteuid() != 0) return;
    as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    fs::create_directories(d.file("bin"));
    bin = d.file("bin/forcelab");
    fs::copy_file(ft::forcelabBin(), bin);
    for (const std::string& f : {bin, scenario, d.file("ddarm2.urdf")})
      fs::permissions(f, fs::perms(0755));
    fs::permissions(d.file("bin"), fs::perms(0755));
  }
};

// A folder this process may not write in. Root may write anywhere, so as root the program runs as
// the unprivileged user 65534 (setpriv, util-linux), for whom the 0555 folder is read-only; that
// user runs its own copy of the program on its own copy of the inputs (issue 21: in a 0700
// checkout the error was about the scenario, not about the folder this test means).
TEST(Outputs, ReadOnlyFolderIsFoundBeforeTheRun) {
  if (::geteuid() == 0 && ft::runShell("command -v setpriv").status != 0)
    GTEST_SKIP() << "no setpriv";
  ft::TempDir d;
  const Unprivileged u(d);
  // The user can run the program on its inputs at all (else the checks below prove nothing).
  const auto ok =
      ft::runShell(u.as_user + ft::shellQuote(u.bin) + " --headless --quiet --scenario " +
                   ft::shellQuote(u.scenario) + " --out " + ft::shellQuote("/dev/null/x"));
  EXPECT_EQ(ok.err.find(u.scenario), std::string::npos) << ok.err;
  const std::string ro = d.file("ro");
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms(0555));
  for (const std::string& out : {ro, ro + "/sub"}) {
    const auto r = ft::runShell(u.as_user + ft::shellQuote(u.bin) + " --headless --scenario " +
                                ft::shellQuote(u.scenario) + " --out '" + out + "'");
    EXPECT_EQ(r.status, 2) << out << ": " << r.err;
    EXPECT_NE(r.err.find("this process cannot write in (Permission denied); allowed a writable "
                         "folder"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_TRUE(listing(ro).empty());
  fs::permissions(ro, fs::perms(0755));
}

// The log is allocated before the first cycle; one that cannot fit in the memory the process has
// (here an address-space limit, `ulimit -v`, the kind of cap under which a run used to die with
// bad_alloc at the write) is refused at once, naming duration, rate and bytes. The sanitizers
// reserve terabytes of address space, so the limit cannot be tested under them.
TEST(Outputs, LogTooLargeForMemoryIsRefusedBeforeTheRun) {
  if (kSanitized) GTEST_SKIP() << "ulimit -v cannot be combined with a sanitizer's shadow memory";
  ft::TempDir d;
  // 1e7 + 1 rows of the log (240 B each here: 2.4 GB) under a 1.5 GB address-space limit.
  ft::writeText(d.file("big.yaml"),
                ft::scenarioText("duration: 1000\nrates: {control: 10000, sensor: 10000, "
                                 "interpolator: 10000, physics: 20000}\n"));
  const std::string limit = "ulimit -v 1500000";
  for (const bool realtime : {false, true}) {
    const Limited r = runLimited(limit, std::string("--headless ") +
                                            (realtime ? "--realtime " : "") + "--scenario '" +
                                            d.file("big.yaml") + "' --out '" + d.file("out") + "'");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(
        r.err.find("key 'duration': found 1000 s at 10000 Hz control: a log of 10000001 rows"),
        std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(" bytes"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(the address-space limit (ulimit -v))"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("mlockall") != std::string::npos, realtime) << r.err;
    EXPECT_FALSE(fs::exists(d.file("out")));
  }
  // The same limit leaves room for an ordinary run: the check refuses only what cannot fit.
  const Limited ok = runLimited(limit, "--headless --quiet --scenario '" + defaultScenario() +
                                           "' --out '" + d.file("ok") + "'");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(fs::exists(d.file("ok/log.csv")));
}

}  // namespace
