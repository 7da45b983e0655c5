#include "app/python/scenario_values.hpp"

#include <string>

#include "app/runtime/simulation.hpp"
#include "control/model/arm_model.hpp"
#include "control/stack/safety_filter.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::python {

namespace py = pybind11;

namespace {

template <typename V>
py::list listOf(const V& v, int n) {
  py::list out;
  for (int i = 0; i < n; ++i) out.append(v[i]);
  return out;
}
py::list listOf(const control::VecJ& v) { return listOf(v, static_cast<int>(v.size())); }

/// A gain as a number (scalar gains) or a list (per axis, per joint, a vector).
py::object gainValue(const control::ParamSpec& p, const control::GainValue& v) {
  if (p.shape == control::GainShape::kScalar && v.size() == 1) return py::float_(v[0]);
  return listOf(v, static_cast<int>(v.size()));
}

py::dict gainsAsWritten(const control::StrategyInfo* info,
                        const std::map<std::string, control::GainValue>& gains) {
  py::dict d;
  for (const auto& [name, v] : gains) {
    const int i = info != nullptr ? control::paramIndex(*info, name) : -1;
    if (i >= 0)
      d[py::str(name)] = gainValue(info->params[static_cast<std::size_t>(i)], v);
    else
      d[py::str(name)] = listOf(v);
  }
  return d;
}

/// The gains a run starts with: every gain of the strategy that exists on this arm.
py::dict startGains(const app::Scenario& sc) {
  py::dict d;
  const control::StrategyInfo* info = control::findStrategy(sc.controller.type);
  if (info == nullptr || !sc.arm.desc) return gainsAsWritten(info, sc.controller.gains);
  const control::ArmModel model = control::buildModel(*sc.arm.desc);
  control::ArmData data = control::makeData(model);
  control::massMatrix(model, data, sc.arm.q0);
  const control::VecJ inertia = control::effectiveJointInertia(data);
  const control::ParamValues p =
      app::startParams(sc, model.nj, inertia, *info, sc.controller.gains);
  for (std::size_t i = 0; i < info->params.size(); ++i) {
    const control::ParamSpec& spec = info->params[i];
    if (spec.appliesTo(model.nj)) d[py::str(std::string(spec.name))] = gainValue(spec, p.v[i]);
  }
  return d;
}

py::dict arm(const app::Scenario& sc) {
  py::dict d;
  d["model"] = sc.arm.model;
  d["model_path"] = sc.arm.model_path;
  d["q0"] = listOf(sc.arm.q0);
  d["sensor_frame"] = sc.arm.desc ? sc.arm.desc->sensor_frame : sc.arm.sensor_frame;
  d["tool_frame"] = sc.arm.desc ? sc.arm.desc->tool_frame : sc.arm.tool_frame;
  d["tip_radius"] = sc.arm.tip_radius;
  return d;
}

py::dict hybrid(const app::HybridConfig& h) {
  py::dict d;
  py::list axes;
  for (int a = 0; a < control::kAxes; ++a)
    if (h.force_axes[static_cast<std::size_t>(a)])
      axes.append(control::kTaskAxisNames[static_cast<std::size_t>(a)]);
  d["force_axes"] = axes;
  d["to_force"] = h.to_force;
  d["from_force"] = h.from_force;
  d["switching"] = h.bidirectional ? "bidirectional" : "unidirectional";
  d["release_ticks"] = h.release_ticks;
  return d;
}

py::list events(const app::Scenario& sc) {
  py::list out;
  std::string running = sc.controller.type;
  for (const app::Event& e : sc.events) {
    py::dict d;
    d["t"] = e.t;
    if (e.controller) {
      running = e.controller->type;
      py::dict c;
      c["type"] = e.controller->type;
      c["gains"] = gainsAsWritten(control::findStrategy(running), e.controller->gains);
      d["controller"] = c;
    }
    if (!e.gains.empty()) d["gains"] = gainsAsWritten(control::findStrategy(running), e.gains);
    if (e.bidirectional) d["bidirectional"] = *e.bidirectional;
    if (e.thresholds) d["thresholds"] = listOf(*e.thresholds, 2);
    if (e.zero_sensor) d["zero_sensor"] = true;
    if (e.sensor_fault) d["sensor_fault"] = *e.sensor_fault;
    if (e.resolver_fault) d["resolver_fault"] = *e.resolver_fault;
    if (e.safety_stop) d["safety_stop"] = std::string(control::safetyReasonName(*e.safety_stop));
    if (e.clear_stop) d["clear_stop"] = true;
    out.append(d);
  }
  return out;
}

}  // namespace

py::dict scenarioValues(const app::Scenario& sc) {
  const int nj = sc.arm.joints();
  py::dict d;
  d["duration"] = sc.duration;
  d["seed"] = sc.seed;
  d["rates"] = py::dict(py::arg("control") = sc.rates.control, py::arg("sensor") = sc.rates.sensor,
                        py::arg("joystick") = sc.rates.joystick,
                        py::arg("interpolator") = sc.rates.interpolator,
                        py::arg("physics") = sc.rates.physics);
  d["arm"] = arm(sc);
  d["actuator"] = py::dict(py::arg("torque_scale") = sc.actuator.torque_scale,
                           py::arg("torque_limit") = listOf(sc.actuator.torque_limit),
                           py::arg("friction") = listOf(sc.actuator.friction),
                           py::arg("viscous") = listOf(sc.actuator.viscous));
  d["sensor"] = py::dict(py::arg("noise") = sc.sensor.noise, py::arg("drop") = sc.sensor.drop,
                         py::arg("torque_noise_arm") = sc.sensor.torque_noise_arm,
                         py::arg("resolver_bits") = sc.sensor.resolver_bits);
  d["surface"] =
      py::dict(py::arg("type") = sc.surface.type, py::arg("stiffness") = sc.surface.stiffness,
               py::arg("damping") = sc.surface.damping, py::arg("friction") = sc.surface.friction,
               py::arg("position") = listOf(sc.surface.position, 3),
               py::arg("size") = listOf(sc.surface.size, 3));
  d["teleop"] = py::dict(
      py::arg("max_speed") = sc.teleop.max_speed, py::arg("max_turn") = sc.teleop.max_turn,
      py::arg("max_force") = sc.teleop.max_force, py::arg("max_torque") = sc.teleop.max_torque);
  d["filters"] = py::dict(py::arg("velocity_window") = listOf(sc.filters.velocity_window, nj),
                          py::arg("force_cutoff") = sc.filters.force_cutoff);
  d["controller"] =
      py::dict(py::arg("type") = sc.controller.type, py::arg("gains") = startGains(sc));
  d["hybrid"] = hybrid(sc.hybrid);
  d["safety"] =
      py::dict(py::arg("max_force") = sc.safety.max_force,
               py::arg("max_speed") = sc.safety.max_speed, py::arg("max_turn") = sc.safety.max_turn,
               py::arg("joint_speed") = listOf(sc.safety.joint_speed),
               py::arg("torque_rate") = sc.safety.torque_rate,
               py::arg("overrun_limit") = sc.safety.overrun_limit);
  d["log"] = py::dict(py::arg("memory_mb") = sc.log.memory_mb);
  py::list input;
  for (const app::InputEntry& e : sc.input)
    input.append(py::dict(py::arg("t") = e.t, py::arg("axes") = listOf(e.axes, 6)));
  d["input"] = input;
  d["events"] = events(sc);
  return d;
}

}  // namespace forcelab::python
