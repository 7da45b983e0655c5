#include "app/python/scenario_values.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "app/config/scenario_keys.hpp"
#include "app/config/validate.hpp"
#include "app/config/yaml_load.hpp"
#include "app/runtime/simulation.hpp"
#include "control/model/arm_model.hpp"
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

/// A scalar the key table's writer emitted, as the Python value it stands for.
py::object scalarOf(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return py::str(s);  // quoted: a string
  if (s == "true") return py::bool_(true);
  if (s == "false") return py::bool_(false);
  if (s == "~" || s == "null") return py::none();
  long long i = 0;
  if (app::cfg::parseInt(s, i)) return py::int_(i);
  double x = 0;
  if (app::cfg::parseDouble(s, x)) return py::float_(x);
  return py::str(s);
}

py::object toPython(const YAML::Node& n) {
  if (n.IsMap()) {
    py::dict d;
    for (auto it = n.begin(); it != n.end(); ++it)
      d[py::str(it->first.Scalar())] = toPython(it->second);
    return d;
  }
  if (n.IsSequence()) {
    py::list l;
    for (const YAML::Node& e : n) l.append(toPython(e));
    return l;
  }
  if (n.IsScalar()) return scalarOf(n);
  return py::none();
}

}  // namespace

py::dict scenarioValues(const app::Scenario& sc) {
  // Every key the scenario sets, through the key table's own writer (the one loop over its rows),
  // read back by the one bounded YAML reader every YAML of the program goes through.
  app::YamlLimits lim;
  lim.marks = false;
  app::ConfigError err;
  const auto node = app::loadYamlText(app::scenarioYaml(sc, ""), "<scenario values>", lim, err);
  if (!node) throw std::runtime_error(err.str());
  py::dict d = toPython(*node).cast<py::dict>();
  // What a run starts with where the file may leave it to the arm: every gain of the strategy
  // (app::startParams), and the frames the loader chose.
  py::dict controller = d.contains("controller") ? py::dict(d["controller"]) : py::dict();
  controller["type"] = sc.controller.type;
  controller["gains"] = startGains(sc);
  d["controller"] = controller;
  if (sc.arm.desc) {
    py::dict arm = d.contains("arm") ? py::dict(d["arm"]) : py::dict();
    arm["sensor_frame"] = sc.arm.desc->sensor_frame;
    arm["tool_frame"] = sc.arm.desc->tool_frame;
    d["arm"] = arm;
  }
  return d;
}

}  // namespace forcelab::python
