// The metrics module (app/analysis/metrics.hpp) on logs with known answers: synthetic step
// responses written as log.csv files in forcelab's own format, whose overshoot, settle time,
// steady-state error and ringing follow in closed form; then the ring and the CSV of a real run
// giving the same numbers, and the outcome classes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "app/analysis/log_reader.hpp"
#include "app/analysis/metrics.hpp"
#include "app/config/scenario.hpp"
#include "app/output/log_csv.hpp"
#include "app/runtime/simulation.hpp"
#include "common/run_forcelab.hpp"

namespace {

namespace ft = forcelab::testing;
namespace an = forcelab::app::analysis;

/// One synthetic row: the z axis (and optionally x) of a press.
struct Row {
  double ref = 0, force = 0;
  bool force_z = false, contact = false;
  double ref_x = 0, force_x = 0;
  bool force_x_axis = false;
  std::string safety;
};

constexpr double kRate = 3000;  // Hz: fine sampling keeps the peak's sampling error far below 1e-4

/// Writes a log.csv of `seconds` at kRate with the full header of a six-joint run.
std::string writeLog(const ft::TempDir& dir, const std::string& name, double seconds,
                     const std::function<Row(double)>& at) {
  std::string text = forcelab::app::logHeader(6);
  char buf[64];
  const long n = std::lround(seconds * kRate);
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / kRate;
    const Row r = at(t);
    std::snprintf(buf, sizeof buf, "%.17g", t);
    text += buf;
    auto six = [&](double x, double z) {
      for (int i = 0; i < 6; ++i) {
        std::snprintf(buf, sizeof buf, ",%.9g", i == 0 ? x : i == 2 ? z : 0.0);
        text += buf;
      }
    };
    six(r.ref_x, r.ref);                    // RefForc
    six(r.force_x, r.force);                // MezForc (the noise-free force here)
    for (int g = 0; g < 4; ++g) six(0, 0);  // Filter_Forc, Fdot, MezXVel, MezP
    text += std::string(",") + (r.force_x_axis ? "1" : "0") + ",0," + (r.force_z ? "1" : "0") +
            ",0,0,0";                                   // SHybrid
    six(r.force_x, r.force);                            // TrueForc
    text += r.contact ? ",1,integral" : ",0,integral";  // contact, controller
    six(0, 0);                                          // Tau
    six(0, 0);                                          // RefP
    text += "," + r.safety + ",\n";                     // (no event)
  }
  const std::string path = dir.file(name);
  ft::writeText(path, text);
  return path;
}

an::RunMetrics metricsOf(const std::string& path) {
  an::RunSignals s;
  std::string err;
  EXPECT_TRUE(an::readLogCsv(path, s, err)) << err;
  return an::computeMetrics(s);
}

/// Unit step response of a second-order system, from 0 to 1.
double secondOrder(double zeta, double wn, double tau) {
  if (tau < 0) return 0;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return 1 - std::exp(-zeta * wn * tau) *
                 (std::cos(wd * tau) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tau));
}

constexpr double kT0 = 0.5;  // s: contact and the switch to force control

TEST(Metrics, SecondOrderStepOvershoot) {
  // 0 -> 10 N at t = 0.5 s, zeta 0.3, wn 20 rad/s: overshoot exp(-zeta pi / sqrt(1 - zeta^2)) =
  // 37.23 %; the response has decayed to 1e-8 of the step by the final window (3.5-4 s).
  ft::TempDir dir("forcelab-metrics");
  const double zeta = 0.3, wn = 20;
  const auto path = writeLog(dir, "so.csv", 4.0, [&](double t) {
    Row r;
    r.force_z = r.contact = t >= kT0;
    r.ref = r.force_z ? 10 : 0;
    r.force = 10 * secondOrder(zeta, wn, t - kT0);
    return r;
  });
  const an::RunMetrics m = metricsOf(path);
  ASSERT_EQ(m.axes.size(), 1u);
  const an::AxisMetrics& z = m.axes[0];
  EXPECT_EQ(z.axis, 2);
  const double expected = 100 * std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta));
  // Tolerance: the log's 9 significant digits and the 1/3000 s sampling of the peak (the peak's
  // curvature times (dt/2)^2 is 2e-5 N, 2e-4 % of the step).
  ASSERT_TRUE(z.overshoot);
  EXPECT_NEAR(*z.overshoot, expected, 1e-3);
  EXPECT_NEAR(z.peak_force, 10 * (1 + expected / 100), 1e-4);
  EXPECT_NEAR(z.t_step, kT0, 1e-12);
  EXPECT_NEAR(z.step, 10, 1e-9);
  EXPECT_NEAR(z.steady_error.value_or(99), 0, 1e-6);
  EXPECT_NEAR(z.ringing_rms.value_or(99), 0, 1e-6);
  // Settle time into +-0.5 N (5 % of the 10 N step): the last time |f - 10| = 0.5, found by
  // bisection on the closed form between the envelope's bounds.
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  auto err = [&](double tau) { return std::abs(10 * secondOrder(zeta, wn, tau) - 10) - 0.5; };
  double last = 0;
  for (double tau = 0; tau < 3; tau += 1e-4)
    if (err(tau) > 0 && err(tau + 1e-4) <= 0) last = tau;
  double lo = last, hi = last + 1e-4;
  for (int i = 0; i < 60; ++i) (err(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  ASSERT_TRUE(z.settle_time);
  EXPECT_NEAR(*z.settle_time, lo, 1.0 / kRate + 1e-9) << "wd " << wd;
  EXPECT_EQ(an::classify(m), an::Outcome::kSettled);
}

TEST(Metrics, FirstOrderSettleTimeAndSteadyError) {
  // f = 9 (1 - exp(-tau / 0.2)) for a 10 N command (a proportional law's steady error): final
  // force 9 N, steady error -1 N, no overshoot, and the band +-0.5 N (5 % of the 10 N step)
  // around 9 N is entered when 9 exp(-tau/T) = 0.5: tau = T ln 18.
  ft::TempDir dir("forcelab-metrics");
  const double T = 0.2;
  const auto path = writeLog(dir, "fo.csv", 4.0, [&](double t) {
    Row r;
    r.force_z = r.contact = t >= kT0;
    r.ref = r.force_z ? 10 : 0;
    r.force = r.force_z ? 9 * (1 - std::exp(-(t - kT0) / T)) : 0;
    return r;
  });
  const an::AxisMetrics z = metricsOf(path).axes.at(0);
  EXPECT_NEAR(z.steady_error.value_or(99), -1, 1e-5);
  EXPECT_NEAR(z.final_force, 9, 1e-5);
  ASSERT_TRUE(z.overshoot);
  EXPECT_NEAR(*z.overshoot, 0, 1e-4);  // the final window's mean is 9 - 3e-6 N
  EXPECT_NEAR(z.band, 0.5, 1e-12);
  ASSERT_TRUE(z.settle_time);
  EXPECT_NEAR(*z.settle_time, T * std::log(18.0), 1.0 / kRate + 1e-9);
  EXPECT_NEAR(z.peak_force, 9, 1e-5);
}

TEST(Metrics, DownStepOvershootsBelow) {
  // 15 -> 10 N at t = 2 s (a force step), zeta 0.5: the force undershoots 10 N by
  // exp(-zeta pi / sqrt(1 - zeta^2)) = 16.3 % of the 5 N step.
  ft::TempDir dir("forcelab-metrics");
  const double zeta = 0.5, wn = 30;
  const auto path = writeLog(dir, "down.csv", 4.0, [&](double t) {
    Row r;
    r.force_z = r.contact = t >= kT0;
    r.ref = !r.force_z ? 0 : t < 2 ? 15 : 10;
    r.force = !r.force_z ? 0 : t < 2 ? 15 : 15 - 5 * secondOrder(zeta, wn, t - 2);
    return r;
  });
  const an::AxisMetrics z = metricsOf(path).axes.at(0);
  EXPECT_NEAR(z.t_step, 2, 1e-9);
  EXPECT_NEAR(z.step, -5, 1e-9);
  ASSERT_TRUE(z.overshoot);
  EXPECT_NEAR(*z.overshoot, 100 * std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta)),
              1e-3);
  EXPECT_NEAR(z.band, 0.25, 1e-12);  // 5 % of 5 N is 0.25 N, the floor
  EXPECT_NEAR(z.peak_force, 15, 1e-6);
}

TEST(Metrics, SustainedRingingIsOscillating) {
  // 10 N + 1 N sin(2 pi 4 t) once settled: the final window (0.5 s) holds two whole periods, so
  // its RMS about the mean is 1 / sqrt 2 N; the force leaves the +-0.5 N band to the end.
  ft::TempDir dir("forcelab-metrics");
  const auto path = writeLog(dir, "ring.csv", 4.0, [&](double t) {
    Row r;
    r.force_z = r.contact = t >= kT0;
    r.ref = r.force_z ? 10 : 0;
    r.force = r.force_z ? 10 + std::sin(2 * std::numbers::pi * 4 * t) : 0;
    return r;
  });
  const an::RunMetrics m = metricsOf(path);
  const an::AxisMetrics z = m.axes.at(0);
  // The window's 1501 samples include both ends of the two periods: the sum of sin^2 is off by
  // at most one sample in 1500 (0.07 %).
  EXPECT_NEAR(z.ringing_rms.value_or(99), 1 / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(z.final_force, 10, 1e-3);
  EXPECT_FALSE(z.settle_time);
  EXPECT_EQ(an::classify(m), an::Outcome::kOscillating);
}

TEST(Metrics, ContactLossesFirstContactAndSafetyStop) {
  ft::TempDir dir("forcelab-metrics");
  // Contact at 0.5 s, lost between 1.0 and 1.2 s (a bounce), back until the end.
  const auto bounce = writeLog(dir, "bounce.csv", 3.0, [&](double t) {
    Row r;
    r.contact = t >= kT0 && !(t >= 1.0 && t < 1.2);
    r.force_z = t >= kT0;
    r.ref = r.force_z ? 10 : 0;
    r.force = r.contact ? 10 : 0;
    return r;
  });
  const an::RunMetrics b = metricsOf(bounce);
  EXPECT_EQ(b.contact_losses, 1);
  ASSERT_TRUE(b.first_contact);
  EXPECT_NEAR(*b.first_contact, kT0, 1e-9);
  EXPECT_EQ(b.axes.at(0).contact_losses, 1);
  EXPECT_EQ(an::classify(b), an::Outcome::kContactLost);
  EXPECT_FALSE(b.safety_stop);

  // A safety stop at 2 s: the run's reason, whatever else.
  const auto stop = writeLog(dir, "stop.csv", 3.0, [&](double t) {
    Row r;
    r.contact = r.force_z = t >= kT0;
    r.ref = r.force_z ? 10 : 0;
    r.force = r.contact ? 10 : 0;
    if (t >= 2) r.safety = "max_force";
    return r;
  });
  const an::RunMetrics s = metricsOf(stop);
  ASSERT_TRUE(s.safety_stop);
  EXPECT_EQ(*s.safety_stop, "max_force");
  EXPECT_NEAR(s.safety_t, 2, 1.0 / kRate);
  EXPECT_EQ(an::classify(s), an::Outcome::kSafetyStop);

  // Never force controlled: no axis, contact_lost.
  const auto free = writeLog(dir, "free.csv", 1.0, [&](double) { return Row{}; });
  const an::RunMetrics f = metricsOf(free);
  EXPECT_TRUE(f.axes.empty());
  EXPECT_FALSE(f.first_contact);
  EXPECT_EQ(an::classify(f), an::Outcome::kContactLost);
}

TEST(Metrics, EveryForceAxisIsMeasured) {
  ft::TempDir dir("forcelab-metrics");
  const auto path = writeLog(dir, "xz.csv", 2.0, [&](double t) {
    Row r;
    r.contact = r.force_z = t >= kT0;
    r.force_x_axis = t >= 1.0;  // x joins at 1 s with a 3 N command, reached at once
    r.ref = r.force_z ? 10 : 0;
    r.force = r.contact ? 10 : 0;
    r.ref_x = r.force_x_axis ? 3 : 0;
    r.force_x = r.force_x_axis ? 3 : 0;
    return r;
  });
  const an::RunMetrics m = metricsOf(path);
  ASSERT_EQ(m.axes.size(), 2u);
  EXPECT_EQ(m.axes[0].axis, 0);
  EXPECT_NEAR(m.axes[0].t_step, 1.0, 1e-9);
  EXPECT_NEAR(m.axes[0].peak_force, 3, 1e-6);
  EXPECT_EQ(m.axes[1].axis, 2);
  EXPECT_NE(m.axis(2), nullptr);
  EXPECT_EQ(m.axis(1), nullptr);
}

TEST(Metrics, BadLogsAreOneLineErrors) {
  ft::TempDir dir("forcelab-metrics");
  an::RunSignals s;
  std::string err;
  EXPECT_FALSE(an::readLogCsv(dir.file("none.csv"), s, err));
  EXPECT_NE(err.find("none.csv"), std::string::npos) << err;
  ft::writeText(dir.file("hdr.csv"), "t,RefForc[0]\n0,1\n");
  EXPECT_FALSE(an::readLogCsv(dir.file("hdr.csv"), s, err));
  EXPECT_NE(err.find("hdr.csv:1: key 'RefForc[1]': found no such column"), std::string::npos)
      << err;
  const auto good = writeLog(dir, "g.csv", 0.01, [](double) { return Row{}; });
  const std::string text = ft::readText(good);
  const std::size_t row1 = text.find('\n') + 1;
  ft::writeText(dir.file("short.csv"), text.substr(0, row1) + "0.5,abc\n");
  EXPECT_FALSE(an::readLogCsv(dir.file("short.csv"), s, err));
  EXPECT_NE(err.find("short.csv:2: found 2 columns; allowed 65"), std::string::npos) << err;
  ft::writeText(dir.file("nan.csv"),
                text.substr(0, row1) + "x" + text.substr(text.find(',', row1)));
  EXPECT_FALSE(an::readLogCsv(dir.file("nan.csv"), s, err));
  EXPECT_NE(err.find("nan.csv:2: key 't': found 'x'; allowed a number"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
}

TEST(Metrics, RingAndCsvOfARealRunGiveTheSameNumbers) {
  // The default press, 2 s: metrics from the in-memory ring and from the log.csv written from it
  // are identical (the CSV keeps every float's shortest round-trip form).
  namespace app = forcelab::app;
  app::ScenarioError e;
  auto sc = app::parseScenario(ft::assetDir() + "/scenarios/default.yaml", ft::assetDir(), e,
                               {{app::makeOverride("duration", "2")}, false});
  ASSERT_TRUE(sc) << e.str();
  std::string err;
  auto sim_made = app::Simulation::create(*sc);
  err = sim_made ? std::string() : sim_made.error();
  std::unique_ptr<app::Simulation> sim = sim_made ? std::move(*sim_made) : nullptr;
  ASSERT_TRUE(sim) << err;
  while (!sim->finished()) sim->cycle();
  const an::RunMetrics ring = an::computeMetrics(an::signalsOf(sim->log()));
  ft::TempDir dir("forcelab-metrics");
  ASSERT_TRUE(app::writeLogCsv(sim->log(), sim->joints(), dir.file("log.csv"), err)) << err;
  const an::RunMetrics csv = metricsOf(dir.file("log.csv"));
  EXPECT_EQ(an::compareJson({{"run", ring}}), an::compareJson({{"run", csv}}));
  ASSERT_EQ(ring.axes.size(), 1u);
  // The press itself: contact, one force axis (z), the 10 N command held at the end within the
  // settle band, the impact's passive peak near v sqrt(k m) = 0.1 sqrt(1e4 * 10) = 32 N.
  EXPECT_EQ(ring.axes[0].axis, 2);
  EXPECT_NEAR(ring.axes[0].final_ref, 10, 1e-6);
  EXPECT_GT(ring.axes[0].peak_force, 20);
  EXPECT_LT(ring.axes[0].peak_force, 45);
  EXPECT_EQ(ring.controllers, std::vector<std::string>{"integral"});
  EXPECT_EQ(sim->stats().contact_losses, ring.contact_losses);
}

// A step needs a final window to be measured (issue 18). (a) The reference still ramping at the
// span's end: no window of at least kMinFinalWindow, so no overshoot, settle time, steady error or
// ringing, "reference moving", and the run is not "settled". (b) The force axis stays in force
// control after the tool has left the surface (unidirectional switching): a constant 0 N in free
// air would read as a perfectly settled step (settle time 0, ringing 0); it is "off the surface"
// and the run is contact_lost. The peak force stays, measured.
TEST(Metrics, AStepWithoutASettledWindowHasNoMeasure) {
  ft::TempDir dir("forcelab-metrics");
  const auto moving = metricsOf(writeLog(dir, "moving.csv", 2.0, [](double t) {
    Row r;
    r.force_z = r.contact = t >= kT0;
    r.ref = r.force_z ? 5 + 2 * (t - kT0) : 0;  // ramps to the end
    r.force = r.ref;
    return r;
  }));
  const an::AxisMetrics& m = moving.axes.at(0);
  EXPECT_EQ(m.why, "reference moving");
  EXPECT_FALSE(m.overshoot || m.settle_time || m.steady_error || m.ringing_rms);
  EXPECT_NEAR(m.peak_force, 8, 1e-3);
  EXPECT_EQ(an::classify(moving), an::Outcome::kOscillating);
  const auto off = metricsOf(writeLog(dir, "off.csv", 3.0, [](double t) {
    Row r;
    r.force_z = t >= kT0;
    r.contact = t >= kT0 && t < 2.0;  // slid off the edge at 2 s
    r.ref = r.force_z ? 5.26 : 0;
    r.force = r.contact ? 5.26 + (t < kT0 + 0.1 ? 10 * (t - kT0) : 0) : 0;
    return r;
  }));
  const an::AxisMetrics& o = off.axes.at(0);
  EXPECT_EQ(o.why, "off the surface");
  EXPECT_FALSE(o.overshoot || o.settle_time || o.steady_error || o.ringing_rms);
  EXPECT_EQ(an::classify(off), an::Outcome::kContactLost);
  // compare.json says so: null for the four, and why.
  const auto j = nlohmann::json::parse(an::compareJson({{"off", off}}));
  for (const char* k : {"overshoot", "settle_time", "steady_error", "ringing_rms"})
    EXPECT_TRUE(j["off"]["z"][k].is_null()) << k;
  EXPECT_EQ(j["off"]["z"]["why"], "off the surface");
  // The ramp's last row lies within one 300 Hz row (10 N/s x 1/300 s = 0.033 N) of its 6.26 N end.
  EXPECT_NEAR(j["off"]["z"]["peak_force"].get<double>(), 6.26, 10.0 / 300 + 1e-3);
}

// Issue 18's run, headless through the real program: a 5.26 N press (integral, unidirectional
// switching), then the tool slides along y at 0.2 m/s until it leaves the table's edge; z stays in
// force control in free air. forcelab compare gives the peak and no settled step, with why;
// before, settle_time 0.000, ringing 0 and steady_error -5.26 N read as a perfect press. The tool
// leaves the table at 3.53 s; the run ends at 4.2 s, before the arm, still sliding, stretches into
// the singular-Jacobian stop's band (at 4.49 s).
TEST(Metrics, SlidingOffTheTableIsNoSettledStep) {
  ft::TempDir dir("forcelab-metrics");
  ft::writeText(dir.file("s.yaml"),
                ft::scenarioText("duration: 4.2\ncontroller: {type: integral}\n"
                                 "hybrid: {switching: unidirectional}\ninput:\n"
                                 "  - {t: 0, axes: [0, 0, 0.263, 0, 0, 0]}\n"
                                 "  - {t: 1.5, axes: [0, 1, 0.263, 0, 0, 0]}\n"));
  const auto run = ft::runForcelab("--headless --quiet --scenario '" + dir.file("s.yaml") +
                                   "' --out '" + dir.file("run") + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto log = ft::readLog(dir.file("run/log.csv"));
  ASSERT_GT(log.rows, 0u);
  EXPECT_EQ(log["contact"].back(), 0.0);     // off the table at the end
  EXPECT_EQ(log["SHybrid[2]"].back(), 1.0);  // still force controlled
  const auto cmp =
      ft::runForcelab("compare '" + dir.file("run") + "' --out '" + dir.file("c") + "'");
  ASSERT_EQ(cmp.status, 0) << cmp.err;
  const auto j = nlohmann::json::parse(ft::readText(dir.file("c/compare.json")));
  const auto& z = j.begin().value()["z"];
  std::printf("[metrics] slid off the table: peak %.2f N against 5.26 N, why \"%s\"\n",
              z["peak_force"].get<double>(),
              z["why"].is_string() ? z["why"].get<std::string>().c_str() : "-");
  EXPECT_GT(z["peak_force"].get<double>(), 5.26);
  for (const char* k : {"overshoot", "settle_time", "steady_error", "ringing_rms"})
    EXPECT_TRUE(z[k].is_null()) << k << ": " << z[k];
  EXPECT_EQ(z["why"], "off the surface");
}

}  // namespace
