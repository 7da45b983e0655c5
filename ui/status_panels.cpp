// The Timing panel (the paper's Figure 3, live) and the Input panel (the device, each task axis's
// deflection with the stick, trigger or keys that drive it, and the mapping's buttons and keys).
#include <algorithm>
#include <cstdio>
#include <string>

#include "ui/panels.hpp"
#include "ui/widgets.hpp"

namespace forcelab::ui {

namespace {

constexpr const char* kAxisNames[control::kAxes] = {"x", "y", "z", "rx", "ry", "rz"};
const ImVec4 kPosCol(0.45f, 0.75f, 1.0f, 1.0f), kBad(1.0f, 0.35f, 0.3f, 1.0f);

/// A number right-aligned in its table cell (the cells auto-fit the widest, so none is cut).
void cellNumber(UiModel& m, const char* fmt, double v, bool dim = false) {
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  const float w = ImGui::CalcTextSize(buf).x;
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() +
                       std::max(0.0f, ImGui::GetContentRegionAvail().x - w));
  if (dim) {
    dimText(m, "%s", buf);
  } else {
    text(m, "%s", buf);
  }
}

/// What drives each task axis, from the mapping's rows ("lefty x-1, key W / S").
std::string sourcesOf(const InputStatus& in, const char* axis) {
  std::string s;
  for (const auto& l : in.axes) {
    if (l.what != axis) continue;
    char scale[32] = "";
    if (l.scale != 1 && l.source.rfind("key", 0) != 0)
      std::snprintf(scale, sizeof scale, " x%+g", l.scale);
    s += (s.empty() ? "" : ", ") + l.source + scale;
  }
  return s.empty() ? "-" : s;
}

}  // namespace

void timingPanel(UiModel& m) {
  dimWrapped("over the last %.1f s, in us; MC3200: the paper's Figure 3", m.timing_window_s);
  const ImGuiTableFlags flags =
      ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("timing", 5, flags)) {
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthStretch);  // the routines
    ImGui::TableSetupColumn("mean");
    ImGui::TableSetupColumn("p99");
    ImGui::TableSetupColumn("max");
    ImGui::TableSetupColumn("MC3200");
    headerRow(m, "timing");
    for (const auto& r : m.timing) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      wrapped("%s", r.routine.c_str());  // a long routine's name takes two lines, never cut
      ImGui::TableNextColumn();
      cellNumber(m, "%.1f", r.mean_us);
      ImGui::TableNextColumn();
      cellNumber(m, "%.1f", r.p99_us);
      ImGui::TableNextColumn();
      cellNumber(m, "%.1f", r.max_us);
      ImGui::TableNextColumn();
      if (r.mc3200_us >= 0) {
        cellNumber(m, "%.0f", r.mc3200_us, true);
      } else {
        dimText(m, "-");
      }
    }
    ImGui::EndTable();
  }
  // The table's whole cycle is the controller's, as the paper times it; the period holds the
  // simulator's steps too: both are named.
  dimWrapped("whole cycle: the controller's, from the sensor's set to the torques");
  const double load = m.cycle_period_us > 0 ? m.cycle_mean_us / m.cycle_period_us : 0;
  wrapped("controller + simulator: %.1f us of the %.1f us period (%.0f%%)", m.cycle_mean_us,
          m.cycle_period_us, 100 * load);
  wrapped("start jitter p50 %.1f, p99 %.1f, max %.1f us", m.jitter_p50_us, m.jitter_p99_us,
          m.jitter_max_us);
  colorText(m, m.overruns ? kBad : ImGui::GetStyleColorVec4(ImGuiCol_Text),
            "overruns %llu of %llu cycles", static_cast<unsigned long long>(m.overruns),
            static_cast<unsigned long long>(m.cycles));
  text(m, "real-time factor %.2f", m.realtime_factor);
  text(m, "UI frame %.1f ms (%.0f fps)", m.ui_frame_ms, m.ui_fps);
}

void inputPanel(UiModel& m, UiRequests& req) {
  const InputStatus& in = m.input;
  if (in.connected) {
    colorText(m, kPosCol, "gamepad connected");
    if (!in.name.empty()) dimWrapped("%s", in.name.c_str());
  } else {
    dimText(m, "no gamepad connected");
  }
  text(m, "the arm follows: %s", in.source.c_str());
  if (in.connected) {
    if (in.rumble_available) {
      bool on = in.rumble_enabled;
      const auto& r = desk::infoOf<desk::Rumble>();
      if (checkbox(m, r.widget, std::string(r.label).c_str(), &on)) req.push(desk::Rumble{on});
      ImGui::SameLine();
      dimText(m, "%.0f%%", 100 * in.rumble);
    } else {
      dimText(m, "this pad has no rumble");
    }
  }
  // Each task axis: its deflection after the dead zone and the mapping, and what drives it.
  if (ImGui::BeginTable("deflections", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("axis");
    ImGui::TableSetupColumn("deflection", ImGuiTableColumnFlags_WidthFixed,
                            ImGui::GetFontSize() * 6.5f);
    ImGui::TableSetupColumn("driven by", ImGuiTableColumnFlags_WidthStretch);
    headerRow(m, "deflections");
    for (int a = 0; a < control::kAxes; ++a) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      text(m, "%s", kAxisNames[a]);
      ImGui::TableNextColumn();
      const double d = std::clamp(in.deflection[static_cast<size_t>(a)], -1.0, 1.0);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%+.2f", d);
      centredBar(m, std::string("deflection ") + kAxisNames[a], d, buf,
                 ImGui::GetContentRegionAvail().x);
      ImGui::TableNextColumn();
      dimWrapped("%s", sourcesOf(in, kAxisNames[a]).c_str());
    }
    ImGui::EndTable();
  }
  static constexpr const char* kRaw[6] = {"leftx",  "lefty",       "rightx",
                                          "righty", "lefttrigger", "righttrigger"};
  std::string raw = "the pad's axes, raw:";
  for (int a = 0; a < 6; ++a) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " %s %+.2f", kRaw[a], in.raw[static_cast<size_t>(a)]);
    raw += buf;
  }
  dimWrapped("%s", raw.c_str());
  const bool open = ImGui::TreeNode("buttons and keys");
  note(m, "tree", "buttons and keys");
  m.widgets.back().text = open ? "open" : "closed";
  if (!open) return;
  if (ImGui::BeginTable("action map", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("action", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("buttons / keys", ImGuiTableColumnFlags_WidthStretch);
    headerRow(m, "action map");
    for (const auto& l : in.actions) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      text(m, "%s", l.what.c_str());
      ImGui::TableNextColumn();
      wrapped("%s", l.source.c_str());
    }
    ImGui::EndTable();
  }
  ImGui::TreePop();
}

}  // namespace forcelab::ui
