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

namespace {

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

}  // namespace

PlotFrame scrollPlot(const char* id, std::span<const PlotSeries> series, PlotState& st, ImVec2 size,
                     const char* y_label, bool toolbar, std::span<const PlotMarker> markers,
                     bool marker_labels) {
  PlotFrame out;
  ImGui::PushID(id);
  // Latest time over all series.
  double t_last = -std::numeric_limits<double>::infinity();
  for (const auto& s : series) {
    if (usable(s) && !s.ghost) t_last = std::max(t_last, s.time(s.user, s.count - 1));
  }
  if (!std::isfinite(t_last)) {
    // Only a reference run: show its end.
    for (const auto& s : series)
      if (usable(s)) t_last = std::max(t_last, s.time(s.user, s.count - 1));
  }
  if (!std::isfinite(t_last)) t_last = 0;

  if (toolbar) {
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
  double t1 = st.paused ? st.paused_end : t_last;
  double t0 = t1 - st.window_s;
  fitRange(t0, t1);

  ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = std::max(avail.x + size.x, 50.f);
  if (size.y <= 0) size.y = std::max(avail.y + size.y, 50.f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##plot", size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();

  const float font = ImGui::GetFontSize();
  const float left = font * 4.0f, bottom = font * 1.6f, right = font * 0.6f;
  const float top = (y_label && *y_label) ? font * 1.3f : font * 0.4f;
  const ImVec2 a(origin.x + left, origin.y + top);
  const ImVec2 b(origin.x + size.x - right, origin.y + size.y - bottom);
  out.min = a;
  out.max = b;
  out.t0 = t0;
  out.t1 = t1;
  if (b.x - a.x < 10 || b.y - a.y < 10) {
    ImGui::PopID();
    return out;
  }

  // Y range over the visible samples.
  double y0 = st.y_min, y1 = st.y_max;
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
  out.y0 = y0;
  out.y1 = y1;
  // Pixels of a value far outside the range are clipped to a band around the plot (finite, so the
  // clip rectangle cuts the line where it leaves), never inf or NaN.
  auto px = [](double p) { return static_cast<float>(std::clamp(p, -1e7, 1e7)); };
  auto X = [&](double t) { return px(a.x + (t - t0) / (t1 - t0) * (b.x - a.x)); };
  auto Y = [&](double v) { return px(b.y - (v - y0) / (y1 - y0) * (b.y - a.y)); };

  const ImU32 bg = IM_COL32(22, 24, 28, 255), grid = IM_COL32(70, 74, 84, 255),
              axis = IM_COL32(160, 164, 175, 255), text = IM_COL32(200, 204, 214, 255);
  dl->AddRectFilled(a, b, bg);
  char buf[32];
  // Y ticks.
  const Ticks yt = axisTicks(y0, y1, std::max(2, static_cast<int>((b.y - a.y) / (font * 2.2f))));
  for (int k = 0; k < yt.count; ++k) {
    const double v = yt.value[static_cast<std::size_t>(k)];
    const float y = Y(v);
    dl->AddLine(ImVec2(a.x, y), ImVec2(b.x, y), grid);
    formatTick(buf, sizeof buf, v, yt.step);
    const ImVec2 ts = ImGui::CalcTextSize(buf);
    dl->AddText(ImVec2(a.x - ts.x - 4, y - ts.y * 0.5f), text, buf);
  }
  // Time ticks.
  const Ticks xt = axisTicks(t0, t1, std::max(2, static_cast<int>((b.x - a.x) / (font * 5))));
  for (int k = 0; k < xt.count; ++k) {
    const double t = xt.value[static_cast<std::size_t>(k)];
    const float x = X(t);
    dl->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), grid);
    formatTick(buf, sizeof buf, t, xt.step);
    const ImVec2 ts = ImGui::CalcTextSize(buf);
    dl->AddText(ImVec2(x - ts.x * 0.5f, b.y + 2), text, buf);
  }
  if (y0 < 0 && y1 > 0) dl->AddLine(ImVec2(a.x, Y(0)), ImVec2(b.x, Y(0)), axis);
  dl->AddRect(a, b, axis);
  if (y_label && *y_label) dl->AddText(ImVec2(origin.x + 2, origin.y), text, y_label);

  // Series: one min/max pair per pixel column keeps spikes (impacts) visible at any density.
  dl->PushClipRect(a, b, true);
  const int columns = std::max(1, static_cast<int>(b.x - a.x));
  ImVector<ImVec2> pts;
  for (const auto& s : series) {
    if (!usable(s) || !s.visible) continue;
    pts.resize(0);
    const int i0 = std::max(lowerBound(s, t0) - 1, 0);
    if (s.step) {
      // A held signal: horizontal runs joined by vertical edges where the value changes.
      double v_prev = 0;
      bool first = true;
      for (int i = i0; i < s.count; ++i) {
        const double t = s.time(s.user, i), v = s.value(s.user, i);
        if (!std::isfinite(v) || !std::isfinite(t)) continue;
        if (first || v != v_prev) {
          if (!first) pts.push_back(ImVec2(X(t), Y(v_prev)));
          pts.push_back(ImVec2(X(t), Y(v)));
          v_prev = v;
          first = false;
        }
        if (t > t1) break;
      }
      if (!first) {
        // A live trace holds to now; a reference's ends where its run ended.
        const double t_end = s.ghost ? s.time(s.user, s.count - 1) : t_last;
        pts.push_back(ImVec2(X(std::min(t1, t_end)), Y(v_prev)));
      }
      if (pts.Size >= 2)
        dl->AddPolyline(pts.Data, pts.Size, s.color, ImDrawFlags_None, s.ghost ? 1.5f : 2.0f);
      out.points_drawn += pts.Size;
      continue;
    }
    int col = -1;
    double vmin = 0, vmax = 0, tcol = 0;
    bool min_first = true;
    auto flush = [&]() {
      if (col < 0) return;
      const float x = X(tcol);
      if (vmin == vmax) {
        pts.push_back(ImVec2(x, Y(vmin)));
      } else if (min_first) {
        pts.push_back(ImVec2(x, Y(vmin)));
        pts.push_back(ImVec2(x, Y(vmax)));
      } else {
        pts.push_back(ImVec2(x, Y(vmax)));
        pts.push_back(ImVec2(x, Y(vmin)));
      }
    };
    for (int i = i0; i < s.count; ++i) {
      const double t = s.time(s.user, i);
      const double v = s.value(s.user, i);
      if (!std::isfinite(v) || !std::isfinite(t)) continue;
      const int c = static_cast<int>(
          std::clamp(std::floor((t - t0) / (t1 - t0) * columns), -1.0, columns + 1.0));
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
      if (t > t1) break;
    }
    flush();
    if (pts.Size >= 2)
      dl->AddPolyline(pts.Data, pts.Size, s.color, ImDrawFlags_None, s.ghost ? 1.0f : 1.5f);
    out.points_drawn += pts.Size;
  }
  // Markers: a vertical line per event in the window, labelled at the bottom; a label that
  // would overlap the previous one goes one row up.
  float prev_right = -1e9f;
  int row = 0;
  for (const PlotMarker& mk : markers) {
    if (!(mk.t >= t0 && mk.t <= t1)) continue;
    const float x = X(mk.t);
    dl->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), mk.color, 1.5f);
    if (marker_labels && mk.label && *mk.label) {
      const ImVec2 ts = ImGui::CalcTextSize(mk.label);
      const float lx = std::min(x + 3, b.x - ts.x - 2);
      row = lx < prev_right + 4 ? (row + 1) % 3 : 0;
      prev_right = std::max(prev_right, lx + ts.x);
      if (row == 0) prev_right = lx + ts.x;
      const float ly = b.y - (ts.y + 2) * static_cast<float>(row + 1);
      dl->AddRectFilled(ImVec2(lx - 1, ly - 1), ImVec2(lx + ts.x + 1, ly + ts.y + 1),
                        IM_COL32(10, 12, 16, 190));
      dl->AddText(ImVec2(lx, ly), mk.color, mk.label);
    }
  }
  dl->PopClipRect();

  // Legend, top-left inside the data area.
  {
    float x = a.x + 6, y = a.y + 4;
    constexpr const char* kReference = "reference (dim)";
    float w = 0;
    int n = 0;
    bool ghosts = false;
    for (const auto& s : series) {
      if (s.ghost) {
        ghosts = true;
        continue;
      }
      w = std::max(w, ImGui::CalcTextSize(s.name).x);
      ++n;
    }
    if (ghosts) {
      w = std::max(w, ImGui::CalcTextSize(kReference).x);
      ++n;
    }
    const float lh = font + 2;
    dl->AddRectFilled(ImVec2(x - 3, y - 2),
                      ImVec2(x + w + font + 10, y + lh * static_cast<float>(n) + 2),
                      IM_COL32(10, 12, 16, 200), 3.f);
    for (const auto& s : series) {
      if (s.ghost) continue;
      dl->AddRectFilled(ImVec2(x, y + 3), ImVec2(x + font - 4, y + font - 1), s.color);
      dl->AddText(ImVec2(x + font + 2, y), s.visible ? text : IM_COL32(110, 110, 110, 255), s.name);
      y += lh;
    }
    if (ghosts) {
      const float ym = y + font * 0.5f;
      dl->AddLine(ImVec2(x, ym), ImVec2(x + font - 4, ym), IM_COL32(200, 204, 214, 110), 1.0f);
      dl->AddText(ImVec2(x + font + 2, y), IM_COL32(150, 150, 150, 255), kReference);
    }
  }

  // Hover read-out: vertical line and the value of every series at the nearest sample.
  st.hovered = false;
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= a.x && m.x <= b.x && m.y >= a.y && m.y <= b.y) {
      const double t = t0 + (m.x - a.x) / (b.x - a.x) * (t1 - t0);
      st.hovered = true;
      st.hover_t = t;
      dl->AddLine(ImVec2(m.x, a.y), ImVec2(m.x, b.y), IM_COL32(255, 255, 255, 160));
      ImGui::BeginTooltip();
      ImGui::Text("t = %.3f s", t);
      for (const auto& s : series) {
        if (!usable(s) || !s.visible) continue;
        int i = std::clamp(lowerBound(s, t), 0, s.count - 1);
        if (i > 0 && std::abs(s.time(s.user, i - 1) - t) < std::abs(s.time(s.user, i) - t)) --i;
        const double v = s.value(s.user, i);
        dl->AddCircleFilled(ImVec2(X(s.time(s.user, i)), Y(v)), 3.f, s.color);
        ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(s.color), "%s: %.4g", s.name, v);
      }
      ImGui::EndTooltip();
    }
  }
  ImGui::PopID();
  return out;
}

}  // namespace forcelab::ui
