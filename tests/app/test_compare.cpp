// forcelab compare through the real program: compare.json keyed by the RUN as given with the
// metrics module's numbers, compare.png drawn through OSMesa with every run's colour in the plot,
// and bad input rejected with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "app/analysis/log_reader.hpp"
#include "common/run_forcelab.hpp"
#ifdef FORCELAB_HAVE_UI
#include "common/png.hpp"
#endif

namespace {

namespace ft = forcelab::testing;
namespace an = forcelab::app::analysis;

/// Three presses to 5, 10 and 15 N (the same half deflection with max_force 10, 20, 30 N).
struct ThreeRuns {
  ft::TempDir dir{"forcelab-compare"};
  std::vector<std::string> runs;
  ThreeRuns() {
    for (int f : {10, 20, 30}) {
      const std::string out = dir.file("press" + std::to_string(f));
      const auto r = ft::runForcelab(
          "--headless --scenario '" + ft::assetDir() + "/scenarios/default.yaml' --out '" + out +
          "' --set duration=2.5 --set teleop.max_force=" + std::to_string(f) + " --no-expect");
      EXPECT_EQ(r.status, 0) << r.err;
      runs.push_back(out);
    }
  }
};

TEST(Compare, JsonHoldsEveryRunsMetricsKeyedAsGiven) {
  ThreeRuns t;
  const auto r = ft::runForcelab("compare '" + t.runs[0] + "' '" + t.runs[1] + "' '" + t.runs[2] +
                                 "/log.csv' --out '" + t.dir.file("cmp") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = ft::readSummary(t.dir.file("cmp/compare.json"));
  ASSERT_TRUE(j.is_object());
  ASSERT_EQ(j.size(), 3u);
  const std::vector<std::string> keys = {t.runs[0], t.runs[1], t.runs[2] + "/log.csv"};
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(j.contains(keys[i])) << keys[i];
    const auto& run = j[keys[i]];
    EXPECT_TRUE(run["safety_stop"].is_null());
    ASSERT_TRUE(run.contains("z"));
    const auto& z = run["z"];
    for (const char* k : {"peak_force", "overshoot", "settle_time", "steady_error", "ringing_rms",
                          "contact_losses", "first_contact"})
      EXPECT_TRUE(z.contains(k)) << k;
    // The same numbers as the metrics module on the same log.
    an::RunSignals s;
    std::string err;
    ASSERT_TRUE(an::readLogCsv(t.runs[i] + "/log.csv", s, err)) << err;
    const an::RunMetrics m = an::computeMetrics(s);
    EXPECT_EQ(z["peak_force"].get<double>(), m.axes.at(0).peak_force);
    EXPECT_EQ(z["steady_error"].get<double>(), m.axes.at(0).steady_error);
    // Integral control tracks each command: the error is small next to 5-15 N (0.3 N allows the
    // slow ringing still decaying at 2.5 s).
    EXPECT_LT(std::abs(z["steady_error"].get<double>()), 0.3) << keys[i];
    EXPECT_EQ(z["contact_losses"].get<int>(), 0);
    // The tool starts 5 cm above the table at 0.1 m/s: contact at about 0.5 s.
    EXPECT_NEAR(z["first_contact"].get<double>(), 0.5, 0.05);
  }
}

#ifdef FORCELAB_HAVE_UI
TEST(Compare, PngShowsEveryRunsColourInThePlot) {
  ThreeRuns t;
  const auto r = ft::runForcelab("compare '" + t.runs[0] + "' '" + t.runs[1] + "' '" + t.runs[2] +
                                 "' --out '" + t.dir.file("cmp") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const ft::Image img = ft::readPng(t.dir.file("cmp/compare.png"));
  ASSERT_GT(img.w, 600);
  ASSERT_GT(img.h, 400);
  // ui::runColor(0..2): the TrueForc lines. Looked for in the right half of the plot (after the
  // impacts, where the three presses hold 5, 10 and 15 N apart; the legend is top-left), within
  // 40 per channel for the line's anti-aliased edge. A 1.5 px line across 500 px leaves hundreds.
  const std::array<std::array<int, 3>, 3> colours = {
      {{255, 140, 0}, {0, 190, 255}, {235, 60, 200}}};
  for (std::size_t i = 0; i < 3; ++i) {
    const int n =
        ft::countNear(img, colours[i], 40, img.w * 55 / 100, 60, img.w * 98 / 100, img.h - 160);
    EXPECT_GT(n, 100) << "run " << i << " colour missing from the plot";
  }
  // ... and nowhere near as much of a colour no run has (pure green): the count is the lines'.
  EXPECT_LT(
      ft::countNear(img, {0, 255, 0}, 40, img.w * 55 / 100, 60, img.w * 98 / 100, img.h - 160), 5);
}
#endif

TEST(Compare, BadInputWritesNothing) {
  ft::TempDir dir("forcelab-compare-bad");
  auto r = ft::runForcelab("compare '" + dir.file("nothing") + "' --out '" + dir.file("o") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("found no log.csv"), std::string::npos) << r.err;
  ft::writeText(dir.file("bad.csv"), "t,x\n1,2\n");
  r = ft::runForcelab("compare '" + dir.file("bad.csv") + "' --out '" + dir.file("o") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv:1: key 'RefForc[0]': found no such column"), std::string::npos)
      << r.err;
  r = ft::runForcelab("compare --out '" + dir.file("o") + "'");
  EXPECT_EQ(r.status, 2);
  r = ft::runForcelab("compare '" + dir.file("bad.csv") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
}

/// One short press's log, and folders holding it under other names (hard links: no copies).
struct OneLog {
  ft::TempDir dir{"forcelab-compare-many"};
  std::string log = dir.file("base/log.csv");
  OneLog() {
    // A short press (--no-expect: the default scenario's expectations ask for its whole length).
    const auto r = ft::runForcelab("--headless --quiet --no-expect --scenario '" + ft::assetDir() +
                                   "/scenarios/default.yaml' --set duration=1 --out '" +
                                   dir.file("base") + "'");
    EXPECT_EQ(r.status, 0) << r.err;
  }
  /// `n` run folders, each with the log as its log.csv; their names, quoted for the shell.
  std::string runs(int n) {
    std::string args;
    for (int i = 0; i < n; ++i) {
      const std::string d = dir.file("runs/" + std::to_string(i));
      std::filesystem::create_directories(d);
      std::error_code ec;
      std::filesystem::create_hard_link(log, d + "/log.csv", ec);
      args += ' ';
      args += ft::shellQuote(d);
    }
    return args;
  }
};

/// The log's text with every row's `controller` cell "integral" (the default press's) replaced by
/// `name`.
std::string withController(const std::string& text, const std::string& name) {
  std::string out = text;
  const std::string from = ",integral,", to = "," + name + ",";
  for (auto k = out.find(from, out.find('\n')); k != std::string::npos;
       k = out.find(from, k + to.size()))
    out.replace(k, from.size(), to);
  return out;
}

// Issue 21: bytes that are not UTF-8, in a `controller` cell or in a run folder's name (a legal
// Linux path), made nlohmann::json::dump throw: "internal error", exit 1, and an empty --out
// folder left behind. Every string reaching compare.json is UTF-8 now, those bytes written as the
// text \xNN, and the run's key is still the RUN as given, so escaped.
TEST(Compare, BytesThatAreNotUtf8AreEscapedInTheJson) {
  OneLog one;
  const std::string run = one.dir.file("run\xff\xfe");
  std::filesystem::create_directories(run);
  ASSERT_NE(ft::readText(one.log).find(",integral,"), std::string::npos);
  ft::writeText(run + "/log.csv", withController(ft::readText(one.log),
                                                 "integr\xe9"
                                                 "al"));
  const auto r =
      ft::runForcelab("compare " + ft::shellQuote(run) + " --out '" + one.dir.file("cmp") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = ft::readSummary(one.dir.file("cmp/compare.json"));
  ASSERT_TRUE(j.is_object());
  const std::string key = one.dir.file("run\\xff\\xfe");
  ASSERT_TRUE(j.contains(key)) << j.dump();
  EXPECT_EQ(j[key]["controllers"][0], "integr\\xe9al");
}

// A spreadsheet's CSV export starts with a UTF-8 byte-order mark: it was refused as "no column
// t". The mark is not part of the first name: the same metrics as without it.
TEST(Compare, AByteOrderMarkIsNotPartOfTheFirstColumn) {
  OneLog one;
  std::filesystem::create_directories(one.dir.file("bom"));
  ft::writeText(one.dir.file("bom/log.csv"), "\xEF\xBB\xBF" + ft::readText(one.log));
  an::RunSignals plain, bom;
  std::string err;
  ASSERT_TRUE(an::readLogCsv(one.log, plain, err)) << err;
  ASSERT_TRUE(an::readLogCsv(one.dir.file("bom/log.csv"), bom, err)) << err;
  EXPECT_EQ(an::computeMetrics(plain).axes.at(0).peak_force,
            an::computeMetrics(bom).axes.at(0).peak_force);
  // A time that is not finite is refused by name (the plots need times to lay out).
  std::string text = ft::readText(one.log);
  text.replace(text.find('\n') + 1, 1, "inf");
  ft::writeText(one.dir.file("inf.csv"), text);
  EXPECT_FALSE(an::readLogCsv(one.dir.file("inf.csv"), bom, err));
  EXPECT_NE(err.find(":2: key 't': found 'inf"), std::string::npos) << err;
}

// Issue 21: a row at t = 1e17, or forces of 1e20, made compare.png's tick loops add grid lines
// until memory ran out (SIGSEGV after 30-50 s). Both are drawn now, at once; `timeout` turns a
// hang into a failure instead of a stuck test.
TEST(Compare, HugeTimesAndForcesAreDrawnAtOnce) {
  OneLog one;
  const std::string text = ft::readText(one.log);
  // The last row moved to t = 1e17; every force column of another log at 1e20.
  std::string late = text;
  const auto last = late.rfind('\n', late.size() - 2) + 1;
  late.replace(last, late.find(',', last) - last, "1e17");
  std::filesystem::create_directories(one.dir.file("late"));
  ft::writeText(one.dir.file("late/log.csv"), late);
  std::string big;
  {
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    big = line + "\n";
    while (std::getline(in, line)) {
      // t, then RefForc/MezForc... numbers: every number but t (and the 0/1 columns, which stay
      // valid as long as they are not replaced: only cells holding a '.' are forces).
      std::string row;
      std::size_t a = 0;
      for (bool first = true;; first = false) {
        const std::size_t b = line.find(',', a);
        const std::string cell = line.substr(a, b == std::string::npos ? b : b - a);
        if (!first) row += ',';
        row += !first && cell.find('.') != std::string::npos ? "1e20" : cell;
        if (b == std::string::npos) break;
        a = b + 1;
      }
      big += row + "\n";
    }
  }
  std::filesystem::create_directories(one.dir.file("big"));
  ft::writeText(one.dir.file("big/log.csv"), big);
  for (const std::string run : {"late", "big"}) {
    const auto r = ft::runShell("timeout 60 " + ft::shellQuote(ft::forcelabBin()) + " compare " +
                                ft::shellQuote(one.dir.file(run)) + " --out " +
                                ft::shellQuote(one.dir.file("cmp-" + run)));
    EXPECT_EQ(r.status, 0) << run << ": " << r.err;
    EXPECT_TRUE(std::filesystem::exists(one.dir.file("cmp-" + run + "/compare.json"))) << run;
#ifdef FORCELAB_HAVE_UI
    EXPECT_TRUE(std::filesystem::exists(one.dir.file("cmp-" + run + "/compare.png"))) << run;
#endif
  }
}

#ifdef FORCELAB_HAVE_UI
// Issue 21: 20 runs shared 8 colours, and 800 runs made an image taller than the 8,192 px limit,
// found after compare.json was written. Many runs lay the table out in columns side by side (the
// image grows wider first); more than the largest image holds are refused before anything is
// written, naming the limit.
TEST(Compare, ManyRunsTakeColumnsOrAreRefusedBeforeAnythingIsWritten) {
  OneLog one;
  std::string args = "compare";
  args += one.runs(100);
  args += " --out " + ft::shellQuote(one.dir.file("cmp"));
  const auto r = ft::runForcelab(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const ft::Image img = ft::readPng(one.dir.file("cmp/compare.png"));
  // 100 table rows: two blocks of 50 rows side by side, 1280 px each (figures.cpp).
  EXPECT_EQ(img.w, 2 * 1280);
  EXPECT_EQ(img.h, 760 + 22 * 50);
  std::string many = "compare";
  many += one.runs(2100);
  many += " --out " + ft::shellQuote(one.dir.file("cmp2"));
  const auto big = ft::runForcelab(many);
  EXPECT_EQ(big.status, 2) << big.err;
  EXPECT_NE(big.err.find("found 2100 runs, 2100 rows of the metrics table; allowed at most 2022"),
            std::string::npos)
      << big.err;
  EXPECT_FALSE(std::filesystem::exists(one.dir.file("cmp2")));
}
#endif

}  // namespace
