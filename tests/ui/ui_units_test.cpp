// Pure-CPU parts of ui/: camera projection, trail, telemetry ring, tick steps, layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ui/panels.hpp"
#include "ui/plot.hpp"
#include "ui/scene_renderer.hpp"

namespace forcelab::ui {
namespace {

TEST(Camera, TargetProjectsToTheViewportCentre) {
  SceneRenderer r;  // project() needs no GL: it uses the camera and the last viewport (none yet)
  Camera& c = r.camera();
  c.target = control::Vec3(0.3, -0.2, 0.5);
  const Eigen::Vector4d clip = c.projection(1.6) * c.view() * c.target.homogeneous();
  EXPECT_NEAR(clip.x() / clip.w(), 0.0, 1e-12);
  EXPECT_NEAR(clip.y() / clip.w(), 0.0, 1e-12);
  // A point above the target is above the centre on screen (world z is up).
  const Eigen::Vector4d up =
      c.projection(1.6) * c.view() * (c.target + control::Vec3(0, 0, 0.1)).homogeneous();
  EXPECT_GT(up.y() / up.w(), 0.05);
  // Zoom halves the distance in about 6.6 wheel steps (0.9^6.58 = 0.5); reset restores it.
  const double d0 = c.distance;
  c.zoom(std::log(0.5) / std::log(0.9));
  EXPECT_NEAR(c.distance, d0 / 2, 1e-9);
  c.orbit(100, 50);
  c.reset();
  EXPECT_EQ(c.distance, Camera{}.distance);
  EXPECT_EQ(c.yaw, Camera{}.yaw);
}

TEST(Camera, PanMovesTheTargetAcrossTheView) {
  Camera c;
  const control::Vec3 t0 = c.target;
  c.pan(100, 0, 500);
  // Panning right-drag by 100 px of 500 moves the target by 100/500 of the view height at the
  // target's distance: 2 d tan(fovy/2) / 5.
  const double expect = 2 * c.distance * std::tan(c.fovy / 2) / 5;
  EXPECT_NEAR((c.target - t0).norm(), expect, 1e-9);
  EXPECT_NEAR((c.target - t0).z(), 0.0, 1e-12);  // horizontal drag keeps the height
}

TEST(Trail, KeepsOnePointPerMovedFrameAndForgetsOldOnes) {
  SceneRenderer r;
  r.style().trail_seconds = 1.0;
  Snapshot s;
  for (int k = 0; k < 100; ++k) {
    s.t = k * 0.02;
    s.tool_pose.translation() = control::Vec3(0.01 * k, 0, 0.3);
    r.feedTrail(s);
    r.feedTrail(s);  // the same snapshot twice adds nothing
  }
  // 1 s of history at 50 points per second: 50 or 51 points (inclusive ends).
  EXPECT_GE(r.trailSize(), 50u);
  EXPECT_LE(r.trailSize(), 51u);
  // Standing still adds no points (the oldest one may age out of the 1 s window).
  const size_t n = r.trailSize();
  s.t += 0.02;
  r.feedTrail(s);
  EXPECT_LE(r.trailSize(), n);
  EXPECT_GE(r.trailSize(), n - 1);
  // Time going backwards (a reset) restarts the trail.
  s.t = 0;
  r.feedTrail(s);
  EXPECT_EQ(r.trailSize(), 1u);
}

TEST(SampleRing, DropsTheOldestWhenFull) {
  SampleRing ring(4);
  for (int i = 0; i < 10; ++i) {
    TelemetrySample s;
    s.t = i;
    ring.push(s);
  }
  ASSERT_EQ(ring.size(), 4);
  EXPECT_EQ(ring[0].t, 6);
  EXPECT_EQ(ring.back().t, 9);
  ring.clear();
  EXPECT_TRUE(ring.empty());
}

TEST(Plot, NiceStepsAreOneTwoFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(niceStep(10, 5), 2);
  EXPECT_DOUBLE_EQ(niceStep(10, 10), 1);
  EXPECT_DOUBLE_EQ(niceStep(0.3, 4), 0.1);
  EXPECT_DOUBLE_EQ(niceStep(23, 5), 5);
  EXPECT_DOUBLE_EQ(niceStep(0, 5), 1);  // degenerate range: a usable step, not 0 or NaN
}

// Ticks are multiples of the step, each k * step: at ordinary magnitudes exactly the grid the
// plots always drew (0, 2, 4 ... 10 over [0, 10] with about 5 ticks asked).
TEST(Plot, TicksAreMultiplesOfTheStepWithinTheRange) {
  const Ticks t = axisTicks(0, 10, 5);
  EXPECT_DOUBLE_EQ(t.step, 2);
  ASSERT_EQ(t.count, 6);
  for (int k = 0; k < t.count; ++k) EXPECT_DOUBLE_EQ(t.value[static_cast<std::size_t>(k)], 2 * k);
  EXPECT_EQ(axisTicks(1, 0, 5).count, 0);  // an empty range has none
  EXPECT_EQ(axisTicks(0, HUGE_VAL, 5).count, 0);
  EXPECT_EQ(axisTicks(NAN, 1, 5).count, 0);
}

// Issue 21: at t = 1e17 (or forces of 1e20) adding the step to the last tick gave the same number
// again, and the old loop added grid lines until memory ran out. Every range ends with at most
// kMaxTicks ticks, strictly increasing; these ranges are the and the extremes of double.
TEST(Plot, TicksEndAtAnyMagnitude) {
  struct Case {
    double lo, hi;
  };
  for (const Case c : std::initializer_list<Case>{{1e17 - 5, 1e17},
                                                  {1e20, 1e20},
                                                  {1e20, 1e20 + 1e5},
                                                  {-1e300, 1e300},
                                                  {9007199254740992.0, 9007199254740996.0},
                                                  {1e-300, 2e-300},
                                                  {-1e308, -1e308},
                                                  {0, 1e308}}) {
    const Ticks t = axisTicks(c.lo, c.hi, 10);
    EXPECT_LE(t.count, kMaxTicks) << c.lo << " " << c.hi;
    for (int k = 1; k < t.count; ++k)
      EXPECT_GT(t.value[static_cast<std::size_t>(k)], t.value[static_cast<std::size_t>(k - 1)])
          << c.lo << " " << c.hi;
  }
}

// A range a plot can map to pixels: finite, ordered, and wide enough that its ends differ at its
// magnitude (a 5 s window at t = 1e17 is narrower than the 16 s between two doubles there).
TEST(Plot, RangesAreFittedToWhatPixelsCanShow) {
  double lo = 1e17 - 5, hi = 1e17;
  fitRange(lo, hi);
  EXPECT_GT(hi - lo, 16.0);
  EXPECT_LE(lo, 1e17 - 5);
  EXPECT_GE(hi, 1e17);
  lo = hi = 1e20;  // a single value
  fitRange(lo, hi);
  EXPECT_LT(lo, 1e20);
  EXPECT_GT(hi, 1e20);
  lo = -HUGE_VAL;
  hi = NAN;
  fitRange(lo, hi);
  EXPECT_TRUE(std::isfinite(lo) && std::isfinite(hi) && hi > lo);
  lo = -1e308;
  hi = 1e308;
  fitRange(lo, hi);
  EXPECT_TRUE(std::isfinite(hi - lo));
  lo = 0;  // an ordinary range is left as it is
  hi = 5;
  fitRange(lo, hi);
  EXPECT_EQ(lo, 0);
  EXPECT_EQ(hi, 5);
}

namespace {

/// Distance from p to the segment ab.
float segmentDistance(ImVec2 p, ImVec2 a, ImVec2 b) {
  const float vx = b.x - a.x, vy = b.y - a.y, l2 = vx * vx + vy * vy;
  const float t = l2 > 0 ? std::clamp(((p.x - a.x) * vx + (p.y - a.y) * vy) / l2, 0.f, 1.f) : 0;
  return std::hypot(p.x - a.x - t * vx, p.y - a.y - t * vy);
}

/// The largest distance from a point of `in` to the polyline `out`.
float worstDistance(const std::vector<ImVec2>& in, const ImVector<ImVec2>& out) {
  float worst = 0;
  for (const ImVec2& p : in) {
    float best = std::numeric_limits<float>::infinity();
    for (int k = 1; k < out.Size; ++k)
      best = std::min(best, segmentDistance(p, out[k - 1], out[k]));
    worst = std::max(worst, best);
  }
  return worst;
}

ImVector<ImVec2> toVector(const std::vector<ImVec2>& v) {
  ImVector<ImVec2> out;
  for (const ImVec2& p : v) out.push_back(p);
  return out;
}

}  // namespace

// A plot's polyline keeps what a 1.5 px line shows: a straight run is two points, every point left
// out is within the tolerance of the line drawn, and a one-column spike (an impact) keeps its tip.
TEST(Plot, PolylinesDropOnlyPointsTheLineStillPasses) {
  std::vector<ImVec2> line;
  for (int i = 0; i < 800; ++i) {
    const float x = static_cast<float>(i);
    line.push_back(ImVec2(10.f + x, 300.f - 0.05f * x));
  }
  ImVector<ImVec2> pts = toVector(line);
  simplifyPolyline(pts, kPolylineTolerance);
  EXPECT_EQ(pts.Size, 2);
  EXPECT_LE(worstDistance(line, pts), kPolylineTolerance * 1.001f);

  // A slow sine with min/max pairs (two points a column where it moves), one spike and a tip that
  // comes back along its own column (min, then max, then a point below the max at the same x).
  std::vector<ImVec2> wave;
  for (int i = 0; i < 800; ++i) {
    const float x = static_cast<float>(i), y = 200.f + 60.f * std::sin(0.01f * x);
    wave.push_back(ImVec2(x, y));
    if (i % 7 == 0) wave.push_back(ImVec2(x, y + 0.8f));
    if (i == 400) wave.push_back(ImVec2(x, 20.f));  // the spike's tip
    if (i == 600) {
      wave.push_back(ImVec2(x, y - 30.f));
      wave.push_back(ImVec2(x, y - 15.f));
    }
  }
  pts = toVector(wave);
  simplifyPolyline(pts, kPolylineTolerance);
  EXPECT_LT(pts.Size, static_cast<int>(wave.size()) / 2);
  // The tolerance with float rounding at a few hundred pixels (1e-4 px) on top.
  EXPECT_LE(worstDistance(wave, pts), kPolylineTolerance + 1e-3f);
  EXPECT_NE(std::find_if(pts.begin(), pts.end(), [](ImVec2 p) { return p.y == 20.f; }), pts.end())
      << "the spike's tip was cut off";
  EXPECT_EQ(pts[0].x, wave.front().x);
  EXPECT_EQ(pts[pts.Size - 1].x, wave.back().x);
  EXPECT_EQ(pts[pts.Size - 1].y, wave.back().y);
}

TEST(UiModel, TakesWhatTheSnapshotKnows) {
  UiModel m;
  m.active = "integral";
  Snapshot s;
  s.t = 1.25;
  s.controller = "impact";
  s.mode.set(2, control::AxisMode::kForce);
  s.f_m[2] = 9.5;
  s.contact = true;
  s.safety_stop = true;
  updateFromSnapshot(m, s);
  EXPECT_EQ(m.active, "impact");
  EXPECT_EQ(m.mode.mode(2), control::AxisMode::kForce);
  EXPECT_EQ(m.mode.mode(0), control::AxisMode::kPosition);
  EXPECT_EQ(m.f_m[2], 9.5);
  EXPECT_TRUE(m.contact);
  EXPECT_EQ(m.run.t, 1.25);
  EXPECT_TRUE(m.run.safety_stop);
  s.controller.clear();  // an empty name (no controller yet) keeps the model's
  updateFromSnapshot(m, s);
  EXPECT_EQ(m.active, "impact");
}

// The left column, then the 3-D view above the plots, with a 6 px splitter on each boundary: the
// four tile the frame. By default the plots take 60 % of the height (issue 18: a third was too
// little for the instrument); the splitters' values are kept within their bounds.
TEST(Layout, PanelsViewAndSplittersTileTheFrame) {
  const FrameLayout l = computeLayout(1280, 800);
  constexpr int kSplit = 6;
  EXPECT_EQ(l.view_x, static_cast<int>(l.control_size.x) + kSplit);
  EXPECT_EQ(l.view_x + l.view_w, 1280);
  EXPECT_FLOAT_EQ(l.plot_pos.x, static_cast<float>(l.view_x));
  EXPECT_FLOAT_EQ(l.plot_pos.y, static_cast<float>(l.view_h + kSplit));
  EXPECT_FLOAT_EQ(l.plot_pos.y + l.plot_size.y, 800.f);
  EXPECT_FLOAT_EQ(l.plot_size.y, 480.f);
  EXPECT_GT(l.plot_size.y, 1.4f * static_cast<float>(l.view_h));

  LayoutPrefs p;
  p.plot_fraction = 0.8f;
  p.left_width = 300;
  const FrameLayout big = computeLayout(1280, 800, p);
  EXPECT_FLOAT_EQ(big.control_size.x, 300.f);
  EXPECT_FLOAT_EQ(big.plot_size.y, 640.f);
  p.plot_fraction = 5;   // out of bounds: the most the plots may take
  p.left_width = 10000;  // at most half the window
  const FrameLayout clamped = computeLayout(1280, 800, p);
  EXPECT_FLOAT_EQ(clamped.plot_size.y, 800 * LayoutPrefs::kMaxPlotFraction);
  EXPECT_FLOAT_EQ(clamped.control_size.x, 640.f);
  EXPECT_GE(clamped.view_h, 1);
}

}  // namespace
}  // namespace forcelab::ui
