#include "ui/panels.hpp"

#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace forcelab::ui {

namespace {

constexpr const char* kAxisNames[control::kAxes] = {"x", "y", "z", "rx", "ry", "rz"};
const ImVec4 kForceCol(1.0f, 0.55f, 0.25f, 1.0f), kPosCol(0.45f, 0.75f, 1.0f, 1.0f),
    kDim(0.6f, 0.6f, 0.65f, 1.0f), kBad(1.0f, 0.35f, 0.3f, 1.0f);

const StrategyEntry* findEntry(const UiModel& m, const std::string& type) {
  for (const auto& e : m.strategies) {
    if (e.type == type) return &e;
  }
  return nullptr;
}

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

/// One column of the reference run.
struct GhostSource {
  const ReferenceRun* run;
  const std::vector<float>* column;
};
double ghostTime(const void* u, int i) {
  return static_cast<const GhostSource*>(u)->run->t[static_cast<std::size_t>(i)];
}
double ghostValue(const void* u, int i) {
  return (*static_cast<const GhostSource*>(u)->column)[static_cast<std::size_t>(i)];
}

/// Records the last item's rectangle under `id` when it is visible.
void note(UiModel& m, std::string_view kind, std::string_view name) {
  if (!ImGui::IsItemVisible()) return;
  WidgetRect w;
  w.id.reserve(kind.size() + 1 + name.size());
  w.id.append(kind).append(":").append(name);
  w.min = ImGui::GetItemRectMin();
  w.max = ImGui::GetItemRectMax();
  m.widgets.push_back(std::move(w));
}

}  // namespace

const WidgetRect* findWidget(const UiModel& m, std::string_view id) {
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

FrameLayout computeLayout(int width, int height) {
  FrameLayout l;
  const float w = static_cast<float>(std::max(width, 64)),
              h = static_cast<float>(std::max(height, 64));
  const float col = std::round(std::clamp(w * 0.28f, 260.f, 400.f));
  const float plot_h = std::round(std::clamp(h * 0.34f, 150.f, 340.f));
  l.control_pos = ImVec2(0, 0);
  l.control_size = ImVec2(col, h);
  l.plot_pos = ImVec2(col, h - plot_h);
  l.plot_size = ImVec2(w - col, plot_h);
  l.view_x = static_cast<int>(col);
  l.view_y = 0;
  l.view_w = std::max(1, static_cast<int>(w - col));
  l.view_h = std::max(1, static_cast<int>(h - plot_h));
  return l;
}

void strategyPanel(UiModel& m, UiRequests& req) {
  if (m.strategies.empty()) {
    ImGui::TextColored(kDim, "no strategies registered");
    return;
  }
  if (ImGui::BeginTable("strategies", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("eq.", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFontSize() * 4.4f);
    ImGui::TableSetupColumn("strategy", ImGuiTableColumnFlags_WidthStretch);
    for (const auto& e : m.strategies) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(kDim, "(%s)", e.equation.c_str());
      ImGui::TableNextColumn();
      const bool active = e.type == m.active;
      const bool clicked =
          ImGui::Selectable(e.type.c_str(), active, ImGuiSelectableFlags_SpanAllColumns);
      note(m, "strategy", e.type);
      if (clicked && !active) req.switch_strategy = e.type;
      if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::TextUnformatted(e.title.c_str());
        ImGui::TextColored(kDim, "%s", e.law.c_str());
        ImGui::EndTooltip();
      }
    }
    ImGui::EndTable();
  }
  if (const StrategyEntry* e = findEntry(m, m.active)) {
    ImGui::TextWrapped("%s (eq. %s)", e->title.c_str(), e->equation.c_str());
    ImGui::PushStyleColor(ImGuiCol_Text, kDim);
    ImGui::TextWrapped("%s", e->law.c_str());
    ImGui::PopStyleColor();
  }
  // Replay: the same hands on the same table with another law (the run so far becomes the
  // reference, drawn under the replay's lines).
  if (m.replay_choice.empty() || !findEntry(m, m.replay_choice)) m.replay_choice = m.active;
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 11);
  if (ImGui::BeginCombo("##replay strategy", m.replay_choice.c_str(),
                        ImGuiComboFlags_HeightLargest)) {
    for (const auto& e : m.strategies) {
      if (ImGui::Selectable(e.type.c_str(), e.type == m.replay_choice)) m.replay_choice = e.type;
      note(m, "replay choice", e.type);
    }
    ImGui::EndCombo();
  }
  note(m, "combo", "replay strategy");
  ImGui::SameLine();
  if (ImGui::Button("replay with it")) req.replay_with = m.replay_choice;
  note(m, "button", "replay");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "run %s again from the start with %s: the same inputs and events, the "
        "original law's gain changes dropped; the run so far becomes the reference",
        m.replay_source.c_str(), m.replay_choice.c_str());
}

void comparePanel(UiModel& m, UiRequests& req) {
  if (m.reference) {
    const ReferenceRun& r = *m.reference;
    ImGui::Text("reference: %s", r.name.c_str());
    ImGui::TextColored(kDim, "%.2f s, %d rows, drawn dim under the live lines",
                       r.t.empty() ? 0.0 : r.t.back(), r.size());
  } else {
    ImGui::TextColored(kDim, "no reference run");
  }
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 11);
  ImGui::InputTextWithHint("##reference file", "log.csv of a run", &m.reference_edit);
  note(m, "input", "reference file");
  ImGui::SameLine();
  ImGui::BeginDisabled(m.reference_edit.empty());
  if (ImGui::Button("load")) req.load_reference = m.reference_edit;
  note(m, "button", "load reference");
  ImGui::EndDisabled();
  ImGui::BeginDisabled(m.previous_name.empty());
  if (ImGui::Button("previous run")) req.previous_reference = true;
  note(m, "button", "previous run");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip(
        "%s", m.previous_name.empty()
                  ? "no run yet before a reset, load or replay"
                  : ("the run before the last reset, load or replay: " + m.previous_name).c_str());
  ImGui::SameLine();
  ImGui::BeginDisabled(!m.reference);
  if (ImGui::Button("clear")) req.clear_reference = true;
  note(m, "button", "clear reference");
  ImGui::EndDisabled();
  ImGui::Separator();
  if (m.sweep_map) {
    ImGui::Text("sweep: %s", m.sweep_name.c_str());
    ImGui::SameLine();
    ImGui::Checkbox("map", &m.sweep_window);
    note(m, "checkbox", "sweep map");
  } else {
    ImGui::TextColored(kDim, "no sweep open");
  }
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 11);
  ImGui::InputTextWithHint("##sweep file", "results.csv of a sweep", &m.sweep_edit);
  note(m, "input", "sweep file");
  ImGui::SameLine();
  ImGui::BeginDisabled(m.sweep_edit.empty());
  if (ImGui::Button("open")) req.open_sweep = m.sweep_edit;
  note(m, "button", "open sweep");
  ImGui::EndDisabled();
  if (m.metrics.empty()) return;
  const int cols = m.reference ? 3 : 2;
  if (ImGui::BeginTable("metrics", cols, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("metric");
    ImGui::TableSetupColumn("live");
    if (m.reference) ImGui::TableSetupColumn("reference");
    ImGui::TableHeadersRow();
    for (const auto& row : m.metrics) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row.name.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row.live.c_str());
      if (m.reference) {
        ImGui::TableNextColumn();
        ImGui::TextColored(kDim, "%s", row.reference.c_str());
      }
    }
    ImGui::EndTable();
  }
  if (!m.metrics_note.empty()) ImGui::TextColored(kDim, "%s", m.metrics_note.c_str());
}

void gainsPanel(UiModel& m, UiRequests& req) {
  const StrategyEntry* e = findEntry(m, m.active);
  if (!e) {
    ImGui::TextColored(kDim, "no active strategy");
    return;
  }
  const int n = std::min(static_cast<int>(e->params.size()), m.gains.n);
  if (n == 0) ImGui::TextColored(kDim, "%s has no parameters", e->type.c_str());
  for (int k = 0; k < n; ++k) {
    const control::ParamSpec& p = e->params[static_cast<size_t>(k)];
    control::GainValue& v = m.gains.v[static_cast<size_t>(k)];
    if (v.size() == 0 || !p.appliesTo(m.joints)) continue;
    const bool have_def =
        k < m.defaults.n && m.defaults.v[static_cast<size_t>(k)].size() == v.size();
    const control::GainValue def =
        have_def ? m.defaults.v[static_cast<size_t>(k)] : control::defaultValue(p, m.joints);
    ImGui::PushID(k);
    const std::string pname(p.name), unit(p.unit), rot(p.rot_unit);
    const bool uniform = (v.array() == v[0]).all();
    const double lo = p.min, hi = p.max;
    const double speed =
        std::max({std::abs(v[0]) * 0.005, std::abs(def[0]) * 0.005, (hi - lo) * 1e-6, 1e-6});
    std::string label = pname;
    if (!unit.empty() || !rot.empty()) {
      label += " [" + unit + (rot.empty() || rot == unit ? "" : ", " + rot) + "]";
    }
    bool changed = false;
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.36f);
    double all = v[0];
    const char* fmt = uniform || v.size() == 1 ? "%.4g" : "%.4g (first)";
    if (ImGui::DragScalar(label.c_str(), ImGuiDataType_Double, &all, static_cast<float>(speed), &lo,
                          &hi, fmt, ImGuiSliderFlags_AlwaysClamp)) {
      // The one scalar rule (control::scalarFill), as the scenario parser applies it: the linear
      // axes of a gain whose rotational axes have their own unit, every value otherwise.
      v = control::scalarFill(p, v, all);
      changed = true;
    }
    note(m, "gain", pname);
    const bool hovered_drag = ImGui::IsItemHovered();
    // Coarse steps (x0.8, x1.25 of the present values), for a quick "what if" and for a
    // scripted click to change a gain.
    ImGui::SameLine();
    if (ImGui::SmallButton("-")) {
      v = (v * 0.8).eval();
      changed = true;
    }
    note(m, "gain-", pname);
    ImGui::SameLine();
    if (ImGui::SmallButton("+")) {
      v = (v * 1.25).eval();
      changed = true;
    }
    note(m, "gain+", pname);
    if (hovered_drag) {
      ImGui::BeginTooltip();
      ImGui::TextUnformatted(std::string(p.doc).c_str());
      ImGui::Text("range [%g, %g] %s; default %g%s", lo, hi, unit.c_str(), def[0],
                  (def.array() == def[0]).all() ? "" : " (first)");
      if (p.splitUnits()) ImGui::TextUnformatted("this field sets x, y, z; open for rx, ry, rz");
      ImGui::EndTooltip();
    }
    if (v.size() > 1) {
      ImGui::SameLine();
      // The tree node shows the accepted range and opens the per-value fields ('*': they differ).
      if (ImGui::TreeNode("##axes", "%g..%g%s", lo, hi, uniform ? "" : " *")) {
        for (int a = 0; a < v.size(); ++a) {
          ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
          char al_buf[96];
          if (p.shape == control::GainShape::kJoint) {
            std::snprintf(al_buf, sizeof al_buf, "q%d [%s]", a + 1, unit.c_str());
          } else if (p.shape == control::GainShape::kTask) {
            std::snprintf(al_buf, sizeof al_buf, "%s [%s]", kAxisNames[a],
                          (a < 3 || rot.empty() ? unit : rot).c_str());
          } else {
            std::snprintf(al_buf, sizeof al_buf, "[%d] %s", a, unit.c_str());
          }
          const std::string al = al_buf;
          changed |=
              ImGui::DragScalar(al.c_str(), ImGuiDataType_Double, &v[a], static_cast<float>(speed),
                                &lo, &hi, "%.4g", ImGuiSliderFlags_AlwaysClamp);
        }
        if (ImGui::SmallButton("default")) {
          v = def;
          changed = true;
        }
        ImGui::TreePop();
      }
    }
    if (changed) {
      v = v.cwiseMax(lo).cwiseMin(hi);
      auto it = std::find_if(req.gains.begin(), req.gains.end(),
                             [&](const GainChange& g) { return g.name == pname; });
      if (it != req.gains.end()) {
        it->value = v;
      } else {
        req.gains.push_back({pname, v});
      }
    }
    ImGui::PopID();
  }
}

void hybridPanel(UiModel& m, UiRequests& req) {
  if (ImGui::BeginTable("hybrid", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("axis");
    ImGui::TableSetupColumn("configured");
    ImGui::TableSetupColumn("SHybrid");
    ImGui::TableSetupColumn("MezForc");
    ImGui::TableHeadersRow();
    for (int a = 0; a < control::kAxes; ++a) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(kAxisNames[a]);
      ImGui::TableNextColumn();
      ImGui::TextColored(kDim, "%s", m.force_axes[static_cast<size_t>(a)] ? "force" : "position");
      ImGui::TableNextColumn();
      const bool f = m.mode.force(a);
      ImGui::TextColored(f ? kForceCol : kPosCol, "%s", f ? "1 force" : "0 position");
      ImGui::TableNextColumn();
      ImGui::Text("%+.2f %s", m.f_m[a], a < 3 ? "N" : "N m");
    }
    ImGui::EndTable();
  }
  ImGui::TextColored(m.contact ? kForceCol : kDim, "%s", m.contact ? "in contact" : "free");
  double th[2] = {m.to_force, m.from_force};
  const double zero = 0, big = 1000;
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.55f);
  if (ImGui::DragScalarN("to / from force [N]", ImGuiDataType_Double, th, 2, 0.05f, &zero, &big,
                         "%.2f", ImGuiSliderFlags_AlwaysClamp)) {
    m.to_force = th[0];
    m.from_force = th[1];
    req.set_thresholds = std::array<double, 2>{th[0], th[1]};
  }
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("switch a force axis to force control above 'to', back below 'from'");
  }
  if (ImGui::Checkbox("bidirectional switching", &m.bidirectional)) {
    req.set_bidirectional = m.bidirectional;
  }
  note(m, "checkbox", "bidirectional");
  if (ImGui::Button("zero sensor")) req.zero_sensor = true;
  note(m, "button", "zero sensor");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("re-bias the force sensor at the present reading");
}

void runPanel(UiModel& m, UiRequests& req) {
  RunStatus& r = m.run;
  char buf[128];
  if (r.script_playing) {
    std::snprintf(buf, sizeof buf, "t = %.2f s  (script plays, %.1f s long)", r.t, r.duration);
  } else {
    std::snprintf(buf, sizeof buf, "t = %.2f s  (live)", r.t);
  }
  ImGui::TextUnformatted(buf);
  if (ImGui::Button(r.paused ? "resume" : "pause")) req.set_paused = !r.paused;
  note(m, "button", "pause");
  ImGui::SameLine();
  ImGui::BeginDisabled(!r.paused);
  if (ImGui::Button("step")) req.single_step = true;
  note(m, "button", "step");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("reset")) req.reset = true;
  note(m, "button", "reset");
  ImGui::SameLine();
  ImGui::BeginDisabled(r.script_playing);
  if (ImGui::Button("play script")) req.play_script = true;
  note(m, "button", "play script");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip(
        "play the scenario's input script from now (the gamepad is ignored until it "
        "ends)");

  bool rec = r.recording;
  if (ImGui::Checkbox("record", &rec)) req.set_recording = rec;
  note(m, "checkbox", "record");
  ImGui::SameLine();
  ImGui::TextColored(kDim, "log holds %.1f s of %.0f s (%llu rows)", r.log_seconds,
                     r.log_capacity_s, static_cast<unsigned long long>(r.log_rows));

  if (r.safety_stop) {
    ImGui::TextColored(kBad, "SAFETY STOP: %s", r.safety_reason.c_str());
    if (ImGui::Button("clear stop")) req.clear_stop = true;
    note(m, "button", "clear stop");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("end the hold: the running strategy takes over from the present pose");
  }

  if (m.scenario_edit.empty() && !r.scenario_path.empty()) m.scenario_edit = r.scenario_path;
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.7f);
  ImGui::InputText("##scenario", &m.scenario_edit);
  ImGui::SameLine();
  if (ImGui::Button("load") && !m.scenario_edit.empty()) req.load_scenario = m.scenario_edit;
  note(m, "button", "load");
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.7f);
  ImGui::InputText("##export", &m.export_edit);
  ImGui::SameLine();
  ImGui::BeginDisabled(r.exporting);
  if (ImGui::Button(r.exporting ? "exporting..." : "export CSV") && !m.export_edit.empty())
    req.export_log = m.export_edit;
  note(m, "button", "export CSV");
  ImGui::EndDisabled();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.7f);
  ImGui::InputText("##session", &m.session_edit);
  ImGui::SameLine();
  if (ImGui::Button("save session") && !m.session_edit.empty()) req.save_session = m.session_edit;
  note(m, "button", "save session");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("write this session as a scenario: replayed headless it gives the same log");
  if (ImGui::Button("reset view (R)")) req.reset_view = true;
  note(m, "button", "reset view");
  if (!r.message.empty()) ImGui::TextWrapped("%s", r.message.c_str());
}

void inputPanel(UiModel& m, UiRequests& req) {
  const InputStatus& in = m.input;
  ImGui::TextColored(in.connected ? kPosCol : kDim, "%s",
                     in.connected ? "gamepad connected" : "no gamepad");
  ImGui::SameLine();
  ImGui::TextColored(kDim, "source: %s", in.source.c_str());
  if (!in.name.empty()) ImGui::TextUnformatted(in.name.c_str());
  if (m.run.safety_stop) ImGui::TextColored(kBad, "safety stop: deflections ignored until cleared");
  if (in.connected) {
    if (in.rumble_available) {
      bool on = in.rumble_enabled;
      if (ImGui::Checkbox("rumble on contact", &on)) req.set_rumble = on;
      note(m, "checkbox", "rumble");
      ImGui::SameLine();
      ImGui::TextColored(kDim, "%.0f%%", 100 * in.rumble);
    } else {
      ImGui::TextColored(kDim, "this pad has no rumble");
    }
  }
  static constexpr const char* kRaw[6] = {"leftx",  "lefty",       "rightx",
                                          "righty", "lefttrigger", "righttrigger"};
  if (ImGui::BeginTable("deflections", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("raw");
    ImGui::TableSetupColumn("");
    ImGui::TableSetupColumn("mapped (task axis)", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableHeadersRow();
    for (int a = 0; a < 6; ++a) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(kDim, "%s", kRaw[a]);
      ImGui::TableNextColumn();
      ImGui::Text("%+.2f", in.raw[static_cast<size_t>(a)]);
      ImGui::TableNextColumn();
      const double d = std::clamp(in.deflection[static_cast<size_t>(a)], -1.0, 1.0);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%s %+.2f", kAxisNames[a], d);
      ImGui::ProgressBar(static_cast<float>((d + 1) / 2), ImVec2(-1, ImGui::GetFontSize() * 1.1f),
                         buf);
    }
    ImGui::EndTable();
  }
  if (ImGui::TreeNode("mapping")) {
    if (ImGui::BeginTable("axes map", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
      ImGui::TableSetupColumn("task axis");
      ImGui::TableSetupColumn("source");
      ImGui::TableSetupColumn("scale");
      ImGui::TableHeadersRow();
      for (const auto& l : in.axes) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(l.what.c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(l.source.c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%+g", l.scale);
      }
      ImGui::EndTable();
    }
    if (ImGui::BeginTable("action map", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
      ImGui::TableSetupColumn("action");
      ImGui::TableSetupColumn("buttons / keys");
      ImGui::TableHeadersRow();
      for (const auto& l : in.actions) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(l.what.c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(l.source.c_str());
      }
      ImGui::EndTable();
    }
    ImGui::TreePop();
  }
}

void timingPanel(const UiModel& m) {
  ImGui::TextColored(kDim, "over the last %.1f s", m.timing_window_s);
  if (ImGui::BeginTable("timing", 5, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("routine");
    ImGui::TableSetupColumn("mean us");
    ImGui::TableSetupColumn("p99 us");
    ImGui::TableSetupColumn("max us");
    ImGui::TableSetupColumn("MC3200 us");
    ImGui::TableHeadersRow();
    for (const auto& r : m.timing) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r.routine.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", r.mean_us);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", r.p99_us);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", r.max_us);
      ImGui::TableNextColumn();
      if (r.mc3200_us >= 0) {
        ImGui::TextColored(kDim, "%.0f", r.mc3200_us);
      } else {
        ImGui::TextColored(kDim, "-");
      }
    }
    ImGui::EndTable();
  }
  const double load = m.cycle_period_us > 0 ? m.cycle_mean_us / m.cycle_period_us : 0;
  ImGui::Text("cycle %.1f us of %.1f us (%.0f%%)", m.cycle_mean_us, m.cycle_period_us, 100 * load);
  ImGui::Text("jitter p50 %.1f  p99 %.1f  max %.1f us", m.jitter_p50_us, m.jitter_p99_us,
              m.jitter_max_us);
  ImGui::TextColored(m.overruns ? kBad : ImGui::GetStyleColorVec4(ImGuiCol_Text),
                     "overruns %llu of %llu cycles", static_cast<unsigned long long>(m.overruns),
                     static_cast<unsigned long long>(m.cycles));
  ImGui::Text("real-time factor %.2f", m.realtime_factor);
  ImGui::Text("UI frame %.1f ms (%.0f fps)", m.ui_frame_ms, m.ui_fps);
}

void plotsPanel(UiModel& m) {
  m.plot_axis = std::clamp(m.plot_axis, 0, control::kAxes - 1);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 4);
  ImGui::Combo("axis", &m.plot_axis, kAxisNames, control::kAxes);
  ImGui::SameLine();
  PlotState& master = m.force_plot;
  const double t_last = m.history.empty() ? 0.0 : m.history.back().t;
  if (ImGui::Checkbox("pause", &master.paused) && master.paused) master.paused_end = t_last;
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
  float w = static_cast<float>(master.window_s);
  if (ImGui::SliderFloat("window", &w, 0.5f, 60.f, "%.1f s", ImGuiSliderFlags_Logarithmic)) {
    master.window_s = std::clamp(static_cast<double>(w), 0.1, 600.0);
  }
  for (PlotState* s : {&m.fdot_plot, &m.motion_plot, &m.mode_plot, &m.internals_plot}) {
    s->paused = master.paused;
    s->paused_end = master.paused_end;
    s->window_s = master.window_s;
  }
  m.mode_plot.auto_y = false;
  m.mode_plot.y_min = -0.15;
  m.mode_plot.y_max = 1.15;
  ImGui::SameLine();
  ImGui::TextColored(kDim, "%d samples", m.history.size());

  const int ax = m.plot_axis;
  const bool rot = ax >= 3;
  const SeriesSource ref{&m.history, ax, &TelemetrySample::ref_force},
      mez{&m.history, ax, &TelemetrySample::mez_force},
      filt{&m.history, ax, &TelemetrySample::filter_force},
      tru{&m.history, ax, &TelemetrySample::true_force},
      fdot{&m.history, ax, &TelemetrySample::fdot}, vel{&m.history, ax, &TelemetrySample::mez_xvel},
      pos{&m.history, ax, &TelemetrySample::mez_p};
  const int n = m.history.size();
  auto series = [n](const char* name, ImU32 c, const SeriesSource& s) {
    PlotSeries p;
    p.name = name;
    p.color = c;
    p.count = n;
    p.user = &s;
    p.time = sampleTime;
    p.value = sampleValue;
    return p;
  };
  // The reference run's columns of this axis, drawn first (under the live lines).
  const ReferenceRun* rr = m.reference ? &*m.reference : nullptr;
  const auto axi = static_cast<std::size_t>(ax);
  const GhostSource g_ref{rr, rr ? &rr->ref[axi] : nullptr},
      g_mez{rr, rr ? &rr->mez[axi] : nullptr}, g_filt{rr, rr ? &rr->filt[axi] : nullptr},
      g_tru{rr, rr ? &rr->tru[axi] : nullptr}, g_fdot{rr, rr ? &rr->fdot[axi] : nullptr},
      g_vel{rr, rr ? &rr->xvel[axi] : nullptr}, g_pos{rr, rr ? &rr->pos[axi] : nullptr};
  auto ghost = [rr](const char* name, ImU32 c, const GhostSource& g) {
    PlotSeries p;
    p.name = name;
    p.color = ghostOf(c);
    p.count = rr ? rr->size() : 0;
    p.user = &g;
    p.time = ghostTime;
    p.value = ghostValue;
    p.ghost = true;
    return p;
  };
  std::vector<PlotSeries> forces, fd, motion;
  if (rr) {
    forces = {ghost("RefForc (reference)", kColRefForc, g_ref),
              ghost("MezForc (reference)", kColMezForc, g_mez),
              ghost("Filter_Forc (reference)", kColFilterForc, g_filt),
              ghost("TrueForc (reference)", kColTrueForc, g_tru)};
    fd = {ghost("Fdot (reference)", kColFdot, g_fdot)};
    motion = {ghost("MezXVel (reference)", kColMezXVel, g_vel),
              ghost("MezP (reference)", kColMezP, g_pos)};
  }
  for (const PlotSeries& p :
       {series("RefForc", kColRefForc, ref), series("MezForc", kColMezForc, mez),
        series("Filter_Forc", kColFilterForc, filt), series("TrueForc", kColTrueForc, tru)})
    forces.push_back(p);
  fd.push_back(series("Fdot", kColFdot, fdot));
  motion.push_back(series("MezXVel", kColMezXVel, vel));
  motion.push_back(series("MezP", kColMezP, pos));
  // SHybrid of the plotted axis, a step trace under the force plot.
  PlotSeries mode;
  mode.name = "SHybrid";
  mode.color = kColSHybrid;
  mode.count = n;
  mode.user = &m.history;
  mode.time = [](const void* u, int i) { return (*static_cast<const SampleRing*>(u))[i].t; };
  mode.step = true;
  static int mode_axis = 2;  // read by the accessor below (ImGui is single-threaded)
  mode_axis = ax;
  mode.value = [](const void* u, int i) {
    return (*static_cast<const SampleRing*>(u))[i].mode.force(mode_axis) ? 1.0 : 0.0;
  };
  std::vector<PlotSeries> modes;
  if (rr) {
    PlotSeries g;
    g.name = "SHybrid (reference)";
    g.color = ghostOf(kColSHybrid);
    g.count = rr->size();
    g.user = rr;
    g.time = [](const void* u, int i) {
      return static_cast<const ReferenceRun*>(u)->t[static_cast<std::size_t>(i)];
    };
    g.value = [](const void* u, int i) {
      return (static_cast<const ReferenceRun*>(u)->shybrid[static_cast<std::size_t>(i)] >>
              mode_axis) &
                     1u
                 ? 1.0
                 : 0.0;
    };
    g.step = true;
    g.ghost = true;
    modes.push_back(g);
  }
  modes.push_back(mode);
  // The running strategy's internals (integrator, phase...).
  std::array<PlotSeries, 4> internals{};
  int n_int = 0;
  static constexpr ImU32 kIntCols[4] = {IM_COL32(200, 160, 255, 255), IM_COL32(255, 120, 180, 255),
                                        IM_COL32(120, 255, 200, 255), IM_COL32(255, 255, 120, 255)};
  for (std::size_t k = 0; k < m.internal_names.size() && k < internals.size(); ++k) {
    PlotSeries& p = internals[k];
    p.name = m.internal_names[k].c_str();
    p.color = kIntCols[k];
    p.count = n;
    p.user = &m.history;
    p.time = mode.time;
    switch (k) {
      case 0:
        p.value = [](const void* u, int i) {
          return (*static_cast<const SampleRing*>(u))[i].internals[0];
        };
        break;
      case 1:
        p.value = [](const void* u, int i) {
          return (*static_cast<const SampleRing*>(u))[i].internals[1];
        };
        break;
      case 2:
        p.value = [](const void* u, int i) {
          return (*static_cast<const SampleRing*>(u))[i].internals[2];
        };
        break;
      default:
        p.value = [](const void* u, int i) {
          return (*static_cast<const SampleRing*>(u))[i].internals[3];
        };
        break;
    }
    ++n_int;
  }
  std::vector<PlotMarker> marks;
  marks.reserve(m.marks.size());
  for (const auto& e : m.marks) marks.push_back({e.t, e.label.c_str(), e.color});

  const float avail = ImGui::GetContentRegionAvail().x;
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  const float wf = (avail - 3 * spacing) * 0.36f, wd = (avail - 3 * spacing) * 0.18f,
              wm = (avail - 3 * spacing) * 0.24f, wi = avail - 3 * spacing - wf - wd - wm;
  const float h = ImGui::GetContentRegionAvail().y;
  const float h_mode =
      std::clamp(h * 0.3f, ImGui::GetFontSize() * 4.5f, ImGui::GetFontSize() * 6.f);
  ImGui::BeginGroup();
  m.last_force_plot = scrollPlot("force", forces, m.force_plot,
                                 ImVec2(wf, h - h_mode - ImGui::GetStyle().ItemSpacing.y),
                                 rot ? "N m" : "N", false, marks);
  m.last_mode_plot =
      scrollPlot("shybrid", modes, m.mode_plot, ImVec2(wf, h_mode), "", false, marks, false);
  ImGui::EndGroup();
  ImGui::SameLine();
  m.last_fdot_plot = scrollPlot("fdot", fd, m.fdot_plot, ImVec2(wd, h), rot ? "N m/s" : "N/s",
                                false, marks, false);
  ImGui::SameLine();
  m.last_motion_plot = scrollPlot("motion", motion, m.motion_plot, ImVec2(wm, h),
                                  rot ? "rad, rad/s" : "m, m/s", false, marks, false);
  ImGui::SameLine();
  scrollPlot("internals", std::span<const PlotSeries>(internals.data(), static_cast<size_t>(n_int)),
             m.internals_plot, ImVec2(wi, h), n_int > 0 ? "law internals" : "no internals", false,
             marks, false);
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
  const std::string title = "Stability map: " + m.sweep_name + "###stability map";
  if (ImGui::Begin(title.c_str(), &m.sweep_window, ImGuiWindowFlags_NoSavedSettings)) {
    ImGui::TextColored(kDim, "click a cell to load its point (its worst run) into the session");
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
      if (i < m.sweep_cells.size()) ImGui::SetTooltip("%s", m.sweep_cells[i].c_str());
      if (hit.clicked) req.load_sweep_cell = std::array<int, 2>{hit.col, hit.row};
    }
  }
  ImGui::End();
}

void drawPanels(UiModel& m, const FrameLayout& l, UiRequests& req) {
  m.widgets.clear();
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;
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
  if (ImGui::Begin("Plots", nullptr, fixed)) plotsPanel(m);
  ImGui::End();
  sweepWindow(m, req);
}

}  // namespace forcelab::ui
