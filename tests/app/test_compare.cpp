// forcelab compare through the real program: compare.json keyed by the RUN as given with the
// metrics module's numbers, compare.png drawn through OSMesa with every run's colour in the plot,
// and bad input rejected with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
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

}  // namespace
