#include "ui/charts.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "ui/plot.hpp"

namespace forcelab::ui {

namespace {

ImU32 scale(ImU32 c, double k, double toward = 0) {
  auto ch = [&](int shift) {
    const double v = static_cast<double>((c >> shift) & 0xFF);
    return static_cast<int>(std::lround(std::clamp(toward + (v - toward) * k, 0.0, 255.0)));
  };
  return IM_COL32(ch(IM_COL32_R_SHIFT), ch(IM_COL32_G_SHIFT), ch(IM_COL32_B_SHIFT), 255);
}

/// A series of one float signal over time, for scrollPlot's accessors.
struct SpanSeries {
  std::span<const double> t;
  std::span<const float> v;
};
double spanTime(const void* u, int i) {
  return static_cast<const SpanSeries*>(u)->t[static_cast<std::size_t>(i)];
}
double spanValue(const void* u, int i) {
  return static_cast<const SpanSeries*>(u)->v[static_cast<std::size_t>(i)];
}

const ImU32 kText = IM_COL32(200, 204, 214, 255);
const ImU32 kAxis = IM_COL32(160, 164, 175, 255);

void beginFullWindow(const char* name) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::Begin(name, nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

ImU32 runColor(int i) {
  static constexpr std::array<ImU32, 8> kPalette = {
      IM_COL32(255, 140, 0, 255), IM_COL32(0, 190, 255, 255),  IM_COL32(235, 60, 200, 255),
      IM_COL32(90, 220, 60, 255), IM_COL32(250, 230, 40, 255), IM_COL32(150, 110, 255, 255),
      IM_COL32(255, 80, 80, 255), IM_COL32(40, 230, 190, 255)};
  if (i >= 0 && i < 8) return kPalette[static_cast<std::size_t>(i)];
  const int k = std::max(i, 0) - 8;
  // Hues by the golden angle (each new one falls in the largest gap left), offset from the
  // palette's; saturation and brightness alternate so that neighbours in hue still differ.
  const double h = std::fmod(0.07 + 0.6180339887498949 * k, 1.0);
  const float s = k % 2 == 0 ? 0.85f : 0.55f, v = (k / 2) % 2 == 0 ? 1.0f : 0.78f;
  float r = 0, g = 0, b = 0;
  ImGui::ColorConvertHSVtoRGB(static_cast<float>(h), s, v, r, g, b);
  return IM_COL32(static_cast<int>(r * 255 + 0.5f), static_cast<int>(g * 255 + 0.5f),
                  static_cast<int>(b * 255 + 0.5f), 255);
}
ImU32 mezColor(ImU32 run) { return scale(run, 0.5); }
ImU32 refColor(ImU32 run) { return scale(run, 0.45, 255); }

void drawCompare(const CompareFigure& f) {
  beginFullWindow("##compare");
  ImGui::TextUnformatted(f.title.c_str());
  ImGui::TextColored(ImVec4(0.6f, 0.62f, 0.68f, 1),
                     "per run: TrueForc (bright), MezForc (dark), RefForc (light), N");
  const float font = ImGui::GetFontSize();
  const int blocks = std::max(1, f.table_blocks);
  const std::size_t per_block =
      (f.rows.size() + static_cast<std::size_t>(blocks) - 1) / static_cast<std::size_t>(blocks);
  const float table_h =
      (static_cast<float>(per_block) + 1.5f) * (font + ImGui::GetStyle().CellPadding.y * 2 + 1);
  const float avail = ImGui::GetContentRegionAvail().y - table_h - font;
  const float plot_h =
      std::max(120.f, avail / static_cast<float>(std::max<size_t>(1, f.plots.size())));
  for (std::size_t p = 0; p < f.plots.size(); ++p) {
    const ComparePlot& plot = f.plots[p];
    std::vector<SpanSeries> data;
    std::vector<std::string> names;
    data.reserve(plot.traces.size() * 3);
    names.reserve(plot.traces.size() * 3);
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
    for (const auto& tr : plot.traces) {
      if (tr.t.empty()) continue;
      t0 = std::min(t0, tr.t.front());
      t1 = std::max(t1, tr.t.back());
    }
    std::vector<PlotSeries> series;
    // Drawn in this order: references first, then measured, then the true force on top.
    for (int kind = 0; kind < 3; ++kind) {
      for (const auto& tr : plot.traces) {
        const std::span<const float> v = kind == 0 ? tr.ref : kind == 1 ? tr.mez : tr.tru;
        const std::size_t n = std::min(tr.t.size(), v.size());
        data.push_back(SpanSeries{tr.t.first(n), v.first(n)});
        names.push_back(tr.label + (kind == 0 ? " RefForc" : kind == 1 ? " MezForc" : " TrueForc"));
      }
    }
    std::size_t k = 0;
    for (int kind = 0; kind < 3; ++kind) {
      for (const auto& tr : plot.traces) {
        PlotSeries s;
        s.name = names[k].c_str();
        s.color = kind == 0 ? refColor(tr.color) : kind == 1 ? mezColor(tr.color) : tr.color;
        s.count = static_cast<int>(data[k].t.size());
        s.user = &data[k];
        s.time = spanTime;
        s.value = spanValue;
        series.push_back(s);
        ++k;
      }
    }
    PlotState st;
    if (std::isfinite(t0) && t1 > t0) {
      st.window_s = t1 - t0;
      st.paused = true;
      st.paused_end = t1;
    }
    scrollPlot(("##cmp" + std::to_string(p)).c_str(), series, st, ImVec2(-1, plot_h),
               plot.title.c_str(), /*toolbar=*/false);
  }
  // The table: its rows in `blocks` groups of the columns side by side (block b holds rows
  // b * per_block ...), within ImGui's 64 columns a table.
  const std::size_t nc = f.columns.size();
  if (nc > 0 && nc * static_cast<std::size_t>(blocks) <= 64 &&
      ImGui::BeginTable(
          "##metrics", static_cast<int>(nc) * blocks,
          ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    for (int b = 0; b < blocks; ++b)
      for (const auto& c : f.columns) ImGui::TableSetupColumn(c.c_str());
    ImGui::TableHeadersRow();
    for (std::size_t k = 0; k < per_block; ++k) {
      ImGui::TableNextRow();
      for (int b = 0; b < blocks; ++b) {
        const std::size_t r = static_cast<std::size_t>(b) * per_block + k;
        if (r >= f.rows.size()) break;
        for (std::size_t c = 0; c < f.rows[r].size() && c < nc; ++c) {
          ImGui::TableSetColumnIndex(static_cast<int>(static_cast<std::size_t>(b) * nc + c));
          if (c == 0 && r < f.row_colors.size())
            ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(f.row_colors[r]), "%s",
                               f.rows[r][c].c_str());
          else
            ImGui::TextUnformatted(f.rows[r][c].c_str());
        }
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

ImU32 shadedCell(ImU32 base, double fraction) {
  if (!std::isfinite(fraction)) fraction = 1;
  return scale(base, 1.0 - 0.7 * std::clamp(fraction, 0.0, 1.0));
}

double shadeScale(std::span<const double> shade) {
  std::vector<double> v;
  for (double x : shade)
    if (std::isfinite(x)) v.push_back(std::abs(x));
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(
      std::floor(kShadePercentile * static_cast<double>(v.size() - 1)))];
}

double cellPosition(std::span<const double> values, bool log, double v) {
  const std::size_t n = values.size();
  if (n == 0) return 0;
  if (n == 1) return v == values[0] ? 0 : std::numeric_limits<double>::quiet_NaN();
  auto tr = [&](double x) { return log ? (x > 0 ? std::log(x) : -1e300) : x; };
  const double tv = tr(v);
  std::size_t i = 0;
  while (i + 2 < n && tv > tr(values[i + 1])) ++i;
  const double a = tr(values[i]), b = tr(values[i + 1]);
  if (!(b != a)) return static_cast<double>(i);
  return static_cast<double>(i) + (tv - a) / (b - a);
}

double cellValue(std::span<const double> values, bool log, double pos) {
  const std::size_t n = values.size();
  if (n == 0) return 0;
  if (n == 1) return values[0];
  const auto i =
      static_cast<std::size_t>(std::clamp(std::floor(pos), 0.0, static_cast<double>(n - 2)));
  auto tr = [&](double x) { return log ? std::log(x) : x; };
  const double a = tr(values[i]), b = tr(values[i + 1]);
  const double x = a + (pos - static_cast<double>(i)) * (b - a);
  return log ? std::exp(x) : x;
}

MapHit drawMap(const char* id, const MapFigure& f, ImVec2 size) {
  MapHit hit;
  ImGui::PushID(id);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = std::max(avail.x + size.x, 100.f);
  if (size.y <= 0) size.y = std::max(avail.y + size.y, 100.f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##map", size);
  const bool hovered = ImGui::IsItemHovered();
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize();

  // Layout: y label and ticks on the left, x ticks and label below, legend and colour bar right.
  float tick_w = 0;
  for (const auto& t : f.y_ticks) tick_w = std::max(tick_w, ImGui::CalcTextSize(t.c_str()).x);
  float legend_w = ImGui::CalcTextSize(f.shade_label.c_str()).x;
  for (const auto& c : f.classes)
    legend_w = std::max(legend_w, ImGui::CalcTextSize(c.first.c_str()).x + font * 1.6f);
  if (f.line)
    legend_w = std::max(legend_w, ImGui::CalcTextSize(f.line->label.c_str()).x + font * 1.6f);
  legend_w = std::max(legend_w, font * 8) + font;
  const float title_h = f.title.empty() ? 0.f : font * 1.5f;
  const ImVec2 a(origin.x + font * 2.2f + tick_w + 6, origin.y + title_h + font * 1.6f);
  const ImVec2 b(origin.x + size.x - legend_w - font, origin.y + size.y - font * 3.4f);
  hit.cells_min = a;
  hit.cells_max = b;
  const int nx = f.columns(), ny = f.rows();
  if (nx <= 0 || ny <= 0 || b.x - a.x < 10 || b.y - a.y < 10) {
    ImGui::PopID();
    return hit;
  }
  const float cw = (b.x - a.x) / static_cast<float>(nx), ch = (b.y - a.y) / static_cast<float>(ny);
  if (!f.title.empty()) dl->AddText(ImVec2(a.x, origin.y + 2), kText, f.title.c_str());

  // Cells, shaded by the magnitude relative to the largest.
  const double vmax = shadeScale(f.shade);
  for (int r = 0; r < ny; ++r) {
    for (int c = 0; c < nx; ++c) {
      const std::size_t i = static_cast<std::size_t>(r * nx + c);
      const int k = i < f.cls.size() ? f.cls[i] : -1;
      const ImVec2 p0(a.x + static_cast<float>(c) * cw, b.y - static_cast<float>(r + 1) * ch);
      const ImVec2 p1(p0.x + cw, p0.y + ch);
      if (k < 0 || k >= static_cast<int>(f.classes.size())) {
        dl->AddRectFilled(p0, p1, IM_COL32(22, 24, 28, 255));
        continue;
      }
      const double v = i < f.shade.size() ? f.shade[i] : std::numeric_limits<double>::quiet_NaN();
      const double frac = !std::isfinite(v) ? std::numeric_limits<double>::quiet_NaN()
                          : vmax > 0        ? std::min(std::abs(v) / vmax, 1.0)
                                            : 0.0;
      dl->AddRectFilled(p0, p1, shadedCell(f.classes[static_cast<std::size_t>(k)].second, frac));
      if (!std::isfinite(v))  // no value of the metric: a cross over the darkest shade
        dl->AddLine(p0, p1, IM_COL32(0, 0, 0, 160), 1.0f);
    }
  }
  // Grid lines between cells and the frame.
  for (int c = 1; c < nx; ++c)
    dl->AddLine(ImVec2(a.x + static_cast<float>(c) * cw, a.y),
                ImVec2(a.x + static_cast<float>(c) * cw, b.y), IM_COL32(20, 20, 24, 255));
  for (int r = 1; r < ny; ++r)
    dl->AddLine(ImVec2(a.x, a.y + static_cast<float>(r) * ch),
                ImVec2(b.x, a.y + static_cast<float>(r) * ch), IM_COL32(20, 20, 24, 255));
  dl->AddRect(a, b, kAxis);

  // Ticks: every cell's value, thinned so labels do not overlap.
  float xw = 0;
  for (const auto& t : f.x_ticks) xw = std::max(xw, ImGui::CalcTextSize(t.c_str()).x);
  const int xstep = std::max(1, static_cast<int>(std::ceil((xw + font) / cw)));
  for (int c = 0; c < nx; c += xstep) {
    const float x = a.x + (static_cast<float>(c) + 0.5f) * cw;
    dl->AddLine(ImVec2(x, b.y), ImVec2(x, b.y + 4), kAxis);
    const ImVec2 ts = ImGui::CalcTextSize(f.x_ticks[static_cast<std::size_t>(c)].c_str());
    dl->AddText(ImVec2(x - ts.x * 0.5f, b.y + 5), kText,
                f.x_ticks[static_cast<std::size_t>(c)].c_str());
  }
  const int ystep = std::max(1, static_cast<int>(std::ceil((font + 2) / ch)));
  for (int r = 0; r < ny; r += ystep) {
    const float y = b.y - (static_cast<float>(r) + 0.5f) * ch;
    dl->AddLine(ImVec2(a.x - 4, y), ImVec2(a.x, y), kAxis);
    const ImVec2 ts = ImGui::CalcTextSize(f.y_ticks[static_cast<std::size_t>(r)].c_str());
    dl->AddText(ImVec2(a.x - 6 - ts.x, y - ts.y * 0.5f), kText,
                f.y_ticks[static_cast<std::size_t>(r)].c_str());
  }
  // Axis labels: x below the ticks, y rotated is not in ImGui 1.86: written above the axis.
  {
    const ImVec2 ts = ImGui::CalcTextSize(f.x_label.c_str());
    dl->AddText(ImVec2(0.5f * (a.x + b.x) - ts.x * 0.5f, b.y + font * 1.8f), kText,
                f.x_label.c_str());
    dl->AddText(ImVec2(origin.x + 2, a.y - font * 1.3f), kText, f.y_label.c_str());
  }

  // The boundary line y = slope x + intercept, through the cells' value mapping.
  if (f.line && f.x_values.size() == static_cast<std::size_t>(nx) &&
      f.y_values.size() == static_cast<std::size_t>(ny)) {
    dl->PushClipRect(a, b, true);
    std::vector<ImVec2> pts;
    for (float px = a.x; px <= b.x; px += 1.0f) {
      const double pos = (px - a.x) / cw - 0.5;
      const double x = cellValue(f.x_values, f.x_log, pos);
      const double y = f.line->slope * x + f.line->intercept;
      const double ypos = cellPosition(f.y_values, f.y_log, y);
      if (!std::isfinite(ypos)) continue;
      pts.emplace_back(px, static_cast<float>(b.y - (ypos + 0.5) * ch));
    }
    if (pts.size() >= 2)
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), kBoundaryColor, ImDrawFlags_None,
                      2.5f);
    dl->PopClipRect();
  }

  // Legend (classes, the boundary line) and colour bar (the shade's magnitude) on the right.
  float lx = b.x + font, ly = a.y;
  for (const auto& [name, color] : f.classes) {
    dl->AddRectFilled(ImVec2(lx, ly + 2), ImVec2(lx + font, ly + font), color);
    dl->AddText(ImVec2(lx + font * 1.4f, ly), kText, name.c_str());
    ly += font + 4;
  }
  if (f.line) {
    dl->AddLine(ImVec2(lx, ly + font * 0.5f), ImVec2(lx + font, ly + font * 0.5f), kBoundaryColor,
                2.5f);
    dl->AddText(ImVec2(lx + font * 1.4f, ly), kText, f.line->label.c_str());
    ly += font + 4;
  }
  ly += font;
  dl->AddText(ImVec2(lx, ly), kText, f.shade_label.c_str());
  ly += font * 2;
  const float bar_h = std::max(40.f, b.y - ly - font);
  const ImVec2 g0(lx, ly), g1(lx + font * 1.2f, ly + bar_h);
  const int steps = 48;
  for (int s = 0; s < steps; ++s) {
    const float y0 = g1.y - bar_h * static_cast<float>(s + 1) / steps;
    const float y1 = g1.y - bar_h * static_cast<float>(s) / steps;
    const double frac = (s + 0.5) / steps;
    dl->AddRectFilled(ImVec2(g0.x, y0), ImVec2(g1.x, y1 + 1),
                      shadedCell(IM_COL32(230, 230, 230, 255), frac));
  }
  dl->AddRect(g0, g1, kAxis);
  for (int s = 0; s <= 4; ++s) {
    const float y = g1.y - bar_h * static_cast<float>(s) / 4;
    dl->AddLine(ImVec2(g1.x, y), ImVec2(g1.x + 4, y), kAxis);
    const std::string label = (s == 4 ? ">= " : "") + fmt(vmax * s / 4);
    dl->AddText(ImVec2(g1.x + 6, y - font * 0.5f), kText, label.c_str());
  }

  // The cell under the mouse.
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= a.x && m.x < b.x && m.y >= a.y && m.y < b.y) {
      hit.hovered = true;
      hit.clicked = clicked;
      hit.col = std::clamp(static_cast<int>((m.x - a.x) / cw), 0, nx - 1);
      hit.row = std::clamp(static_cast<int>((b.y - m.y) / ch), 0, ny - 1);
      const ImVec2 p0(a.x + static_cast<float>(hit.col) * cw,
                      b.y - static_cast<float>(hit.row + 1) * ch);
      dl->AddRect(p0, ImVec2(p0.x + cw, p0.y + ch), IM_COL32(255, 255, 255, 255), 0, 0, 2.0f);
    }
  }
  ImGui::PopID();
  return hit;
}

MapHit drawMapWindow(const MapFigure& f) {
  beginFullWindow("##map");
  const MapHit h = drawMap("map", f, ImVec2(-1, -1));
  ImGui::End();
  return h;
}

}  // namespace forcelab::ui
