#include "ui/widgets.hpp"

#include <imgui_internal.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace forcelab::ui {

namespace {

const ImVec4 kDim(0.6f, 0.6f, 0.65f, 1.0f);

/// Half a pixel: ImGui places items on whole pixels; a rectangle that reaches past the clip
/// rectangle by less is rounding, not a cut glyph.
constexpr float kSlack = 0.5f;

void recordCut(UiModel& m, std::string_view what, ImVec2 min, ImVec2 max, float over) {
  ClippedText c;
  c.what.assign(what);
  c.min = min;
  c.max = max;
  c.over = over;
  m.clipped.push_back(std::move(c));
}

/// A line of text printf-formatted into a fixed buffer (the panels' lines are short; a longer one
/// is cut, and audited as what it is), in `col` (nullptr: the style's), audited.
void textV(UiModel& m, const ImVec4* col, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  if (col != nullptr) ImGui::PushStyleColor(ImGuiCol_Text, *col);
  ImGui::TextUnformatted(buf);
  if (col != nullptr) ImGui::PopStyleColor();
  auditItem(m, buf);
}

/// Wrapped text in `col` (nullptr: the style's).
void wrappedV(const ImVec4* col, const char* fmt, va_list ap) {
  if (col != nullptr) ImGui::PushStyleColor(ImGuiCol_Text, *col);
  ImGui::TextWrappedV(fmt, ap);
  if (col != nullptr) ImGui::PopStyleColor();
}

}  // namespace

const ImVec4& dimColor() { return kDim; }

void note(UiModel& m, std::string_view kind, std::string_view name) {
  // Shown only when its centre is (a click there reaches it): one cut by the window's edge or
  // scrolled half out is not on screen for a driver that clicks centres. ImGui lays out the items
  // it does not draw, so a widget scrolled out is where it would be: a driver scrolls to it.
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  WidgetRect w;
  w.shown = ImGui::IsItemVisible() && ImGui::GetCurrentWindowRead()->InnerClipRect.Contains(
                                          ImVec2(0.5f * (a.x + b.x), 0.5f * (a.y + b.y)));
  w.id.reserve(kind.size() + 1 + name.size());
  w.id.append(kind).append(":").append(name);
  w.min = a;
  w.max = b;
  m.widgets.push_back(std::move(w));
}

void auditItem(UiModel& m, std::string_view what) {
  // Every item, on screen or scrolled out of the column: a cut is horizontal, whatever the
  // scroll (ImGui lays out an item it does not draw, so its rectangle is known).
  const ImRect clip = ImGui::GetCurrentWindowRead()->ClipRect;
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const float over = std::max(b.x - clip.Max.x, clip.Min.x - a.x);
  if (over > kSlack) recordCut(m, what, a, b, over);
}

void auditFit(UiModel& m, std::string_view what, float text_w, float room) {
  if (text_w > room + kSlack)
    recordCut(m, what, ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), text_w - room);
}

void text(UiModel& m, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  textV(m, nullptr, fmt, ap);
  va_end(ap);
}

void colorText(UiModel& m, const ImVec4& col, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  textV(m, &col, fmt, ap);
  va_end(ap);
}

void dimText(UiModel& m, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  textV(m, &kDim, fmt, ap);
  va_end(ap);
}

void wrapped(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  wrappedV(nullptr, fmt, ap);
  va_end(ap);
}

void dimWrapped(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  wrappedV(&kDim, fmt, ap);
  va_end(ap);
}

namespace {
/// Notes and audits the last item under `id` ("kind:name"); returns `r`.
bool noted(UiModel& m, std::string_view id, bool r) {
  const auto colon = id.find(':');
  note(m, id.substr(0, colon), colon == std::string_view::npos ? "" : id.substr(colon + 1));
  auditItem(m, id);
  return r;
}
}  // namespace

bool button(UiModel& m, std::string_view id, const char* label) {
  return noted(m, id, ImGui::Button(label));
}

bool smallButton(UiModel& m, std::string_view id, const char* label) {
  return noted(m, id, ImGui::SmallButton(label));
}

bool checkbox(UiModel& m, std::string_view id, const char* label, bool* v) {
  return noted(m, id, ImGui::Checkbox(label, v));
}

bool requestButton(UiModel& m, const desk::RequestInfo& r, const char* label) {
  const std::string l = label ? std::string(label) + "###" + std::string(r.widget)
                              : std::string(r.label) + "###" + std::string(r.widget);
  const bool pressed = button(m, r.widget, l.c_str());
  if (!r.tip.empty() && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    tipOnHover(m, "%.*s", static_cast<int>(r.tip.size()), r.tip.data());
  return pressed;
}

void headerRow(UiModel& m, std::string_view table) {
  const int n = ImGui::TableGetColumnCount();
  ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
  for (int c = 0; c < n; ++c) {
    if (!ImGui::TableSetColumnIndex(c)) continue;
    const char* name = ImGui::TableGetColumnName(c);
    const float room = ImGui::GetContentRegionAvail().x;
    ImGui::PushID(c);
    ImGui::TableHeader(name);
    ImGui::PopID();
    std::string what(table);
    what.append(" header ").append(name);
    auditFit(m, what, ImGui::CalcTextSize(name, nullptr, true).x, room);
  }
}

void beginTip() {
  ImGui::BeginTooltip();
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::PushTextWrapPos(std::min(ImGui::GetFontSize() * 32.0f, vp->WorkSize.x * 0.45f));
}

void endTip(UiModel* m) {
  ImGui::PopTextWrapPos();
  // A tooltip wider or taller than the room around the mouse would run off the screen: ImGui
  // keeps it inside when it fits, and the wrap makes it fit.
  if (m != nullptr) ++m->tooltips;
  if (m != nullptr && !ImGui::IsWindowAppearing()) {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    const ImVec2 a = ImGui::GetWindowPos(), s = ImGui::GetWindowSize();
    const float over =
        std::max({vp->Pos.x - a.x, vp->Pos.y - a.y, a.x + s.x - (vp->Pos.x + vp->Size.x),
                  a.y + s.y - (vp->Pos.y + vp->Size.y)});
    if (over > kSlack) recordCut(*m, "tooltip", a, ImVec2(a.x + s.x, a.y + s.y), over);
  }
  ImGui::EndTooltip();
}

void tipOnHover(UiModel& m, const char* fmt, ...) {
  beginTip();
  va_list ap;
  va_start(ap, fmt);
  ImGui::TextWrappedV(fmt, ap);
  va_end(ap);
  endTip(&m);
}

bool sameLineIfFits(float w) {
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  const float line_end = ImGui::GetItemRectMax().x;
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (line_end + spacing + w <= right) {
    ImGui::SameLine();
    return true;
  }
  return false;
}

void centredBar(UiModel& m, std::string_view what, double v, const char* label, float width) {
  const float h = ImGui::GetFrameHeight() * 0.8f;
  const ImVec2 a = ImGui::GetCursorScreenPos();
  ImGui::Dummy(ImVec2(width, h));
  const ImVec2 b(a.x + width, a.y + h);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(a, b, ImGui::GetColorU32(ImGuiCol_FrameBg));
  const float mid = 0.5f * (a.x + b.x);
  const float x = mid + static_cast<float>(std::clamp(v, -1.0, 1.0)) * 0.5f * width;
  dl->AddRectFilled(ImVec2(std::min(mid, x), a.y), ImVec2(std::max(mid, x), b.y),
                    ImGui::GetColorU32(ImGuiCol_PlotHistogram));
  dl->AddLine(ImVec2(mid, a.y), ImVec2(mid, b.y), ImGui::GetColorU32(ImGuiCol_Text, 0.6f));
  const ImVec2 ts = ImGui::CalcTextSize(label);
  dl->AddText(ImVec2(a.x + 4, a.y + 0.5f * (h - ts.y)), ImGui::GetColorU32(ImGuiCol_Text), label);
  auditFit(m, what, ts.x + 4, width);
}

}  // namespace forcelab::ui
