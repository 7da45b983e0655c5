// forcelab sweep through the real program: results independent of the worker count, shards merged
// byte for byte into the whole run's outputs, every outcome class reached by a purpose-made point,
// an invalid point reported in its row while the sweep goes on, a point equal to the headless run
// of the same overrides, the map's pixels, the cell -> scenario API and the spec's errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>

#include "app/analysis/log_reader.hpp"
#include "app/config/scenario.hpp"
#include "app/config/validate.hpp"
#include "app/sweep/results.hpp"
#include "app/sweep/runner.hpp"
#include "app/sweep/shard.hpp"
#include "app/sweep/spec.hpp"
#include "common/run_forcelab.hpp"
#include "control/model/arm_model.hpp"
#ifdef FORCELAB_HAVE_UI
#include "common/png.hpp"
#endif

namespace {

namespace ft = forcelab::testing;
namespace fs = std::filesystem;
namespace sw = forcelab::app::sweep;

// The default press for 2.5 s. Each (Kfi, Kv[2]) pair is purpose-made for one class (measured; the
// classes follow from the metrics' definitions, app/analysis/metrics.hpp):
//  Kv -1 N s/m: outside Kv's range [0, 5000]: invalid (the sweep goes on).
//  Kfi 2, Kv 20: Kv = m Kfi with m about 10 kg is the stability boundary: the contact bounces
//    (contact_lost).
//  Kfi 20, Kv 20: far below the boundary: the force grows until the safety filter stops the arm
//    at 150 N (safety_stop).
//  Kfi 2, Kv 400 and 1500: far above it: slow, and with eq. 27's lagged velocity the heavy
//    damping rings (oscillating; 0.46 and 1.06 N RMS in the final window).
//  Kfi 20, Kv 1500: the lagged damping's ringing loses the contact (contact_lost).
//  Kfi 20, Kv 400: inside the stable band, settled at 1.4 s (settled; with the free axes'
//    rx/ry Kp of 60 N m/rad it rings 0.40 N RMS still at 2 s, hence 2.5 s runs).
const std::string kSpec =
    "scenario: default.yaml\n"
    "seeds: 1\n"
    "axes:\n"
    "  controller.gains.Kfi: [2, 20]\n"
    "  controller.gains.Kv[2]: [-1, 20, 400, 1500]\n"
    "map:\n"
    "  x: controller.gains.Kfi\n"
    "  y: controller.gains.Kv[2]\n"
    "  color: steady_error\n"
    "  line: {slope: 10, label: Kv = 10 Kfi}\n";

struct SweepFixture : ::testing::Test {
  ft::TempDir dir{"forcelab-sweep"};
  std::string spec = dir.file("spec.yaml");
  void SetUp() override { ft::writeText(spec, kSpec); }
  /// A sweep of 2.5 s runs, or of `duration` s (each key may be overridden once).
  ft::RunResult sweep(const std::string& out, const std::string& extra,
                      const std::string& duration = "2.5") {
    return ft::runForcelab("sweep '" + spec + "' --out '" + dir.file(out) +
                           "' --set duration=" + duration + " " + extra);
  }
  std::string text(const std::string& rel) { return ft::readText(dir.file(rel)); }
};

TEST_F(SweepFixture, SameResultsAtOneAndTwoWorkersAndEveryClassReached) {
  const auto one = sweep("one", "--jobs 1");
  ASSERT_EQ(one.status, 0) << one.err;
  const auto two = sweep("two", "--jobs 2");
  ASSERT_EQ(two.status, 0) << two.err;
  const std::string r1 = text("one/results.csv");
  EXPECT_EQ(r1, text("two/results.csv"));
  EXPECT_EQ(text("one/sweep.json"), text("two/sweep.json"));
  // The progress line: points done of total, runs per second and the classes so far.
  EXPECT_NE(one.err.find("sweep: 8/8 points"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("runs/s"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("settled 1 oscillating 2 contact_lost 2 safety_stop 1 invalid 2"),
            std::string::npos)
      << one.err;

  sw::Results res;
  std::string err;
  ASSERT_TRUE(sw::parseResults(r1, "results.csv", res, err)) << err;
  ASSERT_EQ(res.rows.size(), 8u);
  EXPECT_EQ(res.axis_keys,
            (std::vector<std::string>{"controller.gains.Kfi", "controller.gains.Kv[2]"}));
  EXPECT_EQ(res.metric_axes, std::vector<int>{2});
  auto cls = [&](const std::string& kfi, const std::string& kv) {
    for (const auto& r : res.rows)
      if (r.values[0] == kfi && r.values[1] == kv)
        return std::string(forcelab::app::analysis::outcomeName(r.cls));
    return std::string("none");
  };
  EXPECT_EQ(cls("2", "-1"), "invalid");
  EXPECT_EQ(cls("20", "-1"), "invalid");
  EXPECT_EQ(cls("2", "20"), "contact_lost");
  EXPECT_EQ(cls("20", "20"), "safety_stop");
  EXPECT_EQ(cls("2", "1500"), "oscillating");
  EXPECT_EQ(cls("20", "400"), "settled");
  // The invalid point's row says why, on one line, naming the key; its metrics are empty.
  const auto& inv = res.rows[0];
  EXPECT_EQ(inv.reason,
            "--set controller.gains.Kv[2]=-1: key 'controller.gains.Kv[2]': found -1; allowed a "
            "number in [0, 5000] N s/m");
  EXPECT_FALSE(inv.metrics.at(0)[0]);
  // The safety stop's reason is in its row.
  for (const auto& r : res.rows) {
    if (r.cls == forcelab::app::analysis::Outcome::kSafetyStop) {
      EXPECT_EQ(r.safety_stop, "measured force limit");
    }
  }
}

TEST_F(SweepFixture, ShardsMergeIntoTheWholeRunByteForByte) {
  const auto whole = sweep("whole", "--jobs 2");
  ASSERT_EQ(whole.status, 0) << whole.err;
  std::string dirs;
  for (int k = 0; k < 3; ++k) {
    const auto s =
        sweep("shards/" + std::to_string(k), "--jobs 1 --shard " + std::to_string(k) + "/3");
    ASSERT_EQ(s.status, 0) << s.err;
    EXPECT_FALSE(fs::exists(dir.file("shards/" + std::to_string(k) + "/results.csv")));
    dirs += " '" + dir.file("shards/" + std::to_string(k)) + "'";
  }
  const auto m = ft::runForcelab("sweep --merge" + dirs + " --out '" + dir.file("merged") + "'");
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(text("whole/results.csv"), text("merged/results.csv"));
  EXPECT_EQ(text("whole/sweep.json"), text("merged/sweep.json"));
#ifdef FORCELAB_HAVE_UI
  EXPECT_EQ(text("whole/map.png"), text("merged/map.png"));
  EXPECT_GT(text("merged/map.png").size(), 1000u);
#endif
  // A missing shard, a shard twice, and shards of another sweep are refused, writing nothing.
  auto bad = ft::runForcelab("sweep --merge '" + dir.file("shards/0") + "' '" +
                             dir.file("shards/1") + "' --out '" + dir.file("bad") + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("found no shard 2 of 3"), std::string::npos) << bad.err;
  bad = ft::runForcelab("sweep --merge" + dirs + " '" + dir.file("shards/1") + "' --out '" +
                        dir.file("bad") + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("a second time"), std::string::npos) << bad.err;
  const auto other = ft::runForcelab("sweep '" + spec + "' --out '" + dir.file("other") +
                                     "' --set duration=1 --shard 2/3");
  ASSERT_EQ(other.status, 0) << other.err;
  bad = ft::runForcelab("sweep --merge '" + dir.file("shards/0") + "' '" + dir.file("shards/1") +
                        "' '" + dir.file("other") + "' --out '" + dir.file("bad") + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("another sweep"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir.file("bad")));
}

TEST_F(SweepFixture, APointIsTheHeadlessRunOfItsOverrides) {
  ASSERT_EQ(sweep("s", "--jobs 2 --keep-logs").status, 0);
  // Row 6 is Kfi 20, Kv 400 (the last axis varies fastest). The sweep does not classify by
  // expectations, so its points run without them (--no-expect): the file's are about 4 s.
  const auto h = ft::runForcelab("--headless --scenario '" + ft::assetDir() +
                                 "/scenarios/default.yaml' --out '" + dir.file("h") +
                                 "' --set duration=2.5 --set controller.gains.Kfi=20 --set "
                                 "'controller.gains.Kv[2]=400' --set seed=1 --no-expect");
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_EQ(text("h/log.csv"), text("s/logs/6.csv"));
  // ... and the cell API gives back that point's scenario.
  forcelab::app::ConfigError ce;
  auto sd = sw::openSweep(dir.file("s/results.csv"), ce);
  ASSERT_TRUE(sd) << ce.str();
  ASSERT_EQ(sd->map.columns, 2);
  ASSERT_EQ(sd->map.rows, 4);
  const sw::MapCell& cell = sd->map.at(1, 2);  // Kfi 20 (column 1), Kv 400 (row 2)
  ASSERT_EQ(cell.rows.size(), 1u);
  EXPECT_EQ(cell.worst, 6u);
  forcelab::app::ScenarioError se;
  auto sc = sw::scenarioOfCell(*sd, 1, 2, ft::assetDir(), se);
  ASSERT_TRUE(sc) << se.str();
  EXPECT_EQ(sc->duration, 2.5);
  EXPECT_EQ(sc->controller.gains.at("Kfi")[0], 20);
  EXPECT_EQ(sc->controller.gains.at("Kv")[2], 400);
  EXPECT_EQ(sc->seed, 1u);
  EXPECT_FALSE(sw::scenarioOfCell(*sd, 2, 0, ft::assetDir(), se));
  EXPECT_NE(se.str().find("without a run"), std::string::npos) << se.str();
}

#ifdef FORCELAB_HAVE_UI
TEST_F(SweepFixture, MapPixels) {
  ASSERT_EQ(sweep("m", "--jobs 2").status, 0);
  const ft::Image img = ft::readPng(dir.file("m/map.png"));
  ASSERT_EQ(img.w, 1280);
  ASSERT_EQ(img.h, 860);
  // The class colours of app/front/figures.cpp, each present as a full-colour legend swatch and,
  // shaded, in the cells: settled (60, 180, 90), oscillating (240, 160, 40), contact_lost
  // (80, 120, 235), safety_stop (220, 50, 50), invalid (130, 130, 130). A cell's colour is its
  // class colour times a brightness in [0.3, 1]: its hue (the channels' ratios) is the class's.
  const std::array<std::array<int, 3>, 5> classes = {
      {{60, 180, 90}, {240, 160, 40}, {80, 120, 235}, {220, 50, 50}, {130, 130, 130}}};
  auto hueCount = [&](const std::array<int, 3>& c, int x0, int x1) {
    int n = 0;
    for (int y = 40; y < img.h - 60; y += 2)
      for (int x = x0; x < x1; x += 2) {
        const auto p = img.at(x, y);
        const double k = static_cast<double>(p[0] + p[1] + p[2]) / (c[0] + c[1] + c[2]);
        if (k < 0.25 || k > 1.02) continue;  // background, text and the white line
        bool same = true;
        for (int i = 0; i < 3; ++i) same = same && std::abs(p[i] - k * c[i]) < 6;
        n += same;
      }
    return n;
  };
  // Cells occupy the left three quarters; the legend and the colour bar the right.
  for (std::size_t i = 0; i < classes.size(); ++i) {
    EXPECT_GT(hueCount(classes[i], 100, img.w * 3 / 4), 1000) << "class " << i << " cells";
    EXPECT_GT(ft::countNear(img, classes[i], 2, img.w * 3 / 4, 0, img.w, 200), 20)
        << "class " << i << " legend";
  }
  // The boundary line Kv = 10 Kfi crosses the cells in white.
  EXPECT_GT(ft::countNear(img, {255, 255, 255}, 10, 100, 40, img.w * 3 / 4, img.h - 60), 200);
  // The colour bar: a grey ramp, light at the bottom (0) and dark at the top (the largest error).
  int light = 0, dark = 0;
  for (int y = 150; y < img.h - 60; ++y)
    for (int x = img.w * 3 / 4; x < img.w; ++x) {
      const auto p = img.at(x, y);
      if (p[0] == p[1] && p[1] == p[2] && p[0] > 200) ++light;
      if (p[0] == p[1] && p[1] == p[2] && p[0] > 60 && p[0] < 90) ++dark;
    }
  EXPECT_GT(light, 30);
  EXPECT_GT(dark, 30);
}
#endif

TEST_F(SweepFixture, SpecErrorsExit2WithOneLineAndWriteNothing) {
  struct Case {
    std::string spec, what;
  };
  const std::vector<Case> cases = {
      {"scenario: nowhere.yaml\naxes:\n  duration: [1]\n  seed2: [1]\nmap: {x: duration, y: "
       "seed2}\n",
       "key 'scenario'"},
      {"scenario: default.yaml\naxes:\n  surface.stiffnes: [1e4, 2e4]\n  duration: [1]\n"
       "map: {x: surface.stiffnes, y: duration}\n",
       "key 'axes.surface.stiffnes': found no value the scenario accepts"},
      {"scenario: default.yaml\naxes:\n  duration: {from: 1, to: 2}\n  seed: [1]\nmap: {x: a}\n",
       "found a map without 'steps'"},
      {"scenario: default.yaml\naxes:\n  duration: [1, 2]\n  surface.stiffness: [1e4]\n"
       "map: {x: duration, y: nothing}\n",
       "key 'map.y': found nothing; allowed one of the axes' keys"},
      {"scenario: default.yaml\naxes:\n  duration: [1, 2]\n  surface.stiffness: [1e4]\n"
       "map: {x: duration, y: surface.stiffness, color: speed}\n",
       "key 'map.color': found speed; allowed a metric"},
      {"scenario: default.yaml\nseeds: 0\naxes:\n  duration: [1]\nmap: {x: duration, y: d}\n",
       "key 'seeds': found 0"},
      {"scenario: default.yaml\naxes:\n  duration: {from: -1, to: 2, steps: 3, scale: log}\n"
       "map: {x: duration, y: duration}\n",
       "from > 0 and to > 0 on a log scale"},
      {"scenario: default.yaml\nextra: 1\n", "key 'extra': found an unknown key"},
      // Issue 21: the bad value of `surface` fails only when the next axis's override is applied
      // onto it, and was blamed on that next axis.
      {"scenario: default.yaml\naxes:\n  surface: [abc]\n  surface.damping: [20, 30]\n"
       "map: {x: surface, y: surface.damping}\n",
       "key 'axes.surface': found no value the scenario accepts"},
  };
  for (const auto& c : cases) {
    ft::writeText(spec, c.spec);
    const auto r = ft::runForcelab("sweep '" + spec + "' --out '" + dir.file("o") + "'");
    EXPECT_EQ(r.status, 2) << c.spec;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("o"))) << c.spec;
  }
  // Flags.
  ft::writeText(spec, kSpec);
  for (const std::string flags : {"--shard 3/3", "--shard x", "--jobs 0", "--bogus"}) {
    const auto r = ft::runForcelab("sweep '" + spec + "' --out '" + dir.file("o") + "' " + flags);
    EXPECT_EQ(r.status, 2) << flags;
  }
  const auto p = ft::runForcelab("sweep '" + spec + "' --points");
  EXPECT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(p.out, "8\n");
  EXPECT_FALSE(fs::exists(dir.file("o")));
  // An axis valid only with another axis's value (Kfp is a gain of proportional control, not of
  // the base scenario's integral control) is checked with the other axes at their first values.
  ft::writeText(spec,
                "scenario: default.yaml\naxes:\n  controller.type: [proportional]\n"
                "  controller.gains.Kfp: [0.5, 1]\nmap: {x: controller.type, y: "
                "controller.gains.Kfp}\n");
  const auto q = ft::runForcelab("sweep '" + spec + "' --points");
  EXPECT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(q.out, "2\n");
}

/// shard.json's text with `from` replaced by `to` (once).
std::string edited(const std::string& text, const std::string& from, const std::string& to) {
  std::string s = text;
  const auto k = s.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  if (k != std::string::npos) s.replace(k, from.size(), to);
  return s;
}

// Issue 21: a shard file is input. "shards": 0 divided by zero (SIGFPE); sweep_json of the wrong
// type threw "internal error". Each key is validated as a scenario's: FILE: key 'K': found X;
// allowed Y, exit 2, nothing written. A bad row of shard.csv is blamed on shard.csv and its line,
// not on the results.csv that was never written.
TEST_F(SweepFixture, BadShardFilesAreRefusedLikeAScenario) {
  for (int k = 0; k < 2; ++k) {
    const auto s =
        sweep("shards/" + std::to_string(k), "--jobs 1 --shard " + std::to_string(k) + "/2", "0.6");
    ASSERT_EQ(s.status, 0) << s.err;
  }
  const std::string good = text("shards/1/shard.json");
  const std::string json = dir.file("shards/1/shard.json");
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {edited(good, "\"shards\": 2", "\"shards\": 0"),
       json + ": key 'shards': found 0; allowed an integer in [1, 10000000]"},
      {edited(good, "\"shards\": 2", "\"shards\": \"two\""),
       json + ": key 'shards': found the text 'two'; allowed an integer"},
      {edited(good, "\"shard\": 1", "\"shard\": 2"),
       json + ": key 'shard': found 2; allowed an integer in [0, 1] (shards - 1)"},
      {edited(good, "\"shard\": 1", "\"shard\": -1"), json + ": key 'shard': found -1"},
      {edited(good, "\"sweep_json\": \"", "\"sweep_json\": 5, \"x\": \""),
       json + ": key 'x': found an unknown key"},
      {"{\"shard\": 1, \"shards\": 2, \"sweep_json\": [1]}",
       json + ": key 'sweep_json': found a list; allowed the text of the whole sweep's sweep.json"},
      {"{\"shard\": 1, \"shards\": 2, \"sweep_json\": \"{\\\"spec\\\": 1}\"}",
       json + ": key 'sweep_json.spec': found 1; allowed a text"},
      {"{\"shard\": 1, \"shards\": 2}", json + ": key 'sweep_json': found no such key"},
      {"[1, 2]", json + ": found a list; allowed an object of shard, shards and sweep_json"},
      {"not json", json + ": found text that is not JSON"},
  };
  for (const auto& c : cases) {
    ft::writeText(json, c.text);
    const auto r = ft::runForcelab("sweep --merge '" + dir.file("shards/0") + "' '" +
                                   dir.file("shards/1") + "' --out '" + dir.file("merged") + "'");
    EXPECT_EQ(r.status, 2) << c.text << "\n" << r.err;
    EXPECT_EQ(r.signal, 0) << c.text;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.text << "\n" << r.err;
  }
  ft::writeText(json, good);
  // A row whose class is not one of the five, in shard 1's second line.
  const std::string csv = dir.file("shards/1/shard.csv");
  const std::string rows = text("shards/1/shard.csv");
  const auto second = rows.find('\n') + 1;
  std::string bad = rows;
  for (const char* cls :
       {",settled,", ",oscillating,", ",contact_lost,", ",safety_stop,", ",invalid,"}) {
    const auto k = bad.find(cls, second);
    if (k != std::string::npos && k < bad.find('\n', second)) {
      bad.replace(k, std::strlen(cls), ",bogus,");
      break;
    }
  }
  ft::writeText(csv, bad);
  const auto r = ft::runForcelab("sweep --merge '" + dir.file("shards/0") + "' '" +
                                 dir.file("shards/1") + "' --out '" + dir.file("merged") + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(csv + ":2: found class 'bogus'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("results.csv"), std::string::npos) << r.err;
  ft::writeText(csv, rows);
  EXPECT_FALSE(fs::exists(dir.file("merged")));
  const auto ok = ft::runForcelab("sweep --merge '" + dir.file("shards/0") + "' '" +
                                  dir.file("shards/1") + "' --out '" + dir.file("merged") + "'");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// Issue 21: a sweep whose DIR/results.csv was a folder ran every point, then exited 1. The
// outputs' names are checked with --out, before the first point (no progress line).
TEST_F(SweepFixture, AnOutputThatIsAFolderIsFoundBeforeThePoints) {
  for (const std::string f : {"results.csv", "sweep.json", "map.png"}) {
    fs::create_directories(dir.file("o-" + f + "/" + f));
    const auto r =
        ft::runForcelab("sweep '" + spec + "' --out '" + dir.file("o-" + f) + "' --jobs 1");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("found a folder at " + dir.file("o-" + f + "/" + f)), std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("points"), std::string::npos) << r.err;
  }
  fs::create_directories(dir.file("o-shard/shard.csv"));
  const auto r = ft::runForcelab("sweep '" + spec + "' --out '" + dir.file("o-shard") +
                                 "' --jobs 1 --shard 0/2");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("shard.csv; allowed a file"), std::string::npos) << r.err;
}

// Issue 21: SIGINT with --keep-logs said "no results written" and left DIR/logs/*.csv. It says
// what it kept: the logs of the points that finished, and how many.
TEST_F(SweepFixture, KeepLogsInterruptedSaysWhichLogsItKept) {
  const auto r = ft::runShell(
      ft::shellQuote(ft::forcelabBin()) + " sweep '" + spec + "' --out '" + dir.file("o") +
      "' --set duration=2 --jobs 1 --keep-logs 2>" + ft::shellQuote(dir.file("err")) + " & p=$!\n" +
      "i=0; until [ -n \"$(ls '" + dir.file("o/logs") +
      "' 2>/dev/null)\" ]; do sleep 0.02; i=$((i+1)); [ $i -gt 3000 ] && break; done\n" +
      "kill -INT $p; wait $p; echo $?");
  EXPECT_EQ(r.out, "1\n");
  const std::string err = text("err");
  std::size_t logs = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.file("o/logs"))) ++logs;
  ASSERT_GT(logs, 0u);
  EXPECT_NE(
      err.find("interrupted by SIGINT: no results written (the logs of the " +
               std::to_string(logs) + " points that finished are in " + dir.file("o/logs") + ")"),
      std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir.file("o/results.csv")));
}

// Issue 21: a sweep aborted ("terminate called without an active exception") when a worker
// thread could not be created (ulimit -u, a container's or Slurm's pid limit). It runs on the
// threads that started and says so, or fails with one line when none could. Root is exempt from
// the limit, so as root the sweep runs as user 65534 (setpriv), on copies of its inputs in a
// folder that user can read.
TEST_F(SweepFixture, WorkerThreadsThatCannotStartAreSaidNotFatal) {
  if (::geteuid() != 0) GTEST_SKIP() << "the limit needs another user than the test's (root)";
  if (ft::runShell("command -v setpriv && command -v prlimit").status != 0)
    GTEST_SKIP() << "no setpriv or prlimit (util-linux)";
  fs::permissions(dir.path, fs::perms(0755));
  fs::create_directories(dir.file("assets/arms"));
  fs::copy_file(ft::assetDir() + "/arms/ddarm2.urdf", dir.file("assets/arms/ddarm2.urdf"));
  fs::copy_file(ft::assetDir() + "/scenarios/default.yaml", dir.file("default.yaml"));
  fs::create_directories(dir.file("bin"));
  fs::copy_file(ft::forcelabBin(), dir.file("bin/forcelab"));
  for (const auto& e : fs::recursive_directory_iterator(dir.path))
    fs::permissions(e.path(), fs::perms(0755));
  auto run = [&](int nproc, const std::string& out) {
    fs::create_directories(dir.file(out));  // a folder user 65534 may write in
    fs::permissions(dir.file(out), fs::perms(0777));
    // LeakSanitizer needs a thread of its own at exit, which the limit refuses: off in this run.
    return ft::runShell("ASAN_OPTIONS=detect_leaks=0 prlimit --nproc=" + std::to_string(nproc) +
                        " setpriv --reuid=65534 --regid=65534 --clear-groups " +
                        ft::shellQuote(dir.file("bin/forcelab")) + " sweep '" + spec +
                        "' --set duration=0.6 --jobs 4 --out " + ft::shellQuote(dir.file(out)));
  };
  // Two tasks: the program and one worker.
  const auto some = run(2, "some");
  EXPECT_EQ(some.status, 0) << some.err;
  EXPECT_NE(some.err.find("forcelab sweep: note: started 1 of 4 worker threads"), std::string::npos)
      << some.err;
  EXPECT_TRUE(fs::exists(dir.file("some/results.csv")));
  // One task: the program alone.
  const auto none = run(1, "none");
  EXPECT_EQ(none.status, 1) << none.err;
  EXPECT_EQ(std::count(none.err.begin(), none.err.end(), '\n'), 1) << none.err;
  EXPECT_NE(none.err.find("cannot start a worker thread"), std::string::npos) << none.err;
  EXPECT_EQ(none.err.find("terminate"), std::string::npos) << none.err;
}

// Issue 21 items 6 and 12: merging a 1e6-point sweep did not finish (a search per row) and
// ignored SIGTERM. Two shards of 5e5 points each, written here as a sweep writes them: the merge
// and its map take seconds, and SIGTERM 0.3 s into them ends the program within a second (one
// line, exit 1, nothing written), whether it lands in the merge or in the drawing.
TEST(SweepMerge, SigtermEndsAMillionPointMergeWithinASecond) {
  ft::TempDir dir("forcelab-merge-big");
  forcelab::app::ConfigError ce;
  const auto spec = sw::parseSpecText(
      "scenario: default.yaml\nseeds: 1\naxes:\n"
      "  controller.gains.Kfi: {from: 1, to: 40, steps: 1000}\n"
      "  controller.gains.Kv[2]: {from: 10, to: 1000, steps: 1000, scale: log}\n"
      "map:\n  x: controller.gains.Kfi\n  y: controller.gains.Kv[2]\n  color: steady_error\n",
      dir.file("big.yaml"), ft::assetDir(), ce);
  ASSERT_TRUE(spec) << ce.str();
  ASSERT_EQ(spec->points(), 1'000'000u);
  forcelab::app::analysis::RunMetrics m;
  m.axes.emplace_back();
  m.axes.back().axis = 2;
  m.axes.back().peak_force = 10;
  const std::string header = sw::resultsHeader(*spec, {2});
  std::string dirs;
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string d = dir.file("shard" + std::to_string(k));
    fs::create_directories(d);
    std::string csv = "index," + header;
    for (std::size_t i = k; i < spec->points(); i += 2) {
      m.axes.back().steady_error = static_cast<double>(i % 7) * 0.01;
      csv += std::to_string(i) + ',' +
             sw::resultsRow(*spec, i, {2}, &m, forcelab::app::analysis::Outcome::kSettled, "");
    }
    ft::writeText(d + "/shard.csv", csv);
    ft::writeText(d + "/shard.json", sw::shardJson(k, 2, sw::sweepJson(*spec)));
    dirs += ' ';
    dirs += ft::shellQuote(d);
  }
  const auto r = ft::runShell(
      "exec " + ft::shellQuote(ft::forcelabBin()) + " sweep --merge" + dirs + " --out " +
      ft::shellQuote(dir.file("merged")) + " 2>" + ft::shellQuote(dir.file("err")) +
      " & p=$!\nsleep 0.3; t0=$(date +%s%N); kill -TERM $p; wait $p; st=$?; t1=$(date +%s%N)\n"
      "echo \"$st $(( (t1 - t0) / 1000000 ))\"");
  std::istringstream in(r.out);
  int status = -1;
  long ms = -1;
  in >> status >> ms;
  const std::string err = ft::readText(dir.file("err"));
  EXPECT_EQ(status, 1) << err;
  EXPECT_LT(ms, 1000) << err;
  EXPECT_NE(err.find("interrupted by SIGTERM while"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir.file("merged")));
}

TEST(SweepSpec, GeneratedValuesAndPointOrder) {
  forcelab::app::ConfigError err;
  auto s = sw::parseSpecText(
      "scenario: default.yaml\nseeds: [3, 7]\naxes:\n"
      "  a.b: {from: 1, to: 40, steps: 4}\n"
      "  c[2]: {from: 10, to: 1000, steps: 3, scale: log}\n"
      "map: {x: a.b, y: \"c[2]\"}\n",
      "/tmp/spec.yaml", ft::assetDir(), err, /*resolve_scenario=*/false);
  ASSERT_TRUE(s) << err.str();
  EXPECT_EQ(s->axes[0].values, (std::vector<std::string>{"1", "14", "27", "40"}));
  EXPECT_EQ(s->axes[1].values, (std::vector<std::string>{"10", "100", "1000"}));
  EXPECT_EQ(s->points(), 24u);
  EXPECT_EQ(s->map.color, "steady_error");
  // Point 5: a.b index 0, c[2] index 2, seed index 1 (seeds fastest, then the last axis).
  const auto o = s->overrides(5);
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0].raw, "a.b=1");
  EXPECT_EQ(o[1].raw, "c[2]=1000");
  EXPECT_EQ(o[2].raw, "seed=7");
}

}  // namespace

namespace {

// The runner in this process (also under ThreadSanitizer, scripts/test.sh): two workers give the
// rows one worker gives, each point's row is that point's alone.
TEST(SweepRunner, TwoWorkersGiveTheRowsOfOne) {
  forcelab::app::ConfigError ce;
  auto spec = sw::parseSpecText(
      "scenario: default.yaml\nseeds: 2\naxes:\n  duration: [0.4]\n"
      "  surface.stiffness: [5.0e3, 2.0e4]\nmap: {x: duration, y: surface.stiffness}\n",
      ft::assetDir() + "/sweeps/t.yaml", ft::assetDir(), ce);
  ASSERT_TRUE(spec) << ce.str();
  auto text = forcelab::app::readConfigFile(spec->scenario_path, 1 << 16, "scenario", ce);
  ASSERT_TRUE(text) << ce.str();
  const sw::Runner runner(*spec, *text, ft::assetDir(), {2});
  std::vector<sw::PointResult> one, two;
  std::string err;
  sw::RunOptions opt;
  opt.jobs = 1;
  ASSERT_TRUE(runner.runAll(opt, one, err)) << err;
  opt.jobs = 2;
  int reports = 0;
  opt.progress = [&](const sw::Progress& p) {
    ++reports;
    EXPECT_LE(p.done, p.total);
    EXPECT_EQ(p.total, 4u);
  };
  ASSERT_TRUE(runner.runAll(opt, two, err)) << err;
  EXPECT_GE(reports, 1);
  ASSERT_EQ(one.size(), 4u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].index, i);
    EXPECT_EQ(one[i].row, two[i].row);
    EXPECT_EQ(one[i].row, runner.run(i).row);
  }
  // Seeds differ (the sensor noise), so do their rows.
  EXPECT_NE(one[0].row, one[1].row);
}

}  // namespace

namespace {

// The integral map's analytic line Kv = m_eff Kfi: its slope is the arm's effective mass along
// task z at press_near.yaml's pose, 1 / (J M^-1 J^T)_zz from the URDF model (the other task
// directions free). The spec writes it to 3 digits: within 0.05 kg (half a unit of its last digit).
// Also prints the weight at the tool, J^-T g along z, that the proportional map's formula uses.
TEST(SweepShipped, IntegralLineIsTheArmsEffectiveMass) {
  forcelab::app::ConfigError ce;
  auto spec = sw::parseSpec(ft::assetDir() + "/sweeps/integral_kfi_kv.yaml", ft::assetDir(), ce);
  ASSERT_TRUE(spec) << ce.str();
  ASSERT_TRUE(spec->map.line);
  forcelab::app::ScenarioError se;
  auto sc = forcelab::app::parseScenario(spec->scenario_path, ft::assetDir(), se);
  ASSERT_TRUE(sc) << se.str();
  namespace ctl = forcelab::control;
  const ctl::ArmModel m = ctl::buildModel(*sc->arm.desc);
  ctl::ArmData d = ctl::makeData(m);
  ctl::fkj(m, d, sc->arm.q0);
  ctl::massMatrix(m, d);
  ctl::gravity(m, d);
  const int n = sc->arm.joints();
  const Eigen::MatrixXd J = d.J.leftCols(n);
  const Eigen::MatrixXd M = d.M.topLeftCorner(n, n);
  const Eigen::MatrixXd A = J * M.inverse() * J.transpose();
  const double m_eff = 1.0 / A(2, 2);
  EXPECT_NEAR(spec->map.line->slope, m_eff, 0.05);
  const Eigen::VectorXd w = J.transpose().fullPivLu().solve(d.g.head(n));
  std::printf(
      "m_eff = 1 / (J M^-1 J^T)_zz = %.3f kg, Lambda_zz = %.3f kg, J^-T g along z = %.2f N\n",
      m_eff, A.inverse()(2, 2), w(2));
}

}  // namespace

namespace {

// Every shipped sweep passes the checks made before anything runs (the spec, its scenario, every
// axis has a value the scenario accepts) and has the points its README section states.
TEST(SweepShipped, EveryShippedSpecIsValid) {
  const std::vector<std::pair<std::string, std::string>> specs = {
      {"integral_kfi_kv", "800\n"},
      {"impact_kfp_stiffness", "180\n"},
      {"proportional_kfp_torque_scale", "72\n"}};
  for (const auto& [name, points] : specs) {
    const auto r =
        ft::runForcelab("sweep '" + ft::assetDir() + "/sweeps/" + name + ".yaml' --points");
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_EQ(r.out, points) << name;
  }
}

}  // namespace
