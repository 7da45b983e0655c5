// The real desktop app in a real X window (Xvfb in CI), driven by SDL's virtual gamepad through
// the app's own input path: the right trigger pushes the tool into the table (velocity in free
// space, force once in contact), the right shoulder button switches strategy through the app's
// request path, and a quit event (what the window's close button sends) ends it. The log it
// writes on close shows the switch and the contact, and the app exits 0.
#include <gtest/gtest.h>
#include <signal.h>
#include <stb_image.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

namespace {

/// A log's text as its lines (without the line breaks).
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::size_t a = 0;
  for (std::size_t b; (b = text.find('\n', a)) != std::string::npos; a = b + 1)
    v.push_back(text.substr(a, b - a));
  return v;
}

}  // namespace

TEST(AppWindow, GamepadDrivesIntoContactSwitchesStrategyAndClosesCleanly) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  // Trigger at 0.5 from 0.3 s: deflection (0.5 - 0.05) / 0.95 = 0.47 after the trigger dead zone,
  // 0.095 m/s towards the table 5 cm below, so contact about 0.5 s later; then 9.5 N of force.
  ft::writeText(d.file("pad.txt"),
                "0.3 axis righttrigger 0.5\n2.5 press rightshoulder\n4.0 quit\n");
  ft::writeText(d.file("s.yaml"), ft::scenarioText("duration: 8\ncontroller: {type: integral}\n"));
  auto r = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --virtual-gamepad '" +
                           d.file("pad.txt") + "' --out '" + d.file("out") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto log = ft::readLog(d.file("out/log.csv"));
  ASSERT_GT(log.rows, 300u);  // about 4 s of a 300 Hz run (real time), at least 1 s of it
  // The default mapping's strategy list starts [integral, impact, ...]: one press -> impact.
  EXPECT_EQ(log.controller.front(), "integral");
  EXPECT_EQ(log.controller.back(), "impact");
  // The switch happened once, after the press at 2.5 s wall time (the run starts a little later
  // than the app, so only the order is checked against the log's own clock).
  size_t switches = 0;
  for (size_t i = 1; i < log.rows; ++i) switches += log.controller[i] != log.controller[i - 1];
  EXPECT_EQ(switches, 1u);
  // Contact was made and held, and the force axis was force controlled, pressing with the
  // trigger's force command (deflection x 20 N) on the simulator's own contact signal.
  const auto& contact = log["contact"];
  EXPECT_GT(std::count(contact.begin(), contact.end(), 1.0), 100);
  EXPECT_EQ(log["SHybrid[2]"].back(), 1.0);
  EXPECT_NEAR(log["RefForc[2]"].back(), 20.0 * 0.45 / 0.95, 0.5);
  const auto s = ft::readSummary(d.file("out/summary.json"));
  ASSERT_FALSE(s.is_discarded());
  EXPECT_TRUE(s["safety_stop"].is_null());
}

// Issue 8's session: open-ended (the scenario's duration is 4 s, the session runs 20 s of wall
// time), driven by the virtual gamepad through the app's input path, a strategy switch by button
// at 10 s, a gain change by a scripted click at 12 s, Export CSV while the arm runs at 15 s, quit
// at 20 s. The exported and the on-close logs span the session, the switch and the gain change
// are in the log at their times, contact is held to the end, and the live Figure 3's mean, p99
// and max differ where cycle times vary.
TEST(AppWindow, AnOpenEndedSessionSwitchesTunesExportsAndKeepsPressing) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  ft::writeText(d.file("pad.txt"),
                "0.3 axis righttrigger 0.5\n"
                "10 press rightshoulder\n"
                "12 click gain+:Kfi\n"
                "15 click button:export CSV\n"
                "17 widgets " +
                    d.file("w.txt") +
                    "\n"
                    "20 quit\n");
  ft::writeText(d.file("s.yaml"), ft::scenarioText("duration: 4\ncontroller: {type: integral}\n"));
  // The export's default name, export.csv, goes to the --out folder (issue 18: it went to the
  // working folder, inside the checkout when started there), and the status line says where, in
  // full.
  auto r = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --virtual-gamepad '" +
                               d.file("pad.txt") + "' --out '" + d.file("out") + "'",
                           "cd '" + d.path.string() + "' &&");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("export.csv")));
  EXPECT_FALSE(std::filesystem::exists(d.file("log.csv")));
  const std::string shown = ft::readText(d.file("w.txt"));
  EXPECT_NE(shown.find("\nmessage exported "), std::string::npos) << shown;
  EXPECT_NE(shown.find(" rows to " + d.path.string() + "/out/export.csv"), std::string::npos)
      << shown;
  const auto log = ft::readLog(d.file("out/log.csv"));
  const auto exported = ft::readLog(d.file("out/export.csv"));
  ASSERT_GT(log.rows, 100u);
  ASSERT_GT(exported.rows, 100u);
  // The session ran 20 s of wall time (the virtual pad's clock starts with the first frame): far
  // past the scenario's 4 s, at 300 Hz.
  const double span = log["t"].back() - log["t"].front();
  EXPECT_GT(span, 19.0) << "the session ended early";
  // The export came at 15 s while the arm ran: it holds the session up to then, and its rows are
  // the same rows the on-close log has (the export read a consistent ring).
  const double exp_span = exported["t"].back() - exported["t"].front();
  EXPECT_GT(exp_span, 14.0);
  EXPECT_LT(exp_span, span - 3.0);
  for (size_t i = 0; i < exported.rows; i += 97) {
    ASSERT_EQ(exported["t"][i], log["t"][i]) << i;
    ASSERT_EQ(exported["TrueForc[2]"][i], log["TrueForc[2]"][i]) << i;
  }
  // The switch (button at 10 s wall) and the gain change (click at 12 s) are in the log, 2 s of
  // session time apart (to the UI's frame pacing and the virtual pad's press hold, 0.3 s).
  double t_switch = -1, t_gain = -1;
  for (size_t i = 0; i < log.rows; ++i) {
    if (log.event[i] == "switch:impact" && t_switch < 0) t_switch = log["t"][i];
    if (log.event[i] == "gains:Kfi" && t_gain < 0) t_gain = log["t"][i];
  }
  ASSERT_GT(t_switch, 0) << "no switch in the log";
  ASSERT_GT(t_gain, 0) << "no gain change in the log";
  EXPECT_NEAR(t_gain - t_switch, 2.0, 0.5);
  EXPECT_NEAR(log["t"].back() - t_switch, 10.0, 0.5);
  EXPECT_EQ(log.controller.back(), "impact");
  // Contact held to the end: the last 5 s of the session all in contact, force controlled.
  for (size_t i = 0; i < log.rows; ++i) {
    if (log["t"][i] < log["t"].back() - 5.0) continue;
    ASSERT_EQ(log["contact"][i], 1.0) << log["t"][i];
    ASSERT_EQ(log["SHybrid[2]"][i], 1.0) << log["t"][i];
  }
  // The live Figure 3 (summary.json's "session" holds the Timing panel's last window): mean,
  // p99 and max are three different numbers where the cycle time varies, as a VM's does.
  const auto s = ft::readSummary(d.file("out/summary.json"));
  ASSERT_FALSE(s.is_discarded());
  EXPECT_TRUE(s["safety_stop"].is_null());
  const auto& cyc = s["session"]["routines"]["whole cycle (xfg())"];
  ASSERT_TRUE(cyc.is_object()) << s["session"].dump();
  const double mean = cyc["mean_us"], p99 = cyc["p99_us"], mx = cyc["max_us"];
  EXPECT_LT(mean, p99);
  EXPECT_LT(p99, mx);
  const auto& phys = s["session"]["routines"]["simulator steps"];
  EXPECT_LT(phys["mean_us"].get<double>(), phys["max_us"].get<double>());
  EXPECT_GT(s["session"]["ui_fps"].get<double>(), 1.0);
}

TEST(AppScreenshot, HeadlessRunRendersItsLastFrameThroughOsmesa) {
  // No display needed: OSMesa renders the same 3-D view and panels offscreen.
  ft::TempDir d;
  ft::writeText(
      d.file("s.yaml"),
      ft::scenarioText("duration: 1.0\ninput:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n"));
  auto r = ft::runForcelab("--headless --scenario '" + d.file("s.yaml") + "' --out '" +
                               d.file("out") + "' --screenshot '" + d.file("shot.png") + "'",
                           "env -u DISPLAY");
  ASSERT_EQ(r.status, 0) << r.err;
  int w = 0, h = 0, c = 0;
  unsigned char* px = stbi_load(d.file("shot.png").c_str(), &w, &h, &c, 4);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 800);
  // Not blank: many distinct colours (arm links, table, plots, text), not a cleared buffer.
  std::vector<unsigned> seen;
  for (int i = 0; i < w * h; i += 97) {
    const unsigned v = (px[4 * i] << 16) | (px[4 * i + 1] << 8) | px[4 * i + 2];
    if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
    if (seen.size() > 200) break;
  }
  stbi_image_free(px);
  EXPECT_GT(seen.size(), 50u);
}

namespace {

/// An Xvfb of its own with one screen of w x h, for as long as the object lives.
struct OwnXvfb {
  int display = -1;
  pid_t pid = -1;
  OwnXvfb(int w, int h) {
    for (int n = 140; n < 200 && display < 0; ++n) {
      const std::string lock = "/tmp/.X" + std::to_string(n) + "-lock";
      const std::string sock = "/tmp/.X11-unix/X" + std::to_string(n);
      if (std::filesystem::exists(lock) || std::filesystem::exists(sock)) continue;
      pid = fork();
      if (pid == 0) {
        const std::string d = ":" + std::to_string(n);
        const std::string screen = std::to_string(w) + "x" + std::to_string(h) + "x24";
        std::freopen("/dev/null", "w", stderr);
        execlp("Xvfb", "Xvfb", d.c_str(), "-screen", "0", screen.c_str(), "-nolisten", "tcp",
               static_cast<char*>(nullptr));
        _exit(127);
      }
      for (int i = 0; i < 100 && !std::filesystem::exists(sock); ++i) usleep(50000);
      if (std::filesystem::exists(sock)) display = n;
    }
  }
  ~OwnXvfb() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  }
};

}  // namespace

// The first window fits the display: on a 1280x720 screen it takes the screen (it used to open at
// 1440x900 with the left panel's first 80 px and the plots' time axis off-screen); on 1920x1080
// it opens at its preferred 1440x900, centred. The window's last frame shows the plots' frame
// inside the image at both sizes.
TEST(AppWindow, TheFirstWindowFitsTheDisplay) {
  for (const auto& size : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
    OwnXvfb x(size.first, size.second);
    ASSERT_GE(x.display, 0) << "no Xvfb";
    ft::TempDir d;
    ft::writeText(d.file("pad.txt"), "2.5 quit\n");
    auto r = ft::runForcelab("--virtual-gamepad '" + d.file("pad.txt") + "' --out '" +
                                 d.file("out") + "' --screenshot '" + d.file("shot.png") + "'",
                             "DISPLAY=:" + std::to_string(x.display));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto s = ft::readSummary(d.file("out/summary.json"));
    ASSERT_FALSE(s.is_discarded());
    const int ww = s["session"]["window"][0], wh = s["session"]["window"][1];
    const int dw = s["session"]["display"][0], dh = s["session"]["display"][1];
    EXPECT_EQ(dw, size.first);
    EXPECT_EQ(dh, size.second);
    EXPECT_EQ(ww, std::min(1440, size.first));
    EXPECT_EQ(wh, std::min(900, size.second));
    int w = 0, h = 0, c = 0;
    unsigned char* px = stbi_load(d.file("shot.png").c_str(), &w, &h, &c, 4);
    ASSERT_NE(px, nullptr);
    EXPECT_EQ(w, ww);
    EXPECT_EQ(h, wh);
    // The plots' frame colour (IM_COL32(160, 164, 175)) appears in the bottom 15% of the
    // image: the plots and their time axis are on screen.
    long frame_px = 0;
    for (int y = h * 85 / 100; y < h; ++y)
      for (int x0 = 0; x0 < w; ++x0) {
        const unsigned char* p = px + 4 * (static_cast<long>(y) * w + x0);
        frame_px +=
            std::abs(p[0] - 160) < 16 && std::abs(p[1] - 164) < 16 && std::abs(p[2] - 175) < 16;
      }
    stbi_image_free(px);
    EXPECT_GT(frame_px, 300) << "at " << size.first << "x" << size.second;
  }
}

// Issue 9's proof that recording works: a session driven by the virtual gamepad through the real
// app (approach, press, a strategy switch by button, a gain change by a click, a sensor re-zero,
// a force step, unidirectional switching, lift-off), saved with --record-session when the window
// closes, replayed headless: the two log.csv files are the same bytes.
TEST(AppWindow, ARecordedSessionReplaysHeadlessByteForByte) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  ft::writeText(d.file("pad.txt"),
                "0.3 axis righttrigger 0.5\n4 press rightshoulder\n5 click gain+:Kfi\n"
                "6 press back\n7 axis righttrigger 0.8\n9 press y\n10 axis righttrigger 0\n"
                "10.5 axis lefttrigger 0.6\n12 quit\n");
  auto live = ft::runForcelab("--virtual-gamepad '" + d.file("pad.txt") + "' --record-session '" +
                              d.file("rec.yaml") + "' --out '" + d.file("live") + "'");
  ASSERT_EQ(live.status, 0) << live.err;
  const std::string rec = ft::readText(d.file("rec.yaml"));
  // Every kind of action the script took is in the recording.
  for (const char* k :
       {"controller: {type: impact", "gains: {", "zero_sensor: true", "bidirectional: false"})
    EXPECT_NE(rec.find(k), std::string::npos) << k;
  // The source scenario's checks go along into the recording (the replay gives the live session's
  // verdict); they were written for the scenario's scripted trigger, not this script's, so the
  // byte comparison drops them.
  EXPECT_NE(rec.find("expect:"), std::string::npos);
  auto replay = ft::runForcelab("--headless --no-expect --scenario '" + d.file("rec.yaml") +
                                "' --out '" + d.file("replay") + "'");
  ASSERT_EQ(replay.status, 0) << replay.err;
  const std::string a = ft::readText(d.file("live/log.csv"));
  const std::string b = ft::readText(d.file("replay/log.csv"));
  ASSERT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << "the replay's log.csv differs from the live session's";
  EXPECT_EQ(
      std::system(
          ("cmp -s '" + d.file("live/log.csv") + "' '" + d.file("replay/log.csv") + "'").c_str()),
      0);
}

// Issue 9's "replay with...": the desktop app, on the shipped recorded session, replays it with
// the strategy chosen in the Strategy panel (the combo, then the button, clicked through ImGui by
// the virtual gamepad). Nothing moved the arm before the click, so the replay is the file's own
// script: its log is the headless run of `--set controller.type=impedance`, row for row, as far
// as the window stayed open (the first row's event says the script started; the headless run
// plays it from the start without an event). A reference log loaded with --reference is shown
// meanwhile (a bad one is refused before the window opens).
TEST(AppWindow, ReplayWithAnotherStrategyIsTheHeadlessOverrideRun) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  const std::string session = ft::assetDir() + "/sessions/press_step_liftoff.yaml";
  auto base =
      ft::runForcelab("--headless --scenario '" + session + "' --out '" + d.file("base") + "'");
  ASSERT_EQ(base.status, 0) << base.err;
  auto over = ft::runForcelab("--headless --scenario '" + session +
                              "' --set controller.type=impedance --out '" + d.file("over") + "'");
  ASSERT_TRUE(over.status == 0 || over.status == 3) << over.err;
  ft::writeText(d.file("pad.txt"),
                "0.5 click combo:replay strategy\n1.0 click replay choice:impedance\n"
                "1.5 click button:replay\n6 quit\n");
  auto live = ft::runForcelab("--scenario '" + session + "' --reference '" +
                              d.file("base/log.csv") + "' --virtual-gamepad '" + d.file("pad.txt") +
                              "' --out '" + d.file("live") + "'");
  ASSERT_EQ(live.status, 0) << live.err;
  const auto a = lines(ft::readText(d.file("live/log.csv")));
  const auto b = lines(ft::readText(d.file("over/log.csv")));
  // About 4.5 s of replay at 300 Hz in real time; at least 2 s of it on a loaded machine.
  ASSERT_GT(a.size(), 600u);
  ASSERT_LE(a.size(), b.size());
  EXPECT_EQ(a[0], b[0]);
  ASSERT_GE(a[1].size(), 7u);
  EXPECT_EQ(a[1].substr(a[1].size() - 7), ",script") << "the replay starts with the script";
  EXPECT_EQ(a[1].substr(0, a[1].size() - 6), b[1]) << "the first row, its event aside";
  std::size_t same = 0;
  for (std::size_t i = 2; i < a.size(); ++i) same += a[i] == b[i] ? 1 : 0;
  EXPECT_EQ(same, a.size() - 2) << "the replay's rows differ from the --set run's";
  EXPECT_NE(a[2].find(",impedance,"), std::string::npos) << a[2];

  auto bad =
      ft::runForcelab("--scenario '" + session + "' --reference '" + d.file("nope.csv") + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("nope.csv"), std::string::npos) << bad.err;
}

// "replay with..." on a session driven live: the gamepad pushes the tool into the table and lets
// go, the log so far is exported (Export CSV, while the arm runs), then the session is replayed
// with the strategy it ran (the combo's default): the replay is the session's record played
// again, so its rows are the live session's, row for row, as far as the export reached (the first
// row's event aside: the replay starts with the script).
TEST(AppWindow, ReplayingALiveSessionRunsItsRecordAgain) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  ft::writeText(d.file("s.yaml"), ft::scenarioText("duration: 8\ncontroller: {type: integral}\n"));
  ft::writeText(d.file("pad.txt"),
                "0.3 axis righttrigger 0.5\n2.5 axis righttrigger 0\n3.0 click button:export CSV\n"
                "4.0 click button:replay\n8.5 quit\n");
  auto live = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --virtual-gamepad '" +
                                  d.file("pad.txt") + "' --out '" + d.file("replay") + "'",
                              "cd '" + d.path.string() + "' &&");
  ASSERT_EQ(live.status, 0) << live.err;
  const auto a = lines(ft::readText(d.file("replay/export.csv")));  // the live session, exported
  const auto b = lines(ft::readText(d.file("replay/log.csv")));     // its replay
  // The export at about 3 s wall time holds at least 2 s of the session (300 Hz, real time).
  ASSERT_GT(a.size(), 600u);
  ASSERT_GE(b.size(), a.size()) << "the replay ran at least as long as the export reached";
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(b[1].substr(0, b[1].size() - 6), a[1]) << "the first row, its event aside";
  std::size_t same = 0, contact = 0;
  for (std::size_t i = 2; i < a.size(); ++i) same += a[i] == b[i] ? 1 : 0;
  for (const auto& row : a) contact += row.find(",1,integral,") != std::string::npos ? 1 : 0;
  EXPECT_GT(contact, 0u) << "the trigger pressed the tool on the table";
  EXPECT_EQ(same, a.size() - 2) << "the replay's rows differ from the live session's";
}

// Issue 10: the desktop app opens a sweep's results.csv as a stability map, and a click on a cell
// loads that point into the live session and plays it. A 2 x 2 sweep (Kfi x stiffness) of a
// scripted press; the map's cell (1, 0) is Kfi 12 on 1e4 N/m. The session's log after the click is
// the headless run of that point's overrides, row for row (the first row's event aside: the point
// starts its script), as far as the session ran.
TEST(AppWindow, ClickingAStabilityMapCellLoadsThatPoint) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  ft::writeText(d.file("press.yaml"),
                ft::scenarioText("duration: 3\ncontroller: {type: integral}\n"
                                 "input:\n  - {t: 0, axes: [0, 0, 0.5, 0, 0, 0]}\n"));
  ft::writeText(d.file("spec.yaml"),
                "scenario: press.yaml\nseeds: 1\naxes:\n  controller.gains.Kfi: [3, 12]\n"
                "  surface.stiffness: [1.0e4, 3.0e4]\n"
                "map: {x: controller.gains.Kfi, y: surface.stiffness, color: steady_error}\n");
  auto sw =
      ft::runForcelab("sweep '" + d.file("spec.yaml") + "' --out '" + d.file("sw") + "' --jobs 2");
  ASSERT_EQ(sw.status, 0) << sw.err;
  ft::writeText(d.file("pad.txt"), "1.0 click cell:1,0\n5.5 quit\n");
  auto live =
      ft::runForcelab("--sweep-results '" + d.file("sw/results.csv") + "' --virtual-gamepad '" +
                      d.file("pad.txt") + "' --out '" + d.file("live") + "'");
  ASSERT_EQ(live.status, 0) << live.err;
  auto point = ft::runForcelab("--headless --scenario '" + d.file("press.yaml") +
                               "' --set controller.gains.Kfi=12 --set surface.stiffness=1.0e4 "
                               "--set seed=1 --out '" +
                               d.file("point") + "'");
  ASSERT_EQ(point.status, 0) << point.err;
  const auto a = lines(ft::readText(d.file("live/log.csv")));
  const auto b = lines(ft::readText(d.file("point/log.csv")));
  // The session runs on after the point's 3 s script (open-ended: the gamepad takes over), so the
  // point's rows are compared as far as both go: about 4.5 s of session at 300 Hz in real time
  // covers the whole point; 1.5 s at least on a loaded machine.
  const std::size_t n = std::min(a.size(), b.size());
  ASSERT_GT(n, 450u);
  EXPECT_EQ(a[0], b[0]);
  ASSERT_GE(a[1].size(), 7u);
  EXPECT_EQ(a[1].substr(a[1].size() - 7), ",script") << "the point starts with its script";
  EXPECT_EQ(a[1].substr(0, a[1].size() - 6), b[1]) << "the first row, its event aside";
  std::size_t same = 0;
  for (std::size_t i = 2; i < n; ++i) same += a[i] == b[i] ? 1 : 0;
  EXPECT_EQ(same, n - 2) << "the session's rows differ from the point's headless run";
  EXPECT_NE(a[2].find(",integral,"), std::string::npos) << a[2];

  auto bad = ft::runForcelab("--sweep-results '" + d.file("nope.csv") + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("nope.csv"), std::string::npos) << bad.err;
  auto headless = ft::runForcelab("--headless --sweep-results '" + d.file("sw/results.csv") +
                                  "' --out '" + d.file("h") + "'");
  EXPECT_EQ(headless.status, 2) << "--sweep-results goes with the desktop app";
}

namespace {

/// The events of a recorded session (rec.yaml) that change gains, as yaml-cpp reads them (the
/// writer's layout aside).
std::vector<YAML::Node> gainEvents(const std::string& path) {
  std::vector<YAML::Node> out;
  const YAML::Node root = YAML::LoadFile(path);
  for (const auto& e : root["events"])
    if (e["gains"]) out.push_back(e["gains"]);
  return out;
}

/// Lines of a widgets dump (the virtual pad's `widgets FILE`) that start with `kind`.
std::vector<std::string> dumpLines(const std::string& path, const std::string& kind) {
  std::vector<std::string> out;
  for (const auto& l : lines(ft::readText(path)))
    if (l.rfind(kind + " ", 0) == 0) out.push_back(l.substr(kind.size() + 1));
  return out;
}

/// The text a widget of the dump shows ("z 30"), or "" when it is not in the dump.
std::string widgetText(const std::string& path, const std::string& id) {
  for (const auto& l : dumpLines(path, "widget")) {
    if (l.rfind(id + " ", 0) != 0) continue;
    std::istringstream ss(l.substr(id.size()));
    double x0, y0, x1, y1;
    ss >> x0 >> y0 >> x1 >> y1;
    std::string rest;
    std::getline(ss, rest);
    return rest.empty() ? rest : rest.substr(1);
  }
  return {};
}

std::size_t eventsStartingWith(const ft::Log& log, const std::string& prefix) {
  std::size_t n = 0;
  for (const auto& e : log.event) n += e.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

}  // namespace

// Issue 18's per-axis gains through the real app: a scenario with Kv's z at 30 shows it as 30 (not
// x's 60 with "(first)"); a mouse drag on z's field changes z alone, and the drag is one gain
// change: one event in the log, one in the recorded session, one marker (a drag used to make one
// per frame: 17 in a recorded session). The recorded session still replays byte for byte.
TEST(AppWindow, DraggingOneAxisOfAGainIsOneChangeOfThatAxis) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  ft::writeText(d.file("s.yaml"),
                ft::scenarioText("duration: 4\ncontroller: {type: integral, gains: {Kv: [60, 60, "
                                 "30, 1, 1, 0.1]}}\n"));
  // The click on y's field scrolls the Gains panel on screen (a click without a move changes
  // nothing), the dumps read what the fields show before and after the drag.
  ft::writeText(d.file("pad.txt"),
                "0.3 axis righttrigger 0.5\n1.5 click gain:Kv[1]\n2.5 widgets before.txt\n"
                "3 drag gain:Kv[2] 60 0\n4.5 widgets after.txt\n6 quit\n");
  auto live = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --virtual-gamepad '" +
                                  d.file("pad.txt") + "' --record-session '" + d.file("rec.yaml") +
                                  "' --out '" + d.file("live") + "'",
                              "cd '" + d.path.string() + "' &&");
  ASSERT_EQ(live.status, 0) << live.err;
  EXPECT_EQ(widgetText(d.file("before.txt"), "gain:Kv[2]"), "z 30");
  EXPECT_EQ(widgetText(d.file("before.txt"), "gain:Kv[0]"), "x 60");
  const auto log = ft::readLog(d.file("live/log.csv"));
  EXPECT_EQ(eventsStartingWith(log, "gains:"), 1u);
  EXPECT_EQ(eventsStartingWith(log, "gains:Kv"), 1u);
  const auto ev = gainEvents(d.file("rec.yaml"));
  ASSERT_EQ(ev.size(), 1u) << ft::readText(d.file("rec.yaml"));
  const YAML::Node kv = ev[0]["Kv"];
  ASSERT_TRUE(kv.IsSequence());
  ASSERT_EQ(kv.size(), 6u);
  const std::vector<double> want = {60, 60, 30, 1, 1, 0.1};
  for (std::size_t a : {0u, 1u, 3u, 4u, 5u})
    EXPECT_EQ(kv[a].as<double>(), want[a]) << "axis " << a << " changed";
  // ImGui's drag: about 0.3 (0.5 % of the largest value) per pixel past a 3 px threshold.
  const double z = kv[2].as<double>();
  EXPECT_GT(z, 35.0);
  EXPECT_LT(z, 60.0);
  char shown[32];
  std::snprintf(shown, sizeof shown, "z %.4g", z);
  EXPECT_EQ(widgetText(d.file("after.txt"), "gain:Kv[2]"), shown);
  std::size_t gain_marks = 0;
  for (const auto& m : dumpLines(d.file("after.txt"), "marker"))
    gain_marks += m.find(" gains") != std::string::npos ? 1 : 0;
  EXPECT_EQ(gain_marks, 1u);
  auto replay = ft::runForcelab("--headless --scenario '" + d.file("rec.yaml") + "' --out '" +
                                d.file("replay") + "'");
  ASSERT_EQ(replay.status, 0) << replay.err;
  EXPECT_TRUE(ft::readText(d.file("live/log.csv")) == ft::readText(d.file("replay/log.csv")));
}

// Issue 18: selecting the strategy that runs, in the panel or with the gamepad's select button,
// is no switch: no event, no marker, no reset. Selecting another one is one switch.
TEST(AppWindow, SelectingTheRunningStrategyAgainIsNoSwitch) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  ft::writeText(d.file("s.yaml"), ft::scenarioText("duration: 4\ncontroller: {type: integral}\n"));
  // The default mapping: a selects integral (the running one), x selects impact.
  ft::writeText(d.file("pad.txt"),
                "0.3 axis righttrigger 0.5\n1 click strategy:integral\n1.5 press a\n"
                "2.5 widgets " +
                    d.file("same.txt") + "\n3 press x\n4 widgets " + d.file("other.txt") +
                    "\n5 quit\n");
  auto live = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --virtual-gamepad '" +
                              d.file("pad.txt") + "' --out '" + d.file("live") + "'");
  ASSERT_EQ(live.status, 0) << live.err;
  EXPECT_TRUE(dumpLines(d.file("same.txt"), "marker").empty()) << ft::readText(d.file("same.txt"));
  const auto marks = dumpLines(d.file("other.txt"), "marker");
  ASSERT_EQ(marks.size(), 1u);
  EXPECT_NE(marks[0].find("-> impact"), std::string::npos) << marks[0];
  const auto log = ft::readLog(d.file("live/log.csv"));
  EXPECT_EQ(eventsStartingWith(log, "switch:"), 1u);
  EXPECT_EQ(eventsStartingWith(log, "switch:impact"), 1u);
  EXPECT_EQ(log.controller.front(), "integral");
  EXPECT_EQ(log.controller.back(), "impact");
}

// Issue 18: no text is cut at 1280x800 and at 1024x700 (the Timing rows, the gain ranges, the
// mapping's table, the Compare lines were), in the real app on a screen of each size, with a
// reference run loaded and the mapping's table open; the plots take most of the height right of
// the column.
TEST(AppWindow, NoTextIsCutAt1280x800Or1024x700) {
  ft::TempDir d;
  auto ref = ft::runForcelab("--headless --scenario '" + ft::assetDir() +
                             "/scenarios/default.yaml' --out '" + d.file("ref") + "'");
  ASSERT_EQ(ref.status, 0) << ref.err;
  for (const auto& size : {std::pair{1280, 800}, std::pair{1024, 700}}) {
    OwnXvfb x(size.first, size.second);
    ASSERT_GE(x.display, 0) << "no Xvfb";
    ft::writeText(d.file("pad.txt"),
                  "0.5 click tree:buttons and keys\n4 widgets " + d.file("w.txt") + "\n5 quit\n");
    auto r = ft::runForcelab(
        "--virtual-gamepad '" + d.file("pad.txt") + "' --reference '" + d.file("ref/log.csv") +
            "' --out '" + d.file("out") + "'",
        "XDG_CONFIG_HOME='" + d.path.string() + "' DISPLAY=:" + std::to_string(x.display));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string at = std::to_string(size.first) + "x" + std::to_string(size.second);
    EXPECT_TRUE(dumpLines(d.file("w.txt"), "clipped").empty()) << at << "\n"
                                                               << ft::readText(d.file("w.txt"));
    EXPECT_EQ(widgetText(d.file("w.txt"), "tree:buttons and keys"), "open") << at;
    const auto s = ft::readSummary(d.file("out/summary.json"));
    ASSERT_FALSE(s.is_discarded());
    EXPECT_EQ(s["session"]["window"][0].get<int>(), size.first) << at;
    EXPECT_EQ(s["session"]["window"][1].get<int>(), size.second) << at;
    // The splitter above the plots: the plots below it take 60 % of the height.
    bool seen = false;
    for (const auto& l : dumpLines(d.file("w.txt"), "widget")) {
      if (l.rfind("splitter:plots ", 0) != 0) continue;
      std::istringstream ss(l.substr(15));
      double x0, y0, x1, y1;
      ss >> x0 >> y0 >> x1 >> y1;
      EXPECT_NEAR(size.second - y1, 0.6 * size.second, 1.0) << at;
      seen = true;
    }
    EXPECT_TRUE(seen) << at;
  }
}

// Issue 18: the layout is the user's and is kept between sessions. A drag of the splitter above
// the plots gives them more of the window; the next session opens with it
// ($XDG_CONFIG_HOME/forcelab/desktop.ini).
TEST(AppWindow, TheLayoutIsKeptBetweenSessions) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  const std::string env = "XDG_CONFIG_HOME='" + d.path.string() + "'";
  ft::writeText(d.file("pad1.txt"),
                "1 drag splitter:plots 0 -120\n2 widgets " + d.file("w1.txt") + "\n3 quit\n");
  auto r1 = ft::runForcelab("--virtual-gamepad '" + d.file("pad1.txt") + "'", env);
  ASSERT_EQ(r1.status, 0) << r1.err;
  const auto l1 = dumpLines(d.file("w1.txt"), "layout");
  ASSERT_EQ(l1.size(), 1u);
  std::istringstream s1(l1[0]);
  double left = 0, frac = 0;
  s1 >> left >> frac;
  // 120 px up on an 800 px window: 0.6 + 0.15.
  EXPECT_NEAR(frac, 0.75, 0.02);
  const std::string ini = ft::readText(d.file("forcelab/desktop.ini"));
  ASSERT_FALSE(ini.empty());
  EXPECT_NE(ini.find("plot_fraction = "), std::string::npos) << ini;
  ft::writeText(d.file("pad2.txt"), "1 widgets " + d.file("w2.txt") + "\n1.5 quit\n");
  auto r2 = ft::runForcelab("--virtual-gamepad '" + d.file("pad2.txt") + "'", env);
  ASSERT_EQ(r2.status, 0) << r2.err;
  const auto l2 = dumpLines(d.file("w2.txt"), "layout");
  ASSERT_EQ(l2.size(), 1u);
  std::istringstream s2(l2[0]);
  double frac2 = 0;
  s2 >> left >> frac2;
  EXPECT_NEAR(frac2, frac, 0.001);
  // A bad file is one message and the default layout.
  ft::writeText(d.file("forcelab/desktop.ini"), "plot_fraction = 7\n");
  auto r3 = ft::runForcelab("--virtual-gamepad '" + d.file("pad2.txt") + "'", env);
  ASSERT_EQ(r3.status, 0) << r3.err;
  EXPECT_NE(r3.err.find("desktop.ini:1: plot_fraction: found '7'"), std::string::npos) << r3.err;
  s2 = std::istringstream(dumpLines(d.file("w2.txt"), "layout").at(0));
  s2 >> left >> frac2;
  EXPECT_NEAR(frac2, 0.6, 0.001);
}

// Issue 18: closing the window the X way (a window manager, or `xdotool windowclose`, destroys
// it; the close button only asks) used to end the app with BadDrawable, exit 1 and no log; and so
// did losing the display's connection (`xkill`). Either way the session ends as after the close
// button: exit 0, --out's log.csv and summary.json and --record-session written.
TEST(AppWindow, ClosingTheWindowTheXWayKeepsTheSession) {
  if (std::system("command -v xdotool >/dev/null && command -v xkill >/dev/null") != 0)
    GTEST_SKIP() << "needs xdotool and xkill (scripts/setup.sh installs them)";
  for (const char* how : {"xdotool windowclose", "xkill -id"}) {
    OwnXvfb x(1280, 800);
    ASSERT_GE(x.display, 0) << "no Xvfb";
    ft::TempDir d;
    ft::writeText(d.file("pad.txt"), "0.3 axis righttrigger 0.5\n60 quit\n");
    const std::string disp = "DISPLAY=:" + std::to_string(x.display);
    // The app in the background; its window found by its process id once it shows, 3 s of
    // session, then the window goes.
    const auto r =
        ft::runShell(disp + " " + ft::shellQuote(ft::forcelabBin()) + " --virtual-gamepad " +
                     ft::shellQuote(d.file("pad.txt")) + " --out " + ft::shellQuote(d.file("out")) +
                     " --record-session " + ft::shellQuote(d.file("rec.yaml")) + " 2>" +
                     ft::shellQuote(d.file("err.txt")) + " & pid=$!\n" + "w=$(" + disp +
                     " timeout 30 xdotool search --sync --onlyvisible --pid $pid | head -n 1)\n" +
                     "sleep 3\n" + disp + " " + how + " $w\n" +
                     "timeout 20 tail --pid=$pid -f /dev/null\n" + "wait $pid; echo \"status $?\"");
    const std::string err = ft::readText(d.file("err.txt"));
    EXPECT_NE(r.out.find("status 0"), std::string::npos) << how << ": " << r.out << r.err << err;
    EXPECT_EQ(err.find("BadDrawable"), std::string::npos) << how << ": " << err;
    const auto log = ft::readLog(d.file("out/log.csv"));
    EXPECT_GT(log.rows, 300u) << how;  // about 3 s at 300 Hz, at least 1 s of it
    const auto s = ft::readSummary(d.file("out/summary.json"));
    EXPECT_FALSE(s.is_discarded()) << how;
    EXPECT_NE(ft::readText(d.file("rec.yaml")).find("events:"), std::string::npos) << how;
  }
}
