// The Gains panel: every parameter of the running strategy with each of its values in a field of
// its own (x y z, rx ry rz for a task gain, in their units; q1..qn for a joint gain), so what runs
// is what shows, axis by axis, and a drag changes the one value dragged. A drag or a typed value is
// one gain change, sent when the gesture ends (one event in the log, one marker, one entry in the
// recorded session); -, + and "def" change the whole gain in one click.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "ui/panels.hpp"
#include "ui/widgets.hpp"

namespace forcelab::ui {

namespace {

constexpr const char* kAxisNames[control::kAxes] = {"x", "y", "z", "rx", "ry", "rz"};
/// Frames a released edit keeps showing its value while the control thread takes it (it runs
/// within a cycle, 1-3 ms; half a second at 60 fps is far more than that takes).
constexpr int kHoldFrames = 30;

/// The format of value `a` of a gain: its axis (or joint) name, then the number.
std::string fieldFormat(const control::ParamSpec& p, int a) {
  char buf[32];
  switch (p.shape) {
    case control::GainShape::kTask:
      std::snprintf(buf, sizeof buf, "%s %%.4g", kAxisNames[a]);
      return buf;
    case control::GainShape::kJoint:
      std::snprintf(buf, sizeof buf, "q%d %%.4g", a + 1);
      return buf;
    case control::GainShape::kVector:
      std::snprintf(buf, sizeof buf, "[%d] %%.4g", a);
      return buf;
    case control::GainShape::kScalar:
      break;
  }
  return "%.4g";
}

/// The unit of value `a`.
std::string_view unitOf(const control::ParamSpec& p, int a) {
  return p.shape == control::GainShape::kTask && a >= 3 && !p.rot_unit.empty() ? p.rot_unit
                                                                               : p.unit;
}

/// The rows a gain's values are laid out in, [first, end): threes, so a task gain's x y z and
/// rx ry rz (which may have units of their own) are rows of their own.
std::vector<std::pair<int, int>> rowsOf(int n) {
  std::vector<std::pair<int, int>> rows;
  for (int a = 0; a < n; a += 3) rows.emplace_back(a, std::min(n, a + 3));
  return rows;
}

/// Sends the strategy's gains with parameter k set to `v` (one act::Gains), and shows `v` until
/// it runs.
void sendGain(UiModel& m, UiRequests& req, int k, const control::GainValue& v) {
  control::ParamValues p = m.gains;
  p.v[static_cast<std::size_t>(k)] = v;
  req.push(act::Gains{m.active_type, m.instance, p});
  m.gain_edit.param = k;
  m.gain_edit.axis = -1;
  m.gain_edit.value = v;
  m.gain_edit.hold_frames = kHoldFrames;
}

/// The name of value `a` ("z", "q3", "[1]"; "" for a scalar).
std::string valueName(const control::ParamSpec& p, int a) {
  const std::string f = fieldFormat(p, a);
  const auto sp = f.find(' ');
  return sp == std::string::npos ? std::string() : f.substr(0, sp);
}

/// Right-aligns the next item, `w` wide: on this line when it fits after the last item, else on
/// the next.
void rightAlign(float w) {
  const float right = ImGui::GetWindowContentRegionMax().x;
  const float line_end = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x;
  if (line_end + ImGui::GetStyle().ItemSpacing.x + w <= right) ImGui::SameLine();
  ImGui::SetCursorPosX(right - w);
}

/// The name, units and range of gain k, and its whole-gain buttons (-, +, def).
void gainHeader(UiModel& m, UiRequests& req, const control::ParamSpec& p, int k,
                const control::GainValue& shown, const control::GainValue& def) {
  const std::string name(p.name);
  std::string units(p.unit);
  if (p.splitUnits()) units += ", " + std::string(p.rot_unit);
  text(m, "%s", name.c_str());
  note(m, "gain name", name);
  if (ImGui::IsItemHovered()) {
    beginTip();
    ImGui::TextUnformatted(std::string(p.doc).c_str());
    if ((def.array() == def[0]).all())
      ImGui::Text("range %g to %g; default %g", p.min, p.max, def[0]);
    else
      ImGui::Text("range %g to %g; default per value (def sets them)", p.min, p.max);
    ImGui::TextUnformatted("-, +: every value x0.8, x1.25; def: the defaults");
    endTip(&m);
  }
  char range[96];
  std::snprintf(range, sizeof range, "%g to %g", p.min, p.max);
  if (!units.empty()) {
    const std::string u = "[" + units + "]";
    sameLineIfFits(ImGui::CalcTextSize(u.c_str()).x);
    dimText(m, "%s", u.c_str());
  }
  sameLineIfFits(ImGui::CalcTextSize(range).x);
  dimText(m, "%s", range);
  const ImGuiStyle& st = ImGui::GetStyle();
  const float bw = ImGui::CalcTextSize("-").x + ImGui::CalcTextSize("+").x +
                   ImGui::CalcTextSize("def").x + 6 * st.FramePadding.x + 2 * st.ItemSpacing.x;
  rightAlign(bw);
  control::GainValue v = shown;
  bool send = false;
  if (smallButton(m, "gain-:" + name, "-")) v = (shown * 0.8).eval(), send = true;
  ImGui::SameLine();
  if (smallButton(m, "gain+:" + name, "+")) v = (shown * 1.25).eval(), send = true;
  ImGui::SameLine();
  ImGui::BeginDisabled(shown == def);
  if (smallButton(m, "gain default:" + name, "def")) v = def, send = true;
  ImGui::EndDisabled();
  if (send) sendGain(m, req, k, v.cwiseMax(p.min).cwiseMin(p.max));
}

/// One field per value of gain k; a drag holds its value in m.gain_edit and sends it on release.
void gainFields(UiModel& m, UiRequests& req, const control::ParamSpec& p, int k,
                const control::GainValue& shown) {
  const int n = static_cast<int>(shown.size());
  const std::string name(p.name);
  const float sp = ImGui::GetStyle().ItemSpacing.x, pad = ImGui::GetStyle().FramePadding.x;
  const double lo = p.min, hi = p.max;
  const double speed = std::max({std::abs(shown.maxCoeff()) * 0.005, (hi - lo) * 1e-6, 1e-6});
  for (const auto& [first, end] : rowsOf(n)) {
    const int per = end - first;
    const float fw = (ImGui::GetContentRegionAvail().x - sp * static_cast<float>(per - 1)) /
                     static_cast<float>(per);
    for (int a = first; a < end; ++a) {
      if (a > first) ImGui::SameLine();
      ImGui::PushID(a);
      double val = shown[a];
      const std::string fmt = fieldFormat(p, a);
      ImGui::SetNextItemWidth(fw);
      const bool changed =
          ImGui::DragScalar("##v", ImGuiDataType_Double, &val, static_cast<float>(speed), &lo, &hi,
                            fmt.c_str(), ImGuiSliderFlags_AlwaysClamp);
      ImGui::PopID();
      const std::string id = n == 1 ? name : name + "[" + std::to_string(a) + "]";
      note(m, "gain", id);
      char shown_text[64];
      std::snprintf(shown_text, sizeof shown_text, fmt.c_str(), val);
      if (!m.widgets.empty() && m.widgets.back().id == "gain:" + id)
        m.widgets.back().text = shown_text;
      auditFit(m, "gain " + id, ImGui::CalcTextSize(shown_text).x, fw - 2 * pad);
      if (changed) {
        m.gain_edit.param = k;
        m.gain_edit.axis = a;
        m.gain_edit.value = shown;
        m.gain_edit.value[a] = val;
        m.gain_edit.hold_frames = 0;
      }
      if (ImGui::IsItemDeactivatedAfterEdit() && m.gain_edit.param == k)
        sendGain(m, req, k, m.gain_edit.value);
      else if (ImGui::IsItemDeactivated() && m.gain_edit.param == k && m.gain_edit.hold_frames == 0)
        m.gain_edit = GainEdit{};  // a click without a change
      if (ImGui::IsItemHovered() && !ImGui::IsItemActive())
        tipOnHover(m, "%s %s [%s]: drag, or ctrl+click to type; applied on release", name.c_str(),
                   valueName(p, a).c_str(), std::string(unitOf(p, a)).c_str());
    }
  }
}

}  // namespace

void gainsPanel(UiModel& m, UiRequests& req) {
  const StrategyEntry* e = activeEntry(m);
  if (!e) {
    dimText(m, "no active strategy");
    return;
  }
  const int n = std::min(static_cast<int>(e->params.size()), m.gains.n);
  if (n == 0) dimText(m, "%s has no parameters", e->type.c_str());
  GainEdit& ed = m.gain_edit;
  // A released edit shows until the running value is it (or it was refused: a switch meanwhile).
  if (ed.param >= n) ed = GainEdit{};
  if (ed.param >= 0 && ed.hold_frames > 0 &&
      (m.gains.v[static_cast<size_t>(ed.param)] == ed.value || --ed.hold_frames == 0))
    ed = GainEdit{};
  for (int k = 0; k < n; ++k) {
    const control::ParamSpec& p = e->params[static_cast<size_t>(k)];
    const control::GainValue& running = m.gains.v[static_cast<size_t>(k)];
    if (running.size() == 0 || !p.appliesTo(m.joints)) continue;
    const bool have_def =
        k < m.defaults.n && m.defaults.v[static_cast<size_t>(k)].size() == running.size();
    const control::GainValue def =
        have_def ? m.defaults.v[static_cast<size_t>(k)] : control::defaultValue(p, m.joints);
    const control::GainValue shown =
        ed.param == k && ed.value.size() == running.size() ? ed.value : running;
    ImGui::PushID(k);
    gainHeader(m, req, p, k, shown, def);
    gainFields(m, req, p, k, shown);
    ImGui::PopID();
    if (k + 1 < n) ImGui::Spacing();
  }
}

}  // namespace forcelab::ui
