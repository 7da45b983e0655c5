#include "ui/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace forcelab::ui {

double niceStep(double range, int max_ticks) {
  if (!(range > 0) || !std::isfinite(range)) return 1.0;
  const double raw = range / std::max(max_ticks, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10 * mag;
}

Ticks axisTicks(double lo, double hi, int max_ticks) {
  Ticks out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi >= lo)) return out;
  out.step = niceStep(hi - lo, std::clamp(max_ticks, 1, kMaxTicks - 1));
  const double k0 = std::ceil(lo / out.step), k1 = std::floor(hi / out.step);
  if (!std::isfinite(k0) || !std::isfinite(k1)) return out;
  // k0..k1 holds at most about max_ticks + 1 multiples; the bounds on ticks and on turns hold
  // whatever rounding did to them.
  double k = k0;
  for (int turn = 0; turn < 4 * kMaxTicks && k <= k1 && out.count < kMaxTicks; ++turn, k += 1) {
    const double v = k * out.step;
    if (out.count == 0 || v > out.value[static_cast<std::size_t>(out.count - 1)])
      out.value[static_cast<std::size_t>(out.count++)] = v;
    if (k + 1 == k) break;  // k itself no longer advances (|k| >= 2^53): one tick is all
  }
  return out;
}

void fitRange(double& lo, double& hi) {
  constexpr double kLimit = 1e300;
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = std::isfinite(lo) ? lo : (std::isfinite(hi) ? hi - 1 : -1);
    hi = std::isfinite(hi) ? hi : lo + 2;
  }
  lo = std::clamp(lo, -kLimit, kLimit);
  hi = std::clamp(hi, -kLimit, kLimit);
  if (hi < lo) std::swap(lo, hi);
  // At least a millionth of the magnitude (and 1e-9 absolute): some thousand representable
  // doubles across a plot, so every pixel maps to a distinct time or value.
  const double min_span = std::max(1e-9, 1e-6 * std::max(std::abs(lo), std::abs(hi)));
  if (hi - lo < min_span) {
    const double mid = lo * 0.5 + hi * 0.5;
    lo = mid - min_span * 0.5;
    hi = mid + min_span * 0.5;
  }
}

void simplifyPolyline(ImVector<ImVec2>& pts, float tol) {
  if (pts.Size < 3 || !(tol > 0)) return;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  int kept = 1;  // pts[0, kept) are the output so far; pts[kept - 1] is the anchor
  ImVec2 a = pts[0];
  float lo = -kInf, hi = kInf, dmax = 0;  // directions from the anchor that keep every point
  for (int i = 1; i < pts.Size; ++i) {
    const ImVec2 p = pts[i];
    const float dx = p.x - a.x, dy = p.y - a.y, d = std::hypot(dx, dy);
    const float th = std::atan2(dy, dx);
    // p can end the anchor's segment if it leaves none of the points passed over farther than
    // tol from it and does not turn back short of one of them (a spike's tip is never cut off).
    const bool fits = d + tol >= dmax && (d <= tol || (th >= lo && th <= hi));
    if (!fits) {
      a = pts[i - 1];  // the previous point is kept and becomes the anchor; p is seen again
      pts[kept++] = a;
      lo = -kInf, hi = kInf, dmax = 0;
      --i;
      continue;
    }
    if (d > tol) {
      const float h = std::asin(tol / d);
      lo = std::max(lo, th - h);
      hi = std::min(hi, th + h);
    }
    dmax = std::max(dmax, d);
  }
  pts[kept++] = pts.back();
  pts.resize(kept);
}

namespace {

const ImU32 kBg = IM_COL32(22, 24, 28, 255), kGrid = IM_COL32(70, 74, 84, 255),
            kAxis = IM_COL32(160, 164, 175, 255), kText = IM_COL32(200, 204, 214, 255);
constexpr const char* kReference = "reference (dashed)";

/// First index with time >= t (series times are non-decreasing).
int lowerBound(const PlotSeries& s, double t) {
  int lo = 0, hi = s.count;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (s.time(s.user, mid) < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

bool usable(const PlotSeries& s) { return s.count > 0 && s.time && s.value; }

void formatTick(char* buf, size_t n, double v, double step) {
  if (std::abs(v) >= 1e6 || step < 1e-6) {
    // Large numbers (a force of 1e20, a time of 1e17 s) and fine steps: significant digits.
    std::snprintf(buf, n, "%.6g", v);
    return;
  }
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, n, "%.*f", std::clamp(decimals, 0, 6), std::abs(v) < step * 1e-6 ? 0.0 : v);
}

/// The data area and its mapping from (time, value) to pixels.
struct Axes {
  ImVec2 a, b;  // top-left, bottom-right
  double t0 = 0, t1 = 1, y0 = 0, y1 = 1;
  // Pixels of a value far outside the range are clipped to a band around the plot (finite, so
  // the clip rectangle cuts the line where it leaves), never inf or NaN.
  [[nodiscard]] static float px(double p) { return static_cast<float>(std::clamp(p, -1e7, 1e7)); }
  [[nodiscard]] float X(double t) const { return px(a.x + (t - t0) / (t1 - t0) * (b.x - a.x)); }
  [[nodiscard]] float Y(double v) const { return px(b.y - (v - y0) / (y1 - y0) * (b.y - a.y)); }
};

/// The newest live sample's time; a reference run's end when only a reference is drawn.
double lastTime(std::span<const PlotSeries> series) {
  double t_last = -std::numeric_limits<double>::infinity();
  for (const auto& s : series)
    if (usable(s) && !s.ghost) t_last = std::max(t_last, s.time(s.user, s.count - 1));
  if (!std::isfinite(t_last))
    for (const auto& s : series)
      if (usable(s)) t_last = std::max(t_last, s.time(s.user, s.count - 1));
  return std::isfinite(t_last) ? t_last : 0.0;
}

void toolbar(PlotState& st, double t_last) {
  if (ImGui::Checkbox("pause", &st.paused) && st.paused) st.paused_end = t_last;
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  float w = static_cast<float>(st.window_s);
  if (ImGui::SliderFloat("window", &w, 0.5f, 60.f, "%.1f s", ImGuiSliderFlags_Logarithmic)) {
    st.window_s = std::clamp(static_cast<double>(w), 0.1, 600.0);
  }
  ImGui::SameLine();
  ImGui::Checkbox("auto y", &st.auto_y);
}

/// The y range: the state's, or (auto y) the visible samples' with 8 % room.
void yRange(std::span<const PlotSeries> series, double t0, PlotState& st, double& y0, double& y1) {
  y0 = st.y_min;
  y1 = st.y_max;
  if (st.auto_y) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& s : series) {
      if (!usable(s) || !s.visible) continue;
      for (int i = std::max(lowerBound(s, t0) - 1, 0); i < s.count; ++i) {
        const double v = std::clamp(s.value(s.user, i), -1e300, 1e300);  // NaN stays NaN
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!std::isfinite(lo)) {
      lo = -1;
      hi = 1;
    }
    const double pad = std::max((hi - lo) * 0.08, 1e-3);
    y0 = lo - pad;
    y1 = hi + pad;
    st.y_min = y0;
    st.y_max = y1;
  }
  fitRange(y0, y1);
}

/// The legend: the y label, then a swatch and a name per live series and one entry for the
/// reference run, flowed into rows across `width`. Lays out (draw false: returns the rows' height)
/// or draws from `at`.
float legend(ImDrawList* dl, std::span<const PlotSeries> series, const char* y_label, ImVec2 at,
             float width, bool draw, PlotRect* rect) {
  const float font = ImGui::GetFontSize(), lh = font + 2, gap = font * 0.8f;
  float x = at.x, y = at.y, right = at.x;
  auto place = [&](float w) {
    if (x > at.x && x + w > at.x + width) {
      x = at.x;
      y += lh;
    }
    const float x0 = x;
    x += w + gap;
    right = std::max(right, x0 + w);
    return x0;
  };
  if (y_label && *y_label) {
    const float x0 = place(ImGui::CalcTextSize(y_label).x);
    if (draw) dl->AddText(ImVec2(x0, y), kText, y_label);
  }
  bool ghosts = false;
  for (const auto& s : series) {
    if (s.ghost) {
      ghosts = true;
      continue;
    }
    const float x0 = place(font + 2 + ImGui::CalcTextSize(s.name).x);
    if (!draw) continue;
    dl->AddRectFilled(ImVec2(x0, y + 3), ImVec2(x0 + font - 4, y + font - 1), s.color);
    dl->AddText(ImVec2(x0 + font + 2, y), s.visible ? kText : IM_COL32(110, 110, 110, 255), s.name);
  }
  if (ghosts) {
    const float x0 = place(font + 2 + ImGui::CalcTextSize(kReference).x);
    if (draw) {
      const float ym = y + font * 0.5f;
      dl->AddLine(ImVec2(x0, ym), ImVec2(x0 + 4, ym), kText, 1.5f);
      dl->AddLine(ImVec2(x0 + 7, ym), ImVec2(x0 + font - 4, ym), kText, 1.5f);
      dl->AddText(ImVec2(x0 + font + 2, y), kText, kReference);
    }
  }
  const bool any = (y_label && *y_label) || !series.empty();
  const float h = any ? y + lh - at.y : 0.0f;
  if (rect) *rect = {at, ImVec2(right, at.y + h)};
  return h;
}

/// Grid lines and tick labels of both axes, the zero line and the frame.
void drawGrid(ImDrawList* dl, const Axes& ax) {
  const float font = ImGui::GetFontSize();
  const ImVec2 a = ax.a, b = ax.b;
  const double t0 = ax.t0, t1 = ax.t1, y0 = ax.y0, y1 = ax.y1;
  char buf[32];
  // Y ticks.
  const Ticks yt = axisTicks(y0, y1, std::max(2, static_cast<int>((b.y - a.y) / (font * 2.2f))));
  for (int k = 0; k < yt.count; ++k) {
    const double v = yt.value[static_cast<std::size_t>(k)];
    const float y = ax.Y(v);
    dl->AddLine(ImVec2(a.x, y), ImVec2(b.x, y), kGrid);
    formatTick(buf, sizeof buf, v, yt.step);
    const ImVec2 ts = ImGui::CalcTextSize(buf);
    dl->AddText(ImVec2(a.x - ts.x - 4, y - ts.y * 0.5f), kText, buf);
  }
  // Time ticks.
  const Ticks xt = axisTicks(t0, t1, std::max(2, static_cast<int>((b.x - a.x) / (font * 5))));
  for (int k = 0; k < xt.count; ++k) {
    const double t = xt.value[static_cast<std::size_t>(k)];
    const float x = ax.X(t);
    dl->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), kGrid);
    formatTick(buf, sizeof buf, t, xt.step);
    const ImVec2 ts = ImGui::CalcTextSize(buf);
    dl->AddText(ImVec2(x - ts.x * 0.5f, b.y + 2), kText, buf);
  }
  if (y0 < 0 && y1 > 0) dl->AddLine(ImVec2(a.x, ax.Y(0)), ImVec2(b.x, ax.Y(0)), kAxis);
  dl->AddRect(a, b, kAxis);
}

/// A polyline in dashes of `on` pixels with `off` pixel gaps (a reference run's line).
void dashedPolyline(ImDrawList* dl, const ImVector<ImVec2>& pts, ImU32 col, float thickness) {
  constexpr float on = 7, off = 4;
  float phase = 0;  // distance into the present dash period
  for (int i = 1; i < pts.Size; ++i) {
    ImVec2 p = pts[i - 1];
    const ImVec2 q = pts[i];
    float len = std::hypot(q.x - p.x, q.y - p.y);
    const float ux = len > 0 ? (q.x - p.x) / len : 0, uy = len > 0 ? (q.y - p.y) / len : 0;
    while (len > 0) {
      const bool drawing = phase < on;
      const float step = std::min(len, drawing ? on - phase : on + off - phase);
      const ImVec2 e(p.x + ux * step, p.y + uy * step);
      if (drawing) dl->AddLine(p, e, col, thickness);
      p = e;
      len -= step;
      phase = std::fmod(phase + step, on + off);
    }
  }
}

void strokeSeries(ImDrawList* dl, const PlotSeries& s, const ImVector<ImVec2>& pts, float width) {
  if (pts.Size < 2) return;
  if (s.ghost) {
    dashedPolyline(dl, pts, s.color, width);
  } else {
    dl->AddPolyline(pts.Data, pts.Size, s.color, ImDrawFlags_None, width);
  }
}

/// A held signal: horizontal runs joined by vertical edges where the value changes; a live trace
/// holds to now, a reference's ends where its run ended.
int drawStep(ImDrawList* dl, const PlotSeries& s, const Axes& ax, double t_last,
             ImVector<ImVec2>& pts) {
  pts.resize(0);
  double v_prev = 0;
  bool first = true;
  for (int i = std::max(lowerBound(s, ax.t0) - 1, 0); i < s.count; ++i) {
    const double t = s.time(s.user, i), v = s.value(s.user, i);
    if (!std::isfinite(v) || !std::isfinite(t)) continue;
    if (first || v != v_prev) {
      if (!first) pts.push_back(ImVec2(ax.X(t), ax.Y(v_prev)));
      pts.push_back(ImVec2(ax.X(t), ax.Y(v)));
      v_prev = v;
      first = false;
    }
    if (t > ax.t1) break;
  }
  if (!first) {
    const double t_end = s.ghost ? s.time(s.user, s.count - 1) : t_last;
    pts.push_back(ImVec2(ax.X(std::min(ax.t1, t_end)), ax.Y(v_prev)));
  }
  strokeSeries(dl, s, pts, 2.0f);
  return pts.Size;
}

/// A sampled signal: one min/max pair per pixel column keeps spikes (impacts) visible at any
/// density.
int drawMinMax(ImDrawList* dl, const PlotSeries& s, const Axes& ax, ImVector<ImVec2>& pts) {
  pts.resize(0);
  const int columns = std::max(1, static_cast<int>(ax.b.x - ax.a.x));
  int col = -1;
  double vmin = 0, vmax = 0, tcol = 0;
  bool min_first = true;
  auto flush = [&]() {
    if (col < 0) return;
    const float x = ax.X(tcol);
    const double first = min_first ? vmin : vmax, second = min_first ? vmax : vmin;
    pts.push_back(ImVec2(x, ax.Y(first)));
    if (vmin != vmax) pts.push_back(ImVec2(x, ax.Y(second)));
  };
  for (int i = std::max(lowerBound(s, ax.t0) - 1, 0); i < s.count; ++i) {
    const double t = s.time(s.user, i);
    const double v = s.value(s.user, i);
    if (!std::isfinite(v) || !std::isfinite(t)) continue;
    const int c = static_cast<int>(
        std::clamp(std::floor((t - ax.t0) / (ax.t1 - ax.t0) * columns), -1.0, columns + 1.0));
    if (c != col) {
      flush();
      col = c;
      vmin = vmax = v;
      tcol = t;
      min_first = true;
    } else {
      if (v < vmin) {
        vmin = v;
        min_first = false;
      }
      vmax = std::max(vmax, v);
    }
    if (t > ax.t1) break;
  }
  flush();
  simplifyPolyline(pts, kPolylineTolerance);
  strokeSeries(dl, s, pts, 1.5f);
  return pts.Size;
}

/// Markers: a vertical line per event in the window. Labels sit in lanes up from the bottom: each
/// goes into the lowest lane where it clears the labels already there, and a label with no lane
/// free (the lanes fill at most half the plot's height) is not drawn; its line is, and the hover
/// read-out names it. So no label ever overlaps another.
void drawMarkers(ImDrawList* dl, std::span<const PlotMarker> markers, const Axes& ax, bool labels,
                 PlotFrame& out) {
  const float lane_h = ImGui::GetFontSize() + 3;
  const int lanes = std::max(1, static_cast<int>((ax.b.y - ax.a.y) * 0.5f / lane_h));
  std::vector<float> lane_right(static_cast<std::size_t>(lanes), -1e9f);
  for (const PlotMarker& mk : markers) {
    if (!(mk.t >= ax.t0 && mk.t <= ax.t1)) continue;
    const float x = ax.X(mk.t);
    dl->AddLine(ImVec2(x, ax.a.y), ImVec2(x, ax.b.y), mk.color, 1.5f);
    if (!labels || !mk.label || !*mk.label) continue;
    const ImVec2 ts = ImGui::CalcTextSize(mk.label);
    const float lx = std::max(ax.a.x + 2, std::min(x + 3, ax.b.x - ts.x - 2));
    int lane = 0;
    while (lane < lanes && lane_right[static_cast<std::size_t>(lane)] + 4 > lx) ++lane;
    if (lane == lanes) {
      ++out.labels_hidden;
      continue;
    }
    lane_right[static_cast<std::size_t>(lane)] = lx + ts.x;
    const float ly = ax.b.y - lane_h * static_cast<float>(lane + 1);
    const PlotRect r{ImVec2(lx - 1, ly - 1), ImVec2(lx + ts.x + 1, ly + ts.y + 1)};
    dl->AddRectFilled(r.min, r.max, IM_COL32(10, 12, 16, 210));
    dl->AddText(ImVec2(lx, ly), mk.color, mk.label);
    out.labels.push_back(r);
  }
}

/// Hover read-out: a vertical line, the value of every series at the nearest sample, and the
/// markers within a few pixels.
void hoverReadout(ImDrawList* dl, std::span<const PlotSeries> series,
                  std::span<const PlotMarker> markers, const Axes& ax, PlotState& st) {
  const ImVec2 m = ImGui::GetIO().MousePos;
  if (!(m.x >= ax.a.x && m.x <= ax.b.x && m.y >= ax.a.y && m.y <= ax.b.y)) return;
  const double t = ax.t0 + (m.x - ax.a.x) / (ax.b.x - ax.a.x) * (ax.t1 - ax.t0);
  st.hovered = true;
  st.hover_t = t;
  dl->AddLine(ImVec2(m.x, ax.a.y), ImVec2(m.x, ax.b.y), IM_COL32(255, 255, 255, 160));
  ImGui::BeginTooltip();
  ImGui::Text("t = %.3f s", t);
  for (const auto& s : series) {
    if (!usable(s) || !s.visible) continue;
    int i = std::clamp(lowerBound(s, t), 0, s.count - 1);
    if (i > 0 && std::abs(s.time(s.user, i - 1) - t) < std::abs(s.time(s.user, i) - t)) --i;
    const double v = s.value(s.user, i);
    dl->AddCircleFilled(ImVec2(ax.X(s.time(s.user, i)), ax.Y(v)), 3.f, s.color);
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(s.color), "%s: %.4g", s.name, v);
  }
  for (const PlotMarker& mk : markers)
    if (mk.label && *mk.label && std::abs(ax.X(mk.t) - m.x) <= 4)
      ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(mk.color), "%s at %.3f s", mk.label, mk.t);
  ImGui::EndTooltip();
}

}  // namespace

PlotFrame scrollPlot(const char* id, std::span<const PlotSeries> series, PlotState& st, ImVec2 size,
                     const char* y_label, bool show_toolbar, std::span<const PlotMarker> markers,
                     bool marker_labels) {
  PlotFrame out;
  ImGui::PushID(id);
  const double t_last = lastTime(series);
  if (show_toolbar) toolbar(st, t_last);
  Axes ax;
  ax.t1 = st.paused ? st.paused_end : t_last;
  ax.t0 = ax.t1 - st.window_s;
  fitRange(ax.t0, ax.t1);

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = std::max(avail.x + size.x, 50.f);
  if (size.y <= 0) size.y = std::max(avail.y + size.y, 50.f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##plot", size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();

  const float font = ImGui::GetFontSize();
  const float left = font * 4.0f, bottom = font * 1.6f, right = font * 0.6f;
  // The legend takes the rows it needs above the data area.
  const ImVec2 legend_at(origin.x + 2, origin.y + 1);
  const float legend_w = size.x - right - 2;
  const float top = legend(dl, series, y_label, legend_at, legend_w, false, nullptr) + 3;
  ax.a = ImVec2(origin.x + left, origin.y + top);
  ax.b = ImVec2(origin.x + size.x - right, origin.y + size.y - bottom);
  out.min = ax.a;
  out.max = ax.b;
  out.t0 = ax.t0;
  out.t1 = ax.t1;
  if (ax.b.x - ax.a.x < 10 || ax.b.y - ax.a.y < 10) {
    ImGui::PopID();
    return out;
  }
  yRange(series, ax.t0, st, ax.y0, ax.y1);
  out.y0 = ax.y0;
  out.y1 = ax.y1;

  dl->AddRectFilled(ax.a, ax.b, kBg);
  drawGrid(dl, ax);
  legend(dl, series, y_label, legend_at, legend_w, true, &out.legend);
  dl->PushClipRect(ax.a, ax.b, true);
  ImVector<ImVec2> pts;
  for (const auto& s : series) {
    if (!usable(s) || !s.visible) continue;
    out.points_drawn += s.step ? drawStep(dl, s, ax, t_last, pts) : drawMinMax(dl, s, ax, pts);
  }
  drawMarkers(dl, markers, ax, marker_labels, out);
  dl->PopClipRect();

  st.hovered = false;
  if (hovered) hoverReadout(dl, series, markers, ax, st);
  ImGui::PopID();
  return out;
}

}  // namespace forcelab::ui
