#include "ui/expect_panel.hpp"

#include <imgui.h>

namespace forcelab::ui {

void expectPanel(const ExpectPanelModel& m) {
  const ImVec4 dim(0.6f, 0.6f, 0.6f, 1.0f), pass(0.35f, 0.8f, 0.4f, 1.0f),
      fail(0.95f, 0.35f, 0.3f, 1.0f), pending(0.85f, 0.75f, 0.3f, 1.0f);
  if (m.rows.empty()) {
    ImGui::TextColored(dim, "the scenario has no expect: block");
    return;
  }
  if (!m.note.empty()) ImGui::TextColored(dim, "%s", m.note.c_str());
  if (m.ended) {
    const bool failed = m.verdict.rfind("expectation failed", 0) == 0;
    ImGui::TextColored(failed ? fail : pass, "run ended: %s", m.verdict.c_str());
  }
  if (ImGui::BeginTable("expectations", 3,
                        ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 56.0f);
    ImGui::TableSetupColumn("expectation");
    ImGui::TableSetupColumn("measured");
    for (const ExpectRow& r : m.rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const char* tag = r.state == 1 ? "pass" : r.state == 2 ? "FAIL" : "pending";
      ImGui::TextColored(r.state == 1 ? pass : r.state == 2 ? fail : pending, "%s", tag);
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%d: %s", r.line, r.text.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r.measured.c_str());
      if (!r.why.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.why.c_str());
    }
    ImGui::EndTable();
  }
}

}  // namespace forcelab::ui
