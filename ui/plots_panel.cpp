// The Plots panel: the paper's signals of one task axis over a scrolling time window (forces with
// the SHybrid trace under them, Fdot, motion, the law's internals), the reference run dashed under
// the live lines, and the session's events as markers. Tall enough, the force plot takes a row of
// its own above the other three.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "ui/panels.hpp"
#include "ui/widgets.hpp"

namespace forcelab::ui {

namespace {

constexpr const char* kAxisNames[control::kAxes] = {"x", "y", "z", "rx", "ry", "rz"};
/// Above this plot area's height (in lines of text) the force plot gets a row of its own.
constexpr float kTwoRowLines = 24;

/// A live signal of one axis: a member of the telemetry samples.
struct SeriesSource {
  const SampleRing* ring;
  int axis;
  control::Vec6 TelemetrySample::*field;
};
double sampleTime(const void* u, int i) {
  return (*static_cast<const SeriesSource*>(u)->ring)[i].t;
}
double sampleValue(const void* u, int i) {
  const auto* s = static_cast<const SeriesSource*>(u);
  return ((*s->ring)[i].*(s->field))[s->axis];
}
/// SHybrid of one axis (1: force controlled), or the k-th internal of the running law.
double modeValue(const void* u, int i) {
  const auto* s = static_cast<const SeriesSource*>(u);
  return (*s->ring)[i].mode.force(s->axis) ? 1.0 : 0.0;
}
double internalValue(const void* u, int i) {
  const auto* s = static_cast<const SeriesSource*>(u);
  return (*s->ring)[i].internals[static_cast<std::size_t>(s->axis)];
}

/// One column of the reference run (or its SHybrid bits of one axis).
struct GhostSource {
  const ReferenceRun* run;
  const std::vector<float>* column;
  int axis = 0;
};
double ghostTime(const void* u, int i) {
  return static_cast<const GhostSource*>(u)->run->t[static_cast<std::size_t>(i)];
}
double ghostValue(const void* u, int i) {
  return (*static_cast<const GhostSource*>(u)->column)[static_cast<std::size_t>(i)];
}
double ghostMode(const void* u, int i) {
  const auto* g = static_cast<const GhostSource*>(u);
  return (g->run->shybrid[static_cast<std::size_t>(i)] >> g->axis) & 1u ? 1.0 : 0.0;
}

PlotSeries live(const char* name, ImU32 c, const SeriesSource& s, int n,
                double (*value)(const void*, int) = sampleValue) {
  PlotSeries p;
  p.name = name;
  p.color = c;
  p.count = n;
  p.user = &s;
  p.time = sampleTime;
  p.value = value;
  return p;
}
PlotSeries ghost(const char* name, ImU32 c, const GhostSource& g,
                 double (*value)(const void*, int) = ghostValue) {
  PlotSeries p;
  p.name = name;
  p.color = ghostOf(c);
  p.count = g.run ? g.run->size() : 0;
  p.user = &g;
  p.time = ghostTime;
  p.value = value;
  p.ghost = true;
  return p;
}

/// Every series source of the plotted axis (the series point into it: keep it alive while they
/// are drawn).
struct Sources {
  SeriesSource ref, mez, filt, tru, fdot, vel, pos, mode;
  std::array<SeriesSource, 4> internals;
  GhostSource g_ref, g_mez, g_filt, g_tru, g_fdot, g_vel, g_pos, g_mode;
  Sources(const UiModel& m, int ax) {
    const SampleRing* h = &m.history;
    ref = {h, ax, &TelemetrySample::ref_force};
    mez = {h, ax, &TelemetrySample::mez_force};
    filt = {h, ax, &TelemetrySample::filter_force};
    tru = {h, ax, &TelemetrySample::true_force};
    fdot = {h, ax, &TelemetrySample::fdot};
    vel = {h, ax, &TelemetrySample::mez_xvel};
    pos = {h, ax, &TelemetrySample::mez_p};
    mode = {h, ax, nullptr};
    for (int k = 0; k < 4; ++k) internals[static_cast<std::size_t>(k)] = {h, k, nullptr};
    const ReferenceRun* rr = m.reference ? &*m.reference : nullptr;
    const auto a = static_cast<std::size_t>(ax);
    auto col = [&](const std::array<std::vector<float>, 6>& c) {
      return GhostSource{rr, rr ? &c[a] : nullptr, ax};
    };
    if (rr) {
      g_ref = col(rr->ref), g_mez = col(rr->mez), g_filt = col(rr->filt), g_tru = col(rr->tru);
      g_fdot = col(rr->fdot), g_vel = col(rr->xvel), g_pos = col(rr->pos);
    }
    g_mode = {rr, nullptr, ax};
  }
};

/// The series of each plot, the reference's first (drawn under the live lines).
struct PlotSets {
  std::vector<PlotSeries> forces, fdot, motion, modes, internals;
};
PlotSets plotSets(const UiModel& m, const Sources& s) {
  PlotSets p;
  const int n = m.history.size();
  if (m.reference) {
    p.forces = {ghost("RefForc (reference)", kColRefForc, s.g_ref),
                ghost("MezForc (reference)", kColMezForc, s.g_mez),
                ghost("Filter_Forc (reference)", kColFilterForc, s.g_filt),
                ghost("TrueForc (reference)", kColTrueForc, s.g_tru)};
    p.fdot = {ghost("Fdot (reference)", kColFdot, s.g_fdot)};
    p.motion = {ghost("MezXVel (reference)", kColMezXVel, s.g_vel),
                ghost("MezP (reference)", kColMezP, s.g_pos)};
    PlotSeries g = ghost("SHybrid (reference)", kColSHybrid, s.g_mode, ghostMode);
    g.step = true;
    p.modes.push_back(g);
  }
  for (const PlotSeries& x :
       {live("RefForc", kColRefForc, s.ref, n), live("MezForc", kColMezForc, s.mez, n),
        live("Filter_Forc", kColFilterForc, s.filt, n), live("TrueForc", kColTrueForc, s.tru, n)})
    p.forces.push_back(x);
  p.fdot.push_back(live("Fdot", kColFdot, s.fdot, n));
  p.motion.push_back(live("MezXVel", kColMezXVel, s.vel, n));
  p.motion.push_back(live("MezP", kColMezP, s.pos, n));
  PlotSeries mode = live("SHybrid", kColSHybrid, s.mode, n, modeValue);
  mode.step = true;
  p.modes.push_back(mode);
  static constexpr ImU32 kIntCols[4] = {IM_COL32(200, 160, 255, 255), IM_COL32(255, 120, 180, 255),
                                        IM_COL32(120, 255, 200, 255), IM_COL32(255, 255, 120, 255)};
  for (std::size_t k = 0; k < m.internal_names.size() && k < s.internals.size(); ++k)
    p.internals.push_back(
        live(m.internal_names[k].c_str(), kIntCols[k], s.internals[k], n, internalValue));
  return p;
}

/// The layout presets of the toolbar's combo: the plots' share of the height.
constexpr std::array<std::pair<const char*, float>, 3> kPresets = {
    {{"plots large", 0.8f}, {"balanced", 0.6f}, {"3-D view large", 0.35f}}};

/// The axis, pause, window and layout controls above the plots; every plot follows the force
/// plot's time window.
void plotsToolbar(UiModel& m) {
  m.plot_axis = std::clamp(m.plot_axis, 0, control::kAxes - 1);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 4);
  ImGui::Combo("axis", &m.plot_axis, kAxisNames, control::kAxes);
  note(m, "combo", "plot axis");
  ImGui::SameLine();
  PlotState& master = m.force_plot;
  const double t_last = m.history.empty() ? 0.0 : m.history.back().t;
  if (checkbox(m, "checkbox:pause plots", "pause", &master.paused) && master.paused)
    master.paused_end = t_last;
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
  float w = static_cast<float>(master.window_s);
  if (ImGui::SliderFloat("window", &w, 0.5f, 60.f, "%.1f s", ImGuiSliderFlags_Logarithmic))
    master.window_s = std::clamp(static_cast<double>(w), 0.1, 600.0);
  note(m, "slider", "plot window");
  for (PlotState* s : {&m.fdot_plot, &m.motion_plot, &m.mode_plot, &m.internals_plot}) {
    s->paused = master.paused;
    s->paused_end = master.paused_end;
    s->window_s = master.window_s;
  }
  m.mode_plot.auto_y = false;
  m.mode_plot.y_min = -0.15;
  m.mode_plot.y_max = 1.15;
  ImGui::SameLine();
  const char* preset = "custom";
  for (const auto& [name, f] : kPresets)
    if (std::abs(m.layout.plot_fraction - f) < 0.005f) preset = name;
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8.5f);
  if (ImGui::BeginCombo("layout", preset)) {
    for (const auto& [name, f] : kPresets) {
      if (ImGui::Selectable(name, preset == name)) m.layout.plot_fraction = f;
      note(m, "layout", name);
    }
    ImGui::EndCombo();
  }
  note(m, "combo", "layout");
  if (ImGui::IsItemHovered())
    tipOnHover(m,
               "the plots' share of the window; drag the bar above the plots for any other "
               "(kept for the next session)");
  ImGui::SameLine();
  dimText(m, "%d samples", m.history.size());
}

}  // namespace

void plotsPanel(UiModel& m) {
  plotsToolbar(m);
  const int ax = m.plot_axis;
  const bool rot = ax >= 3;
  const Sources src(m, ax);
  const PlotSets p = plotSets(m, src);
  std::vector<PlotMarker> marks;
  marks.reserve(m.marks.size());
  for (const auto& e : m.marks) marks.push_back({e.t, e.label.c_str(), e.color});

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImGuiStyle& st = ImGui::GetStyle();
  const float font = ImGui::GetFontSize();
  const bool two_rows = avail.y > font * kTwoRowLines;
  const float h = two_rows ? std::round((avail.y - st.ItemSpacing.y) * 0.62f) : avail.y;
  const float h_mode = std::clamp(h * 0.3f, font * 4.5f, font * 6.f);
  const float wf = two_rows ? avail.x : (avail.x - 3 * st.ItemSpacing.x) * 0.36f;
  ImGui::BeginGroup();
  m.last_force_plot =
      scrollPlot("force", p.forces, m.force_plot, ImVec2(wf, h - h_mode - st.ItemSpacing.y),
                 rot ? "N m" : "N", false, marks);
  m.last_mode_plot =
      scrollPlot("shybrid", p.modes, m.mode_plot, ImVec2(wf, h_mode), "", false, marks, false);
  ImGui::EndGroup();
  // The other three share what is left: one row under the forces, or the row's rest beside them.
  const float rest =
      two_rows ? avail.x - 2 * st.ItemSpacing.x : avail.x - wf - 3 * st.ItemSpacing.x;
  const float h2 = two_rows ? avail.y - h - st.ItemSpacing.y : avail.y;
  const float wd = rest * (two_rows ? 0.30f : 0.28f), wm = rest * (two_rows ? 0.37f : 0.375f),
              wi = rest - wd - wm;
  if (!two_rows) ImGui::SameLine();
  m.last_fdot_plot = scrollPlot("fdot", p.fdot, m.fdot_plot, ImVec2(wd, h2), rot ? "N m/s" : "N/s",
                                false, marks, false);
  ImGui::SameLine();
  m.last_motion_plot = scrollPlot("motion", p.motion, m.motion_plot, ImVec2(wm, h2),
                                  rot ? "rad, rad/s" : "m, m/s", false, marks, false);
  ImGui::SameLine();
  m.last_internals_plot = scrollPlot(
      "internals", std::span<const PlotSeries>(p.internals), m.internals_plot, ImVec2(wi, h2),
      p.internals.empty() ? "no internals" : "law internals", false, marks, false);
}

}  // namespace forcelab::ui
