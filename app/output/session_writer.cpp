#include "app/output/session_writer.hpp"

#include <charconv>
#include <filesystem>

#include "app/config/expectations.hpp"
#include "app/config/scenario_keys.hpp"
#include "app/config/yaml_load.hpp"
#include "app/output/atomic_file.hpp"

namespace forcelab::app {

namespace {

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

/// Every gain of `info` that exists on the arm, as the parser takes it back exactly.
std::map<std::string, control::GainValue> allGains(const control::StrategyInfo& info,
                                                   const control::ParamValues& p, int joints) {
  std::map<std::string, control::GainValue> g;
  for (std::size_t i = 0; i < info.params.size(); ++i)
    if (info.params[i].appliesTo(joints)) g[std::string(info.params[i].name)] = p.v[i];
  return g;
}

/// The gains a change sets, relative to those running (the replay applies it on top of them): the
/// ones that differ, or the first, so that a change that changed nothing is still an event.
std::map<std::string, control::GainValue> changedGains(const control::StrategyInfo& info,
                                                       const control::ParamValues& before,
                                                       const control::ParamValues& after,
                                                       int joints) {
  std::map<std::string, control::GainValue> g;
  const std::string* first = nullptr;
  std::string first_name;
  for (std::size_t i = 0; i < info.params.size(); ++i) {
    if (!info.params[i].appliesTo(joints)) continue;
    const std::string name(info.params[i].name);
    if (first == nullptr) {
      first_name = name;
      first = &first_name;
    }
    const auto& a = before.v[i];
    const auto& b = after.v[i];
    if (a.size() != b.size() || a != b) g[name] = b;
  }
  if (g.empty() && first != nullptr) {
    const int k = control::paramIndex(info, *first);
    g[*first] = after.v[static_cast<std::size_t>(k)];
  }
  return g;
}

/// The event an applied action was (the inverse of Simulation::create's events).
Event eventOf(const act::Action& action, double t, int& running, control::ParamValues& params,
              int joints) {
  const auto& all = control::strategies();
  Event ev;
  ev.t = t;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, act::Switch>) {
          running = x.type;
          params = x.params;
          const auto& info = all[static_cast<std::size_t>(x.type)];
          ControllerConfig c;
          c.type = std::string(info.type);
          c.gains = allGains(info, x.params, joints);
          ev.controller = std::move(c);
        } else if constexpr (std::is_same_v<T, act::Gains>) {
          ev.gains = changedGains(all[static_cast<std::size_t>(running)], params, x.params, joints);
          params = x.params;
        } else if constexpr (std::is_same_v<T, act::Bidirectional>) {
          ev.bidirectional = x.on;
        } else if constexpr (std::is_same_v<T, act::Thresholds>) {
          ev.thresholds = std::array<double, 2>{x.to_force, x.from_force};
        } else if constexpr (std::is_same_v<T, act::ZeroSensor>) {
          ev.zero_sensor = true;
        } else if constexpr (std::is_same_v<T, act::SafetyStop>) {
          ev.safety_stop = x.reason == control::SafetyReason::kWatchdog
                               ? control::SafetyReason::kWatchdog
                               : control::SafetyReason::kOperator;
        } else if constexpr (std::is_same_v<T, act::ClearStop>) {
          ev.clear_stop = true;
        } else if constexpr (std::is_same_v<T, act::PlantFault>) {
          (x.part == act::PlantFault::Part::kForceSensor ? ev.sensor_fault : ev.resolver_fault) =
              x.on;
        } else {
          static_assert(sizeof(T) == 0, "every action has its scenario event");
        }
      },
      action);
  return ev;
}

}  // namespace

Scenario sessionScenario(const Simulation& sim) {
  Scenario sc = sim.scenario();
  const SessionRecord* rec = sim.record();
  const int nj = sim.joints();
  const double rate = sc.rates.control;
  auto t = [&](long cycle) { return static_cast<double>(cycle - rec->first_cycle) / rate; };
  // The session's length: as many cycles as it ran (a scenario runs floor(duration rate) + 1).
  const long cycles = sim.cycleIndex() - rec->first_cycle;
  sc.duration = cycles > 1 ? static_cast<double>(cycles - 1) / rate : 1.0 / rate;
  sc.arm.model = modelPath(sc);
  // Frames the scenario left to the loader are chosen again the same way (they stay empty).
  const auto& start = control::strategies()[static_cast<std::size_t>(sim.recordStartType())];
  sc.controller = ControllerConfig{};
  sc.controller.type = std::string(start.type);
  sc.controller.gains = allGains(start, sim.recordStartParams(), nj);
  // Only what took effect in a cycle the session ran (an action at the close never did).
  const long last = rec->first_cycle + cycles;
  sc.input.clear();
  for (const auto& in : rec->inputs)
    if (in.cycle < last) sc.input.push_back(InputEntry{t(in.cycle), in.axes});
  sc.events.clear();
  int running = sim.recordStartType();
  control::ParamValues params = sim.recordStartParams();
  for (const auto& a : rec->actions)
    if (a.cycle < last) sc.events.push_back(eventOf(a.action, t(a.cycle), running, params, nj));
  // The scenario's checks that still hold for the session: one whose window or event the session
  // does not reach (it is shorter, or has other events) is left out, since the reader would
  // refuse it.
  std::vector<Expectation> kept;
  for (const Expectation& e : sc.expect) {
    ConfigError err;
    YamlLimits lim;
    lim.marks = false;
    const std::optional<YAML::Node> n = loadYamlText(e.source, "expect", lim, err);
    if (!n) continue;
    YAML::Node list(YAML::NodeType::Sequence);
    list.push_back(*n);
    try {
      (void)parseExpectations(cfg::Val(list, "expect", e.line), sc);
      kept.push_back(e);
    } catch (const cfg::Fail&) {
    }
  }
  sc.expect = std::move(kept);
  return sc;
}

std::string sessionScenarioText(const Simulation& sim, const std::string& note,
                                std::size_t* nodes) {
  const std::string comment =
      "forcelab session, recorded in the desktop app" + (note.empty() ? "" : ": " + note) +
      "\nReplay: forcelab --headless --scenario THIS_FILE --out DIR (the same log.csv); against"
      "\nanother strategy: --set controller.type=NAME (its own recorded gain changes dropped).";
  return scenarioYaml(sessionScenario(sim), comment, nodes);
}

bool writeSessionScenario(const Simulation& sim, const std::string& path, std::string& err,
                          std::string* warning) {
  const SessionRecord* rec = sim.record();
  if (rec == nullptr) {
    err = "cannot save the session to " + path + ": this run keeps no session record";
    return false;
  }
  std::size_t nodes = 0;
  const std::string text = sessionScenarioText(sim, sim.scenario().file, &nodes);
  // What the reader would refuse is not written: the replay must read what the writer writes.
  if (text.size() > kMaxScenarioBytes || nodes > kMaxScenarioNodes) {
    err = "cannot save the session to " + path + ": it is " + std::to_string(text.size()) +
          " bytes and " + std::to_string(nodes) + " YAML nodes; a scenario, and so the replay, " +
          "is at most " + std::to_string(kMaxScenarioBytes) + " bytes and " +
          std::to_string(kMaxScenarioNodes) + " nodes (save sooner: Reset starts a new record)";
    return false;
  }
  if (warning != nullptr && (rec->inputs_lost > 0 || rec->actions_lost > 0))
    *warning = "the session record is incomplete (" + std::to_string(rec->inputs_lost) +
               " inputs and " + std::to_string(rec->actions_lost) +
               " actions beyond its capacity): the replay will differ";
  return writeFileAtomic(path, text, err);
}

}  // namespace forcelab::app
