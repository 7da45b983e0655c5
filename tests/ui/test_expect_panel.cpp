// The desktop app's Expectations panel under Xvfb: the scenario's script played from the start
// (--play-script), its expectations judged live on the session's log, and at the end of the
// script's duration the verdict; the panel's last state is what summary.json lists on close.
#include <gtest/gtest.h>

#include <cstdlib>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

// The default press for 3 s (contact at about 0.5 s, 10 N from the integral law), judged by four
// expectations it meets (as the same file does headless: the desktop session runs the same
// cycles): the session goes on to 5 s of wall time after the 3 s script, so the verdict is final
// when the window closes.
TEST(ExpectPanel, ARunWhoseExpectationsAreMetSaysSoInTheDesktopApp) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "needs an X display (CI runs Xvfb)";
  ft::TempDir d;
  const std::string expect =
      "expect:\n"
      "  - {metric: first_contact, near: 0.5, tol: 0.05}\n"
      "  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.5}\n"
      "  - {count: contact_losses, max: 0}\n"
      "  - {safety_stop: none}\n";
  ft::writeText(
      d.file("s.yaml"),
      ft::scenarioText("duration: 3\ninput:\n  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}\n" + expect));
  ft::writeText(d.file("pad.txt"), "6.0 quit\n");
  // The same file headless, for the values.
  const auto h = ft::runForcelab("--headless --scenario '" + d.file("s.yaml") + "' --out '" +
                                 d.file("h") + "'");
  ASSERT_EQ(h.status, 0) << h.err << h.out;
  const auto r = ft::runForcelab("--scenario '" + d.file("s.yaml") + "' --play-script " +
                                 "--virtual-gamepad '" + d.file("pad.txt") + "' --out '" +
                                 d.file("out") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = ft::readSummary(d.file("out/summary.json"));
  const auto hs = ft::readSummary(d.file("h/summary.json"));
  ASSERT_EQ(s["expectations"].size(), 4u) << s.dump();
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s["expectations"][i]["state"], "pass") << s["expectations"][i].dump();
    EXPECT_EQ(s["expectations"][i]["text"], hs["expectations"][i]["text"]);
    // Judged on the session's first 3 s: the rows the headless run has (the same cycles).
    if (hs["expectations"][i]["measured"].is_number()) {
      EXPECT_NEAR(s["expectations"][i]["measured"].get<double>(),
                  hs["expectations"][i]["measured"].get<double>(), 1e-9)
          << i;
    }
  }
  EXPECT_EQ(s["expectations_met"], 4);
}
