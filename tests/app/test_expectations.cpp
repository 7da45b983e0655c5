// expect: entries, parsed (every validation error family, at load) and evaluated on synthetic
// logs whose answers are known exactly, each built so that a check computed the wrong way (the
// mean for the final value, a window one row too wide, the wrong event) gives another answer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "app/analysis/expect_eval.hpp"
#include "app/config/scenario.hpp"
#include "common/run_forcelab.hpp"
#include "control/stack/commands.hpp"

namespace ft = forcelab::testing;
namespace app = forcelab::app;
namespace an = forcelab::app::analysis;

namespace {

/// Parses a scenario (4 s at 300 Hz, force axis z, one strategy switch at 2 s and one gain change
/// at 3 s) with `expect` as its expect: block.
std::optional<app::Scenario> parse(const std::string& expect, app::ScenarioError& err,
                                   const std::string& extra = "") {
  const std::string text = ft::scenarioText(
      "duration: 4.0\n" + extra +
      "events:\n  - {t: 2.0, controller: {type: proportional}}\n  - {t: 3.0, gains: {Kfp: 1}}\n"
      "expect:\n" +
      expect);
  return app::parseScenarioText(text, ft::assetDir() + "/scenarios/t.yaml", ft::assetDir(), err);
}

/// The one-line error of an expect: block that must not load (it must name the line of the
/// entry's field: the block starts on line 7 of the text above).
std::string failure(const std::string& expect, const std::string& extra = "") {
  app::ScenarioError err;
  const auto sc = parse(expect, err, extra);
  EXPECT_FALSE(sc.has_value()) << expect;
  return err.str();
}

}  // namespace

TEST(Expectations, EveryKindParsesWithItsText) {
  app::ScenarioError err;
  const auto sc = parse(
      "  - {metric: steady_error, axis: z, min: -0.2, max: 0.2}\n"
      "  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.2}\n"
      "  - {signal: Tau, joint: 2, stat: max, after: switch, from: 0, to: 0.5, max: 100}\n"
      "  - {count: contact_losses, max: 0}\n"
      "  - {count: mode_switches, equal: 1}\n"
      "  - {safety_stop: none}\n"
      "  - {safety_stop: measured force limit, from: 1, to: end}\n",
      err);
  ASSERT_TRUE(sc) << err.str();
  ASSERT_EQ(sc->expect.size(), 7u);
  EXPECT_EQ(sc->expect[0].text, "steady_error z in [-0.2, 0.2] N");
  EXPECT_EQ(sc->expect[1].text, "mean TrueForc z over the last 0.5 s = 10 +- 0.2 N");
  EXPECT_EQ(sc->expect[2].text, "max Tau[2] over [0, +0.5] s from the 1st switch <= 100 N m");
  EXPECT_EQ(sc->expect[3].text, "contact_losses <= 0");
  EXPECT_EQ(sc->expect[4].text, "mode_switches = 1");
  EXPECT_EQ(sc->expect[5].text, "no safety stop");
  EXPECT_EQ(sc->expect[6].text, "safety stop 'measured force limit' in [1, end] s");
  // The line of each entry (the block starts on line 7: arm, duration, events and its 2 lines,
  // expect).
  EXPECT_EQ(sc->expect[0].line, 7);
  EXPECT_EQ(sc->expect[6].line, 13);
}

// Every error family the issue names, at load: exit 2 through the program is checked in
// test_expect_cli.cpp; here each message names the file, the line, the key, what was found and
// what is allowed.
TEST(Expectations, EveryValidationErrorFamilyIsCaughtAtLoad) {
  struct Case {
    std::string entry, key, found;
  };
  const std::vector<Case> cases = {
      {"{signal: TrueForce, axis: z, stat: mean, min: 0}", "expect[0].signal", "TrueForce"},
      {"{metric: overshot, axis: z, max: 1}", "expect[0].metric", "overshot"},
      {"{signal: TrueForc, axis: w, stat: mean, min: 0}", "expect[0].axis", "found w"},
      {"{metric: overshoot, axis: x, max: 1}", "expect[0].axis", "hybrid.force_axes does not hold"},
      {"{signal: TrueForc, axis: z, stat: mean, after: swich, min: 0}", "expect[0].after", "swich"},
      {"{signal: TrueForc, axis: z, stat: median, min: 0}", "expect[0].stat", "median"},
      {"{signal: TrueForc, axis: z, stat: mean, from: 3, to: 5, min: 0}", "expect[0].to",
       "outside the run"},
      {"{signal: TrueForc, axis: z, stat: mean, last: 9, min: 0}", "expect[0].last",
       "longer than the run"},
      {"{signal: TrueForc, axis: z, stat: mean, from: 1.001, to: 1.002, min: 0}", "expect[0].from",
       "holds no control cycle"},
      {"{signal: TrueForc, axis: z, stat: mean, from: 2, to: 1, min: 0}", "expect[0].from",
       "from 2 s to 1 s"},
      {"{signal: TrueForc, axis: z, stat: mean, after: switch, index: 1, min: 0}",
       "expect[0].index", "cannot reach"},
      {"{signal: TrueForc, axis: z, stat: mean, after: gains, from: 0, to: 2, min: 0}",
       "expect[0].to", "outside the run"},
      {"{signal: TrueForc, axis: z, stat: mean, near: 10, tol: .nan}", "expect[0].tol", "nan"},
      {"{signal: TrueForc, axis: z, stat: mean, near: 10, tol: -0.1}", "expect[0].tol", "-0.1"},
      {"{metric: peak_force, axis: z, min: 5, max: 1}", "expect[0].max", "below min"},
      {"{metric: peak_force, axis: z}", "expect[0]", "without a bound"},
      {"{metric: peak_force, axis: z, near: 3}", "expect[0].near", "near without tol"},
      {"{metric: peak_force, axis: z, max: 3, stat: mean}", "expect[0].stat", "unknown key"},
      {"{metric: peak_force, count: contacts, max: 3}", "expect[0]", "more than one"},
      {"{signal: Tau, joint: 6, stat: max, max: 3}", "expect[0].joint", "an arm of 6 joints"},
      {"{signal: Tau, axis: z, stat: max, max: 3}", "expect[0].axis", "a column per joint"},
      {"{safety_stop: exploded}", "expect[0].safety_stop", "exploded"},
      {"{count: bounces, max: 0}", "expect[0].count", "bounces"},
      {"{count: contacts, equal: 1, max: 2}", "expect[0].equal", "equal with other bounds"},
      {"7", "expect[0]", "found 7"},
  };
  for (const Case& c : cases) {
    const std::string msg = failure("  - " + c.entry + "\n");
    EXPECT_NE(msg.find("t.yaml:7: key '" + c.key + "': found"), std::string::npos)
        << c.entry << "\n  " << msg;
    EXPECT_NE(msg.find(c.found), std::string::npos) << c.entry << "\n  " << msg;
    EXPECT_NE(msg.find("; allowed "), std::string::npos) << msg;
  }
  // The list itself.
  EXPECT_NE(failure("  7\n").find("key 'expect': found 7; allowed a list"), std::string::npos);
  // A metric on a scenario without a force axis.
  EXPECT_NE(failure("  - {metric: peak_force, max: 3}\n", "hybrid: {force_axes: []}\n")
                .find("found no force axis"),
            std::string::npos);
}

// ---- evaluation on synthetic signals -----------------------------------------------------------

namespace {

/// A synthetic run at 100 Hz: rows 0..n-1 at t = k / 100, with TrueForc z = f(k) and the rest
/// zero unless set.
struct Synth {
  an::RunSignals s;
  explicit Synth(bool all = true) { s.all_signals = all; }
  void row(double t, float fz, bool contact = false, std::uint8_t shybrid = 0,
           forcelab::control::act::Event ev = forcelab::control::act::Event::kNone,
           const char* safety = "") {
    forcelab::app::LogRow r;
    r.t = t;
    r.true_forc[2] = fz;
    r.sig.ref_forc[2] = 10;
    r.tau[1] = 2 * fz;
    r.contact = contact;
    r.sig.shybrid.bits = shybrid;
    r.event = static_cast<std::uint8_t>(ev);
    s.push(r, "integral", safety);
  }
};

std::vector<app::ExpectResult> judge(const std::string& expect, const an::RunSignals& s,
                                     bool complete = true) {
  app::ScenarioError err;
  const auto sc = parse(expect, err);
  EXPECT_TRUE(sc) << err.str();
  if (!sc) return {};
  return an::evaluateExpectations(sc->expect, s, an::computeMetrics(s), complete);
}

double measured(const std::string& expect, const an::RunSignals& s) {
  const auto r = judge(expect, s);
  return r.empty() || !r[0].measured ? std::nan("") : *r[0].measured;
}

/// A ramp: TrueForc z = k (N) at row k, t = k / 100 s, rows 0..400.
an::RunSignals ramp() {
  Synth x;
  for (int k = 0; k <= 400; ++k) x.row(k / 100.0, static_cast<float>(k));
  return x.s;
}

}  // namespace

// Over [1, 2] s the ramp holds rows 100..200: mean 150, final 200, min 100, max 200, rms
// sqrt(mean k^2) = sqrt((sum k^2) / 101), std sqrt((101^2 - 1) / 12) = 29.155. A window one row
// wider on either side would move min or max by 1; the mean taken for the final, 50 off.
TEST(Expectations, StatisticsOverAnAbsoluteWindowAreExact) {
  const an::RunSignals s = ramp();
  auto stat = [&](const char* st) {
    return measured(std::string("  - {signal: TrueForc, axis: z, stat: ") + st +
                        ", from: 1, to: 2, min: -1e9}\n",
                    s);
  };
  EXPECT_DOUBLE_EQ(stat("mean"), 150.0);
  EXPECT_DOUBLE_EQ(stat("final"), 200.0);
  EXPECT_DOUBLE_EQ(stat("min"), 100.0);
  EXPECT_DOUBLE_EQ(stat("max"), 200.0);
  double sq = 0;
  for (int k = 100; k <= 200; ++k) sq += static_cast<double>(k) * k;
  EXPECT_NEAR(stat("rms"), std::sqrt(sq / 101.0), 1e-9);
  EXPECT_NEAR(stat("std"), std::sqrt((101.0 * 101.0 - 1.0) / 12.0), 1e-9);
}

// End-relative: the last 0.5 s of rows 0..400 are rows 350..400 (mean 375); end-1 to end-0.5,
// rows 300..350 (mean 325).
TEST(Expectations, EndRelativeWindows) {
  const an::RunSignals s = ramp();
  EXPECT_DOUBLE_EQ(measured("  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, min: 0}\n", s),
                   375.0);
  EXPECT_DOUBLE_EQ(
      measured("  - {signal: TrueForc, axis: z, stat: min, from: end-1, to: end-0.5, min: 0}\n", s),
      300.0);
  EXPECT_DOUBLE_EQ(
      measured("  - {signal: TrueForc, axis: z, stat: max, from: end-1, to: end-0.5, min: 0}\n", s),
      350.0);
}

// Event-relative: a switch logged at row 120 (1.2 s) and a second at row 250: [0, 0.1] s after
// the first is rows 120..130 (max 130), after the second rows 250..260; before the first
// (from -0.2 to 0) rows 100..120. A window measured from the run's start or from the wrong
// switch gives other numbers.
TEST(Expectations, EventRelativeWindows) {
  Synth x;
  for (int k = 0; k <= 400; ++k)
    x.row(k / 100.0, static_cast<float>(k), false, 0,
          (k == 120 || k == 250) ? forcelab::control::act::Event::kSwitch
                                 : forcelab::control::act::Event::kNone);
  EXPECT_DOUBLE_EQ(
      measured("  - {signal: TrueForc, axis: z, stat: max, after: switch, from: 0, to: 0.1, "
               "min: 0}\n",
               x.s),
      130.0);
  EXPECT_DOUBLE_EQ(
      measured("  - {signal: TrueForc, axis: z, stat: min, after: switch, from: -0.2, to: 0, "
               "min: 0}\n",
               x.s),
      100.0);
  // The second switch is not one of the scenario's events (it has one), so index 1 cannot be
  // asked for at load; the mode switch's index is checked after the run: never happened.
  const auto r = judge(
      "  - {signal: TrueForc, axis: z, stat: mean, after: mode_switch, index: 2, min: 0}\n", x.s);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].state, app::ExpectState::kFail);
  EXPECT_NE(r[0].why.find("3rd mode_switch never happened (the run had 0)"), std::string::npos)
      << r[0].why;
}

// Counts and their events: contact at rows 50..99 and 150..400 (two contacts, one loss at row
// 100), SHybrid z on at row 60, off at 100 and on at 160, with x also switching at 160 (two axes
// in one row: two mode switches, as summary.json counts them): 4 mode switches.
TEST(Expectations, CountsAndEventsFromTheLog) {
  Synth x;
  for (int k = 0; k <= 400; ++k) {
    const bool c = (k >= 50 && k < 100) || k >= 150;
    std::uint8_t h = 0;
    if ((k >= 60 && k < 100) || k >= 160) h |= 4;
    if (k >= 160) h |= 1;
    x.row(k / 100.0, c ? 10.0F : 0.0F, c, h);
  }
  const auto r = judge(
      "  - {count: contacts, equal: 2}\n  - {count: contact_losses, max: 0}\n"
      "  - {count: mode_switches, equal: 4}\n"
      "  - {signal: contact, stat: mean, after: contact, index: 1, from: 0, to: 0.5, min: 1}\n"
      "  - {signal: SHybrid, axis: x, stat: max, to: 1.59, max: 0}\n"
      "  - {signal: SHybrid, axis: x, stat: max, to: 1.6, max: 0}\n",
      x.s);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0].state, app::ExpectState::kPass) << r[0].measured_text;
  EXPECT_EQ(r[1].state, app::ExpectState::kFail);
  EXPECT_EQ(r[1].measured_text, "1");
  EXPECT_EQ(r[2].state, app::ExpectState::kPass) << r[2].measured_text;
  EXPECT_EQ(r[3].state, app::ExpectState::kPass) << r[3].measured_text;
  EXPECT_EQ(r[4].state, app::ExpectState::kPass);  // row 159 is the window's last: x still 0
  EXPECT_EQ(r[5].state, app::ExpectState::kFail);  // row 160 is in: x is 1
}

// The safety stop: a stop ('measured force limit') from row 300 (3 s) on.
TEST(Expectations, SafetyStopNoneOrANamedReasonInAWindow) {
  Synth x;
  for (int k = 0; k <= 400; ++k)
    x.row(k / 100.0, 1.0F, true, 4, forcelab::control::act::Event::kNone,
          k >= 300 ? "measured force limit" : "");
  const auto r = judge(
      "  - {safety_stop: none}\n"
      "  - {safety_stop: none, to: 2.99}\n"
      "  - {safety_stop: measured force limit, from: 2.5, to: 3.5}\n"
      "  - {safety_stop: measured force limit, from: 3.01, to: 3.5}\n"
      "  - {safety_stop: tool speed limit}\n"
      "  - {safety_stop: any, after: safety_stop, from: 0, to: 0.1}\n",
      x.s);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0].state, app::ExpectState::kFail);
  EXPECT_EQ(r[0].measured_text, "measured force limit at 3.000 s");
  EXPECT_EQ(r[1].state, app::ExpectState::kPass);
  EXPECT_EQ(r[2].state, app::ExpectState::kPass);
  EXPECT_EQ(r[3].state, app::ExpectState::kFail);  // it began at 3.00 s, before the window
  EXPECT_EQ(r[4].state, app::ExpectState::kFail);
  EXPECT_EQ(r[4].why, "another reason");
  EXPECT_EQ(r[5].state, app::ExpectState::kPass);
}

// Metrics through the metrics module: a first-order step of TrueForc z to 9 N under a 10 N
// reference while z is force controlled: steady_error -1 N, peak 9 N; an axis never force
// controlled has none (the evaluator says why).
TEST(Expectations, MetricsAreTheMetricsModules) {
  Synth x;
  for (int k = 0; k <= 400; ++k) {
    const double t = k / 100.0;
    x.row(t, static_cast<float>(9.0 * (1.0 - std::exp(-t / 0.1))), true, 4);
  }
  const auto r = judge(
      "  - {metric: steady_error, axis: z, near: -1, tol: 0.001}\n"
      "  - {metric: peak_force, max: 8.99}\n"
      "  - {metric: first_contact, near: 0, tol: 0}\n",
      x.s);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].state, app::ExpectState::kPass) << r[0].measured_text;
  EXPECT_EQ(r[1].state, app::ExpectState::kFail) << r[1].measured_text;
  EXPECT_EQ(r[2].state, app::ExpectState::kPass) << r[2].measured_text;
  // No row in force control: no metrics on z.
  Synth free;
  for (int k = 0; k <= 400; ++k) free.row(k / 100.0, 1.0F);
  const auto f = judge("  - {metric: steady_error, axis: z, max: 1}\n", free.s);
  EXPECT_EQ(f[0].state, app::ExpectState::kFail);
  EXPECT_EQ(f[0].why, "z was never force controlled");
}

// Tau is a per-joint column (kept with all_signals): Tau[1] = 2 TrueForc z in the synthetic run.
TEST(Expectations, PerJointColumn) {
  const an::RunSignals s = ramp();
  EXPECT_DOUBLE_EQ(
      measured("  - {signal: Tau, joint: 1, stat: final, from: 0, to: 1, min: 0}\n", s), 200.0);
  EXPECT_DOUBLE_EQ(
      measured("  - {signal: Tau, joint: 0, stat: final, from: 0, to: 1, min: 0}\n", s), 0.0);
}

// A run still going on (the desktop app's live view): a window not over is pending, a closed one
// final; a count past its maximum fails at once, a stop `none` forbids too.
TEST(Expectations, LiveRunsArePendingUntilTheirWindowCloses) {
  Synth x;
  for (int k = 0; k <= 150; ++k) x.row(k / 100.0, static_cast<float>(k), k >= 50 && k < 100, 0);
  const auto r = judge(
      "  - {signal: TrueForc, axis: z, stat: mean, from: 0, to: 1, near: 50, tol: 0}\n"
      "  - {signal: TrueForc, axis: z, stat: mean, from: 1, to: 3, min: 0}\n"
      "  - {count: contact_losses, max: 0}\n"
      "  - {count: contacts, min: 2}\n"
      "  - {signal: TrueForc, axis: z, stat: max, last: 1, max: 100}\n",
      x.s, /*complete=*/false);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0].state, app::ExpectState::kPass);
  EXPECT_EQ(r[1].state, app::ExpectState::kPending);
  EXPECT_EQ(r[2].state, app::ExpectState::kFail);
  EXPECT_EQ(r[3].state, app::ExpectState::kPending);
  EXPECT_EQ(r[4].state, app::ExpectState::kFail);  // already 150 > 100: a max only grows
}

TEST(Expectations, SummaryLine) {
  const an::RunSignals s = ramp();
  const auto ok = judge(
      "  - {signal: TrueForc, axis: z, stat: max, max: 400}\n"
      "  - {signal: TrueForc, axis: z, stat: min, min: 0}\n",
      s);
  EXPECT_EQ(an::expectSummary(ok), "2/2 expectations met");
  const auto bad = judge(
      "  - {signal: TrueForc, axis: z, stat: max, max: 400}\n"
      "  - {signal: TrueForc, axis: z, stat: final, near: 10, tol: 0.5}\n"
      "  - {signal: TrueForc, axis: z, stat: min, min: 1}\n",
      s);
  EXPECT_EQ(an::expectSummary(bad),
            "expectation failed (line 8): final TrueForc z = 10 +- 0.5 N; measured 400 N; 1 more "
            "failed");
}
