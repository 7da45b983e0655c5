#include "app/output/session_writer.hpp"

#include <charconv>
#include <filesystem>

#include "app/output/atomic_file.hpp"

namespace forcelab::app {

namespace {

/// Shortest round-trip form (the parser reads back the same double).
std::string num(double v) {
  char buf[32];
  if (v == 0) v = 0;
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

template <class V>
std::string list(const V& v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

/// A gain as the parser takes it back exactly: a number for a scalar, else the full list.
std::string gainValue(const control::ParamSpec& spec, const control::GainValue& v) {
  if (spec.shape == control::GainShape::kScalar) return num(v.size() > 0 ? v[0] : 0.0);
  return list(v, static_cast<int>(v.size()));
}

/// The gains that exist on an arm of `joints` joints (the posture gains only on redundant arms).
std::string gainsMap(const control::StrategyInfo& info, const control::ParamValues& p, int joints) {
  std::string s = "{";
  bool first = true;
  for (std::size_t i = 0; i < info.params.size(); ++i) {
    if (!info.params[i].appliesTo(joints)) continue;
    s += (first ? "" : ", ") + std::string(info.params[i].name) + ": " +
         gainValue(info.params[i], p.v[i]);
    first = false;
  }
  return s + "}";
}

/// The model path as the parser resolves it from anywhere: relative to forcelab's asset folder's
/// parent when it lies inside the assets ("assets/arms/x.urdf"), else absolute.
std::string modelPath(const Scenario& sc) {
  namespace fs = std::filesystem;
  const fs::path m = fs::path(sc.arm.model_path).lexically_normal();
  const fs::path assets = fs::path(FORCELAB_ASSET_DIR).lexically_normal();
  const fs::path rel = m.lexically_relative(assets);
  if (!rel.empty() && *rel.begin() != "..") return (fs::path("assets") / rel).string();
  return m.string();
}

}  // namespace

std::string sessionScenarioText(const Simulation& sim, const std::string& note) {
  const Scenario& sc = sim.scenario();
  const SessionRecord* rec = sim.record();
  const int nj = sim.joints();
  const double rate = sc.rates.control;
  const auto& all = control::strategies();
  auto t = [&](long cycle) { return num(static_cast<double>(cycle - rec->first_cycle) / rate); };
  // The session's length: as many cycles as it ran (a scenario runs floor(duration rate) + 1).
  const long cycles = sim.cycleIndex() - rec->first_cycle;
  std::string s;
  s += "# forcelab session, recorded in the desktop app" + (note.empty() ? "" : ": " + note) + "\n";
  s += "# Replay: forcelab --headless --scenario THIS_FILE --out DIR (the same log.csv); against\n";
  s += "# another strategy: --set controller.type=NAME (its own recorded gain changes dropped).\n";
  s += "duration: " + num(cycles > 1 ? static_cast<double>(cycles - 1) / rate : 1.0 / rate) + "\n";
  s += "seed: " + std::to_string(sc.seed) + "\n";
  s += "rates: {control: " + num(sc.rates.control) + ", sensor: " + num(sc.rates.sensor) +
       ", joystick: " + num(sc.rates.joystick) + ", interpolator: " + num(sc.rates.interpolator) +
       ", physics: " + num(sc.rates.physics) + "}\n";
  s += "arm: {model: \"" + modelPath(sc) + "\", q0: " + list(sc.arm.q0, nj);
  // Frames the scenario left to the loader are chosen again the same way.
  if (!sc.arm.sensor_frame.empty()) s += ", sensor_frame: \"" + sc.arm.sensor_frame + "\"";
  if (!sc.arm.tool_frame.empty()) s += ", tool_frame: \"" + sc.arm.tool_frame + "\"";
  s += ", tip_radius: " + num(sc.arm.tip_radius) + "}\n";
  s += "actuator: {torque_scale: " + num(sc.actuator.torque_scale);
  if (sc.actuator.torque_limit.size() == nj)
    s += ", torque_limit: " + list(sc.actuator.torque_limit, nj);
  if (sc.actuator.friction.size() == nj) s += ", friction: " + list(sc.actuator.friction, nj);
  if (sc.actuator.viscous.size() == nj) s += ", viscous: " + list(sc.actuator.viscous, nj);
  s += "}\n";
  s += "sensor: {noise: " + num(sc.sensor.noise) + ", drop: " + std::to_string(sc.sensor.drop) +
       ", torque_noise_arm: " + num(sc.sensor.torque_noise_arm) +
       ", resolver_bits: " + std::to_string(sc.sensor.resolver_bits) + "}\n";
  s += "surface: {type: " + sc.surface.type + ", stiffness: " + num(sc.surface.stiffness) +
       ", damping: " + num(sc.surface.damping) + ", friction: " + num(sc.surface.friction) +
       ", position: " + list(sc.surface.position, 3) + ", size: " + list(sc.surface.size, 3) +
       "}\n";
  s += "teleop: {max_speed: " + num(sc.teleop.max_speed) +
       ", max_turn: " + num(sc.teleop.max_turn) + ", max_force: " + num(sc.teleop.max_force) +
       ", max_torque: " + num(sc.teleop.max_torque) + "}\n";
  s += "filters: {velocity_window: [";
  for (int j = 0; j < nj; ++j)
    s += (j ? ", " : "") + std::to_string(sc.filters.velocity_window[static_cast<std::size_t>(j)]);
  s += "], force_cutoff: " + num(sc.filters.force_cutoff) + "}\n";
  const auto& start = all[static_cast<std::size_t>(sim.recordStartType())];
  s += "controller: {type: " + std::string(start.type) +
       ", gains: " + gainsMap(start, sim.recordStartParams(), nj) + "}\n";
  s += "hybrid: {force_axes: [";
  bool first = true;
  for (int i = 0; i < control::kAxes; ++i) {
    if (!sc.hybrid.force_axes[static_cast<std::size_t>(i)]) continue;
    s += (first ? "" : ", ") + std::string(control::kTaskAxisNames[static_cast<std::size_t>(i)]);
    first = false;
  }
  s += "], to_force: " + num(sc.hybrid.to_force) + ", from_force: " + num(sc.hybrid.from_force) +
       ", switching: " + (sc.hybrid.bidirectional ? "bidirectional" : "unidirectional") +
       ", release_ticks: " + std::to_string(sc.hybrid.release_ticks) + "}\n";
  s += "safety: {max_force: " + num(sc.safety.max_force) +
       ", max_speed: " + num(sc.safety.max_speed) + ", max_turn: " + num(sc.safety.max_turn);
  if (sc.safety.joint_speed.size() == nj) s += ", joint_speed: " + list(sc.safety.joint_speed, nj);
  s += ", torque_rate: " + num(sc.safety.torque_rate) +
       ", overrun_limit: " + std::to_string(sc.safety.overrun_limit) +
       ", unload_force: " + num(sc.safety.unload_force) + "}\n";
  s += "log: {memory_mb: " + num(sc.log.memory_mb) + "}\n";
  s += "input:\n";
  if (rec->inputs.empty()) s += "  []\n";
  // Only what took effect in a cycle the session ran (an action at the close never did).
  const long last = rec->first_cycle + cycles;
  for (const auto& in : rec->inputs)
    if (in.cycle < last) s += "  - {t: " + t(in.cycle) + ", axes: " + list(in.axes, 6) + "}\n";
  s += "events:\n";
  if (rec->actions.empty()) s += "  []\n";
  // The gains of the strategy running at each event, to name a gain change's values.
  int running = sim.recordStartType();
  for (const auto& a : rec->actions) {
    if (a.cycle >= last) continue;
    std::string body;
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, act::Switch>) {
            running = x.type;
            const auto& info = all[static_cast<std::size_t>(x.type)];
            body = "controller: {type: " + std::string(info.type) +
                   ", gains: " + gainsMap(info, x.params, nj) + "}";
          } else if constexpr (std::is_same_v<T, act::Gains>) {
            body = "gains: " + gainsMap(all[static_cast<std::size_t>(running)], x.params, nj);
          } else if constexpr (std::is_same_v<T, act::Bidirectional>) {
            body = std::string("bidirectional: ") + (x.on ? "true" : "false");
          } else if constexpr (std::is_same_v<T, act::Thresholds>) {
            body = "thresholds: [" + num(x.to_force) + ", " + num(x.from_force) + "]";
          } else if constexpr (std::is_same_v<T, act::ZeroSensor>) {
            body = "zero_sensor: true";
          } else if constexpr (std::is_same_v<T, act::SafetyStop>) {
            body = std::string("safety_stop: ") +
                   (x.reason == control::SafetyReason::kWatchdog ? "watchdog" : "operator");
          } else if constexpr (std::is_same_v<T, act::ClearStop>) {
            body = "clear_stop: true";
          } else if constexpr (std::is_same_v<T, act::PlantFault>) {
            body = std::string(x.part == act::PlantFault::Part::kForceSensor ? "sensor_fault: "
                                                                             : "resolver_fault: ") +
                   (x.on ? "true" : "false");
          } else {
            static_assert(sizeof(T) == 0, "every action has its scenario event");
          }
        },
        a.action);
    s += "  - {t: " + t(a.cycle) + ", " + body + "}\n";
  }
  return s;
}

bool writeSessionScenario(const Simulation& sim, const std::string& path, std::string& err,
                          std::string* warning) {
  const SessionRecord* rec = sim.record();
  if (rec == nullptr) {
    err = "cannot save the session to " + path + ": this run keeps no session record";
    return false;
  }
  if (warning != nullptr && (rec->inputs_lost > 0 || rec->actions_lost > 0))
    *warning = "the session record is incomplete (" + std::to_string(rec->inputs_lost) +
               " inputs and " + std::to_string(rec->actions_lost) +
               " actions beyond its capacity): the replay will differ";
  return writeFileAtomic(path, sessionScenarioText(sim, sim.scenario().file), err);
}

}  // namespace forcelab::app
