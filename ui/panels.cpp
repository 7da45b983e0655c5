#include "ui/panels.hpp"

#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ui/widgets.hpp"

namespace forcelab::ui {

namespace {

constexpr const char* kAxisNames[control::kAxes] = {"x", "y", "z", "rx", "ry", "rz"};
const ImVec4 kForceCol(1.0f, 0.55f, 0.25f, 1.0f), kPosCol(0.45f, 0.75f, 1.0f, 1.0f),
    kBad(1.0f, 0.35f, 0.3f, 1.0f);
/// The splitters' thickness, px: carved from the 3-D view's side of each boundary.
constexpr float kSplit = 6;

const StrategyEntry* findEntry(const UiModel& m, const std::string& type) {
  for (const auto& e : m.strategies) {
    if (e.type == type) return &e;
  }
  return nullptr;
}

/// The width a button labelled `label` takes.
float buttonWidth(const char* label) {
  return ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
}

/// A text field filling the line up to a button of `label`, then the button (the request's row of
/// desk::kRequests). True when the button was pressed with text in the field.
bool fieldAndButton(UiModel& m, const char* field_id, const char* hint, std::string& text,
                    const desk::RequestInfo& r, const char* label = nullptr) {
  const float bw = buttonWidth(label ? label : std::string(r.label).c_str());
  ImGui::SetNextItemWidth(std::max(ImGui::GetFontSize() * 4, ImGui::GetContentRegionAvail().x - bw -
                                                                 ImGui::GetStyle().ItemSpacing.x));
  ImGui::InputTextWithHint(field_id, hint, &text);
  note(m, "input", field_id + 2);  // "##name" -> "input:name"
  ImGui::SameLine();
  ImGui::BeginDisabled(text.empty());
  const bool pressed = requestButton(m, r, label);
  ImGui::EndDisabled();
  return pressed && !text.empty();
}

/// A section's title inside a panel: a little room, the name dim, a rule.
void section(UiModel& m, const char* name) {
  ImGui::Spacing();
  dimText(m, "%s", name);
  ImGui::Separator();
}

/// A splitter: a thin window over the boundary, dragged along `vertical` (true: up and down).
/// Returns the mouse's position along the drag while it is held, or a negative number.
float splitter(UiModel& m, const char* id, ImVec2 pos, ImVec2 size, bool vertical) {
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBackground |
                                 ImGuiWindowFlags_NoScrollWithMouse;
  ImGui::SetNextWindowPos(pos, ImGuiCond_Always);
  ImGui::SetNextWindowSize(size, ImGuiCond_Always);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1, 1));
  float at = -1;
  if (ImGui::Begin(id, nullptr, flags)) {
    ImGui::InvisibleButton("##drag", size);
    note(m, "splitter", id + 2);
    const bool hot = ImGui::IsItemHovered() || ImGui::IsItemActive();
    if (hot)
      ImGui::SetMouseCursor(vertical ? ImGuiMouseCursor_ResizeNS : ImGuiMouseCursor_ResizeEW);
    ImGui::GetWindowDrawList()->AddRectFilled(
        pos, ImVec2(pos.x + size.x, pos.y + size.y),
        ImGui::GetColorU32(hot ? ImGuiCol_SeparatorHovered : ImGuiCol_Separator,
                           hot ? 1.0f : 0.5f));
    if (ImGui::IsItemActive()) {
      const ImVec2 mp = ImGui::GetIO().MousePos;
      at = vertical ? mp.y : mp.x;
    }
  }
  ImGui::End();
  ImGui::PopStyleVar(2);
  return at;
}

/// The two splitters: the left column's width, and the plots' share of the height.
void splitters(UiModel& m, const FrameLayout& l) {
  const float col_x = l.control_size.x;
  const float x = splitter(m, "##column", ImVec2(col_x, 0), ImVec2(kSplit, l.height), false);
  if (x >= 0) m.layout.left_width = std::round(x);
  const float y = splitter(m, "##plots", ImVec2(l.plot_pos.x, l.plot_pos.y - kSplit),
                           ImVec2(l.plot_size.x, kSplit), true);
  if (y >= 0) {
    m.layout.plot_fraction =
        std::clamp((l.height - y - 0.5f * kSplit) / l.height, LayoutPrefs::kMinPlotFraction,
                   LayoutPrefs::kMaxPlotFraction);
  }
}

}  // namespace

const StrategyEntry* activeEntry(const UiModel& m) { return findEntry(m, m.active); }

const WidgetRect* findWidget(const UiModel& m, std::string_view id) {
  for (const auto& w : m.widgets) {
    if (w.id == id && w.shown) return &w;
  }
  return nullptr;
}

const WidgetRect* findAnyWidget(const UiModel& m, std::string_view id) {
  for (const auto& w : m.widgets) {
    if (w.id == id) return &w;
  }
  return nullptr;
}

void updateFromSnapshot(UiModel& m, const Snapshot& snap) {
  if (!snap.controller.empty()) m.active = snap.controller;
  m.mode = snap.mode;
  m.f_m = snap.f_m;
  m.contact = snap.contact;
  m.run.t = snap.t;
  m.run.safety_stop = snap.safety_stop;
}

FrameLayout computeLayout(int width, int height, const LayoutPrefs& prefs) {
  FrameLayout l;
  const float w = static_cast<float>(std::max(width, 64)),
              h = static_cast<float>(std::max(height, 64));
  l.width = w;
  l.height = h;
  const float max_col = std::max(LayoutPrefs::kMinLeftWidth, w * LayoutPrefs::kMaxLeftFraction);
  const float col =
      prefs.left_width > 0
          ? std::round(std::clamp(prefs.left_width, LayoutPrefs::kMinLeftWidth, max_col))
          : std::round(std::clamp(w * 0.28f, 300.f, 400.f));
  const float frac =
      std::clamp(prefs.plot_fraction, LayoutPrefs::kMinPlotFraction, LayoutPrefs::kMaxPlotFraction);
  const float right = col + kSplit;  // the column's splitter between them
  const float plot_h = std::round(h * frac);
  l.control_pos = ImVec2(0, 0);
  l.control_size = ImVec2(col, h);
  l.plot_pos = ImVec2(right, h - plot_h);
  l.plot_size = ImVec2(std::max(1.f, w - right), plot_h);
  l.view_x = static_cast<int>(right);
  l.view_y = 0;
  l.view_w = std::max(1, static_cast<int>(w - right));
  l.view_h = std::max(1, static_cast<int>(h - plot_h - kSplit));
  return l;
}

ImVec4 panelBackground() {
  // The current style's WindowBg at its alpha (FrameRenderer::init sets 0.96) over the clear
  // colour the frame used to have under the panels.
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  const ImVec4 under(0.1f, 0.1f, 0.12f, 1.0f);
  const float a = bg.w;
  return ImVec4(bg.x * a + under.x * (1 - a), bg.y * a + under.y * (1 - a),
                bg.z * a + under.z * (1 - a), 1.0f);
}

void strategyPanel(UiModel& m, UiRequests& req) {
  if (m.strategies.empty()) {
    dimText(m, "no strategies registered");
    return;
  }
  if (ImGui::BeginTable("strategies", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("eq.", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFontSize() * 4.4f);
    ImGui::TableSetupColumn("strategy", ImGuiTableColumnFlags_WidthStretch);
    for (std::size_t i = 0; i < m.strategies.size(); ++i) {
      const StrategyEntry& e = m.strategies[i];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      dimText(m, "(%s)", e.equation.c_str());
      ImGui::TableNextColumn();
      const bool active = e.type == m.active;
      const float room = ImGui::GetContentRegionAvail().x;
      const bool clicked =
          ImGui::Selectable(e.type.c_str(), active, ImGuiSelectableFlags_SpanAllColumns);
      note(m, "strategy", e.type);
      auditFit(m, e.type, ImGui::CalcTextSize(e.type.c_str()).x, room);
      // Selecting the running strategy again is no switch: nothing is sent (no reset, no event).
      if (clicked && !active) req.push(act::Switch{nullptr, static_cast<int>(i), {}});
      if (ImGui::IsItemHovered()) tipOnHover(m, "%s\n%s", e.title.c_str(), e.law.c_str());
    }
    ImGui::EndTable();
  }
  if (const StrategyEntry* e = findEntry(m, m.active)) {
    wrapped("%s (eq. %s)", e->title.c_str(), e->equation.c_str());
    dimWrapped("%s", e->law.c_str());
  }
  // Replay: the same hands on the same table with another law (the run so far becomes the
  // reference, drawn under the replay's lines).
  if (m.replay_choice.empty() || !findEntry(m, m.replay_choice)) m.replay_choice = m.active;
  const auto& replay = desk::infoOf<desk::ReplayWith>();
  const float bw = buttonWidth(std::string(replay.label).c_str());
  const float cw = std::max(ImGui::GetFontSize() * 6, ImGui::GetContentRegionAvail().x - bw -
                                                          ImGui::GetStyle().ItemSpacing.x);
  ImGui::SetNextItemWidth(cw);
  if (ImGui::BeginCombo("##replay strategy", m.replay_choice.c_str(),
                        ImGuiComboFlags_HeightLargest)) {
    for (const auto& e : m.strategies) {
      if (ImGui::Selectable(e.type.c_str(), e.type == m.replay_choice)) m.replay_choice = e.type;
      note(m, "replay choice", e.type);
    }
    ImGui::EndCombo();
  }
  note(m, "combo", "replay strategy");
  auditFit(m, "replay strategy", ImGui::CalcTextSize(m.replay_choice.c_str()).x,
           cw - ImGui::GetFrameHeight() - 2 * ImGui::GetStyle().FramePadding.x);
  ImGui::SameLine();
  if (requestButton(m, replay)) req.push(desk::ReplayWith{m.replay_choice});
  if (ImGui::IsItemHovered())
    tipOnHover(m,
               "runs the session so far again with %s (the scenario's script, if nothing has "
               "moved the arm yet): the same inputs and events, the original law's gain changes "
               "dropped; the run so far becomes the reference",
               m.replay_choice.c_str());
}

void comparePanel(UiModel& m, UiRequests& req) {
  if (m.reference) {
    const ReferenceRun& r = *m.reference;
    wrapped("reference: %s", r.name.c_str());
    dimWrapped("%.2f s, %d rows, dashed under the live lines", r.t.empty() ? 0.0 : r.t.back(),
               r.size());
  } else {
    dimText(m, "no reference run");
  }
  if (fieldAndButton(m, "##reference file", "log.csv of a run", m.reference_edit,
                     desk::infoOf<desk::LoadReference>()))
    req.push(desk::LoadReference{m.reference_edit});
  ImGui::BeginDisabled(m.previous_name.empty());
  if (requestButton(m, desk::infoOf<desk::PreviousReference>()))
    req.push(desk::PreviousReference{});
  ImGui::EndDisabled();
  if (!m.previous_name.empty() && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    tipOnHover(m, "the run before the last reset, load or replay: %s", m.previous_name.c_str());
  ImGui::SameLine();
  ImGui::BeginDisabled(!m.reference);
  if (requestButton(m, desk::infoOf<desk::ClearReference>())) req.push(desk::ClearReference{});
  ImGui::EndDisabled();
  ImGui::Separator();
  if (m.sweep_map) {
    wrapped("sweep: %s", m.sweep_name.c_str());
    checkbox(m, "checkbox:sweep map", "show the map", &m.sweep_window);
  } else {
    dimText(m, "no sweep open");
  }
  if (fieldAndButton(m, "##sweep file", "results.csv of a sweep", m.sweep_edit,
                     desk::infoOf<desk::OpenSweep>()))
    req.push(desk::OpenSweep{m.sweep_edit});
  if (m.metrics.empty()) return;
  const int cols = m.reference ? 3 : 2;
  // The values fit their columns (fixed, to the widest); the names take the rest, wrapped.
  if (ImGui::BeginTable(
          "metrics", cols,
          ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("metric", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("live");
    if (m.reference) ImGui::TableSetupColumn("reference");
    headerRow(m, "metrics");
    for (const auto& row : m.metrics) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      wrapped("%s", row.name.c_str());
      ImGui::TableNextColumn();
      text(m, "%s", row.live.c_str());
      if (m.reference) {
        ImGui::TableNextColumn();
        dimText(m, "%s", row.reference.c_str());
      }
    }
    ImGui::EndTable();
  }
  if (!m.metrics_note.empty()) dimWrapped("%s", m.metrics_note.c_str());
}

void hybridPanel(UiModel& m, UiRequests& req) {
  if (ImGui::BeginTable("hybrid", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("axis");
    ImGui::TableSetupColumn("set for");
    ImGui::TableSetupColumn("SHybrid");
    ImGui::TableSetupColumn("MezForc");
    headerRow(m, "hybrid");
    for (int a = 0; a < control::kAxes; ++a) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      text(m, "%s", kAxisNames[a]);
      ImGui::TableNextColumn();
      dimText(m, "%s", m.force_axes[static_cast<size_t>(a)] ? "force" : "position");
      ImGui::TableNextColumn();
      const bool f = m.mode.force(a);
      colorText(m, f ? kForceCol : kPosCol, "%s", f ? "1 force" : "0 pos.");
      ImGui::TableNextColumn();
      text(m, "%+.2f", m.f_m[a]);
    }
    ImGui::EndTable();
  }
  dimWrapped("MezForc in N (x y z) and N m (rx ry rz)");
  colorText(m, m.contact ? kForceCol : dimColor(), "%s", m.contact ? "in contact" : "free");
  // The thresholds: one change per gesture (on release), as the gains.
  dimText(m, "switch to force above / back below");
  if (m.threshold_held < 0) m.threshold_edit = {m.to_force, m.from_force};
  const double zero = 0, big = 1000;
  const float w = 0.5f * (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x);
  int held = -1;
  for (int k = 0; k < 2; ++k) {
    if (k == 1) ImGui::SameLine();
    ImGui::SetNextItemWidth(w);
    ImGui::PushID(k);
    ImGui::DragScalar("##threshold", ImGuiDataType_Double,
                      &m.threshold_edit[static_cast<size_t>(k)], 0.05f, &zero, &big, "%.2f N",
                      ImGuiSliderFlags_AlwaysClamp);
    ImGui::PopID();
    note(m, "threshold", k == 0 ? "to" : "from");
    if (ImGui::IsItemActive()) held = k;
    if (ImGui::IsItemDeactivatedAfterEdit())
      req.push(act::Thresholds{m.threshold_edit[0], m.threshold_edit[1]});
    if (ImGui::IsItemHovered())
      tipOnHover(m,
                 "a force axis switches to force control when |MezForc| rises above %.2f N and "
                 "back to position control below %.2f N; a drag is applied on release",
                 m.threshold_edit[0], m.threshold_edit[1]);
  }
  m.threshold_held = held;
  bool bidir = m.bidirectional;
  if (checkbox(m, "checkbox:bidirectional", "bidirectional switching", &bidir))
    req.push(act::Bidirectional{bidir});
  if (button(m, "button:zero sensor", "zero sensor")) req.push(act::ZeroSensor{});
  if (ImGui::IsItemHovered()) tipOnHover(m, "re-bias the force sensor at the present reading");
}

void runPanel(UiModel& m, UiRequests& req) {
  RunStatus& r = m.run;
  if (r.script_playing) {
    text(m, "t = %.2f s (script plays, %.1f s long)", r.t, r.duration);
  } else {
    text(m, "t = %.2f s (live)", r.t);
  }
  if (requestButton(m, desk::infoOf<desk::Pause>(), r.paused ? "resume" : "pause"))
    req.push(desk::Pause{!r.paused});
  ImGui::SameLine();
  ImGui::BeginDisabled(!r.paused);
  if (requestButton(m, desk::infoOf<desk::Step>())) req.push(desk::Step{});
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (requestButton(m, desk::infoOf<desk::Reset>())) req.push(desk::Reset{});
  const auto& play = desk::infoOf<desk::PlayScript>();
  sameLineIfFits(buttonWidth(std::string(play.label).c_str()));
  ImGui::BeginDisabled(r.script_playing);
  if (requestButton(m, play)) req.push(desk::PlayScript{});
  ImGui::EndDisabled();

  bool rec = r.recording;
  const auto& record = desk::infoOf<desk::Record>();
  if (checkbox(m, record.widget, std::string(record.label).c_str(), &rec))
    req.push(desk::Record{rec});
  if (ImGui::IsItemHovered())
    tipOnHover(m, "%.*s", static_cast<int>(record.tip.size()), record.tip.data());
  dimWrapped("the log holds %.1f s of %.0f s (%llu rows)", r.log_seconds, r.log_capacity_s,
             static_cast<unsigned long long>(r.log_rows));

  if (r.safety_stop) {
    colorText(m, kBad, "SAFETY STOP: %s", r.safety_reason.c_str());
    if (button(m, "button:clear stop", "clear stop")) req.push(act::ClearStop{});
    if (ImGui::IsItemHovered())
      tipOnHover(m, "end the hold: the running strategy takes over from the present pose");
  }

  section(m, "scenario");
  dimWrapped("%s", r.scenario_path.empty() ? "(built in)" : r.scenario_path.c_str());
  if (m.scenario_edit.empty() && !r.scenario_path.empty()) m.scenario_edit = r.scenario_path;
  if (fieldAndButton(m, "##scenario", "path of a scenario", m.scenario_edit,
                     desk::infoOf<desk::LoadScenario>()))
    req.push(desk::LoadScenario{m.scenario_edit});

  section(m, "outputs");
  if (!m.output_dir.empty())  // the desktop's (a headless screenshot has none)
    dimWrapped("a name without a folder is written to %s", m.output_dir.c_str());
  if (fieldAndButton(m, "##export", "file name", m.export_edit, desk::infoOf<desk::ExportLog>(),
                     r.exporting ? "exporting..." : nullptr))
    if (!r.exporting) req.push(desk::ExportLog{m.export_edit});
  if (fieldAndButton(m, "##session", "file name", m.session_edit,
                     desk::infoOf<desk::SaveSession>()))
    req.push(desk::SaveSession{m.session_edit});
  if (requestButton(m, desk::infoOf<desk::ResetView>())) req.push(desk::ResetView{});
  if (!r.message.empty()) wrapped("%s", r.message.c_str());
}

void sweepWindow(UiModel& m, UiRequests& req) {
  if (!m.sweep_map || !m.sweep_window) return;
  const MapFigure& f = *m.sweep_map;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowSize(
      ImVec2(std::min(760.f, vp->WorkSize.x * 0.6f), std::min(520.f, vp->WorkSize.y * 0.6f)),
      ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.35f, vp->WorkPos.y + 20),
                          ImGuiCond_FirstUseEver);
  // The title names the sweep's folder only; its whole path is the first line inside.
  const std::string title =
      "Stability map: " + std::filesystem::path(m.sweep_name).filename().string() +
      "###stability map";
  if (ImGui::Begin(title.c_str(), &m.sweep_window, ImGuiWindowFlags_NoSavedSettings)) {
    dimWrapped("%s: click a cell to load its point (its worst run) into the session",
               m.sweep_name.c_str());
    const MapHit hit = drawMap("sweep map", f, ImVec2(-1, -1));
    // Every cell as a widget, so a scripted driver can click one ("cell:COL,ROW").
    const int nx = f.columns(), ny = f.rows();
    if (nx > 0 && ny > 0 && hit.cells_max.x > hit.cells_min.x) {
      const float cw = (hit.cells_max.x - hit.cells_min.x) / static_cast<float>(nx);
      const float ch = (hit.cells_max.y - hit.cells_min.y) / static_cast<float>(ny);
      for (int r = 0; r < ny; ++r)
        for (int c = 0; c < nx; ++c) {
          WidgetRect w;
          w.id = "cell:" + std::to_string(c) + "," + std::to_string(r);
          w.min = ImVec2(hit.cells_min.x + static_cast<float>(c) * cw,
                         hit.cells_max.y - static_cast<float>(r + 1) * ch);
          w.max = ImVec2(w.min.x + cw, w.min.y + ch);
          m.widgets.push_back(std::move(w));
        }
    }
    if (hit.hovered) {
      const auto i = static_cast<std::size_t>(hit.row * nx + hit.col);
      if (i < m.sweep_cells.size()) tipOnHover(m, "%s", m.sweep_cells[i].c_str());
      if (hit.clicked) req.push(desk::LoadSweepCell{hit.col, hit.row});
    }
  }
  ImGui::End();
}

void drawPanels(UiModel& m, const FrameLayout& l, UiRequests& req) {
  m.widgets.clear();
  m.clipped.clear();
  m.tooltips = 0;
  // No background: the frame's clear paints panelBackground() under them.
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoBackground;
  ImGui::SetNextWindowPos(l.control_pos, ImGuiCond_Always);
  ImGui::SetNextWindowSize(l.control_size, ImGuiCond_Always);
  if (ImGui::Begin("forcelab", nullptr, fixed)) {
    auto header = [&m](const char* name) {
      const bool open = ImGui::CollapsingHeader(name, ImGuiTreeNodeFlags_DefaultOpen);
      note(m, "header", name);
      return open;
    };
    if (header("Run")) runPanel(m, req);
    if (header("Strategy")) strategyPanel(m, req);
    if (header("Gains")) gainsPanel(m, req);
    if (header("Hybrid")) hybridPanel(m, req);
    if (header("Compare")) comparePanel(m, req);
    if (header("Timing")) timingPanel(m);
    if (header("Input")) inputPanel(m, req);
    // Only for a scenario that has expectations (the others' column is as it was).
    if (!m.expect.rows.empty() && header("Expectations")) expectPanel(m.expect);
    if (m.left_scroll >= 0) {
      ImGui::SetScrollY(m.left_scroll);
      m.left_scroll = -1;
    }
    m.left_scroll_now = ImGui::GetScrollY();
    m.left_scroll_max = ImGui::GetScrollMaxY();
  }
  ImGui::End();
  ImGui::SetNextWindowPos(l.plot_pos, ImGuiCond_Always);
  ImGui::SetNextWindowSize(l.plot_size, ImGuiCond_Always);
  if (ImGui::Begin("Plots", nullptr, fixed | ImGuiWindowFlags_NoTitleBar)) plotsPanel(m);
  ImGui::End();
  splitters(m, l);
  sweepWindow(m, req);
}

}  // namespace forcelab::ui
