#include "app/front/ui_bridge.hpp"

#ifdef FORCELAB_HAVE_UI

namespace forcelab::app {

ui::Scene sceneOf(const Simulation& sim) {
  ui::Scene s;
  s.arm = &sim.arm();
  const physics::SurfaceSpec& sc = sim.scenario().surface;
  control::Iso3 box = sim.worldToTask();
  box.translate(control::Vec3(0, 0, 0.5 * sc.size.z()));
  s.surface_pose = box;
  s.surface_size = sc.size;
  return s;
}

ui::Snapshot snapshotOf(const LiveFrame& f, const Simulation& sim) {
  ui::Snapshot s;
  s.t = f.t;
  s.link_pose = f.link_pose;
  s.sensor_pose = f.sensor_pose;
  s.tool_pose = f.tool_pose;
  s.world_to_task = sim.worldToTask();
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.f_m[i] = f.sig.mez_forc[k];
    s.f_c[i] = f.sig.ref_forc[k];
    s.true_force[i] = f.true_force[k];
  }
  s.contact = f.contact;
  s.contact_point = f.contact_point;
  s.mode = f.sig.shybrid;
  const auto& all = control::strategies();
  s.controller = f.strategy >= 0 && f.strategy < static_cast<int>(all.size())
                     ? std::string(all[static_cast<size_t>(f.strategy)].type)
                     : std::string();
  s.safety_stop = f.safety != control::SafetyReason::kNone;
  return s;
}

ui::TelemetrySample sampleOf(const TelemetryPoint& p) {
  ui::TelemetrySample s;
  s.t = p.t;
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.ref_force[i] = p.sig.ref_forc[k];
    s.mez_force[i] = p.sig.mez_forc[k];
    s.filter_force[i] = p.sig.filter_forc[k];
    s.fdot[i] = p.sig.fdot[k];
    s.mez_xvel[i] = p.sig.mez_xvel[k];
    s.mez_p[i] = p.sig.mez_p[k];
    s.true_force[i] = p.true_force[k];
  }
  s.mode = p.sig.shybrid;
  for (std::size_t k = 0; k < s.internals.size(); ++k) s.internals[k] = p.internals[k];
  s.strategy = p.strategy;
  return s;
}

ui::EventMark markOf(const Marker& m) {
  ui::EventMark e;
  e.t = m.t;
  e.label = act::markerText(m.event, m.arg, m.strategy);
  const std::uint32_t c = act::eventInfo(m.event).rgba;
  e.color = IM_COL32((c >> 24) & 0xFF, (c >> 16) & 0xFF, (c >> 8) & 0xFF, c & 0xFF);
  return e;
}

void fillModel(ui::UiModel& m, const LiveFrame& f, const Simulation& sim, const TimingStats* rt) {
  if (m.strategies.empty()) m.strategies = ui::strategyEntries();
  const ui::Snapshot snap = snapshotOf(f, sim);
  ui::updateFromSnapshot(m, snap);
  m.active = snap.controller;
  m.active_type = f.strategy;
  m.instance = f.instance;
  m.gains = f.gains;
  m.joints = sim.joints();
  if (const control::StrategyInfo* info = control::findStrategy(m.active))
    m.defaults = sim.paramsFor(*info, {});
  m.force_axes = sim.scenario().hybrid.force_axes;
  m.to_force = f.to_force;
  m.from_force = f.from_force;
  m.bidirectional = f.bidirectional;
  const auto& all = control::strategies();
  m.internal_names.clear();
  if (f.strategy >= 0 && f.strategy < static_cast<int>(all.size()))
    for (auto n : all[static_cast<size_t>(f.strategy)].internals) m.internal_names.emplace_back(n);
  const double rate = sim.scenario().rates.control;
  m.run.paused = f.paused;
  m.run.script_playing = f.script_playing;
  m.run.duration = sim.scenario().duration;
  m.run.recording = f.recording;
  m.run.scenario_path = sim.scenario().file;
  m.run.safety_reason = f.safety == control::SafetyReason::kNone
                            ? ""
                            : std::string(control::safetyReasonName(f.safety));
  m.run.log_rows = f.log_rows;
  m.run.log_seconds = static_cast<double>(f.log_rows) / rate;
  m.run.log_capacity_s = static_cast<double>(f.log_capacity) / rate;
  m.cycle_period_us = 1e6 / rate;
  if (rt != nullptr) {
    m.cycle_mean_us = rt->cycle_us.mean();
    m.jitter_p50_us = rt->jitter_us.percentile(0.50);
    m.jitter_p99_us = rt->jitter_us.percentile(0.99);
    m.jitter_max_us = rt->jitter_us.max();
    m.cycles = rt->cycles.load();
    m.overruns = rt->overruns.load();
  }
  for (int i = 0; i < 6; ++i) m.input.deflection[static_cast<size_t>(i)] = f.deflection[i];
}

LiveFrame frameOf(const Simulation& sim) {
  LiveFrame f;
  fillFrame(f, sim);
  return f;
}

}  // namespace forcelab::app

#endif
