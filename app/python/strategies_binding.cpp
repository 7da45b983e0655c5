// forcelab.strategies(): the strategy registry, the table --list-controllers prints.
#include <pybind11/stl.h>

#include <algorithm>

#include "app/python/binding.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::python {

namespace {

const char* shapeName(control::GainShape s) {
  switch (s) {
    case control::GainShape::kTask:
      return "task";
    case control::GainShape::kJoint:
      return "joint";
    case control::GainShape::kScalar:
      return "scalar";
    case control::GainShape::kVector:
      return "vector";
  }
  return "?";
}

py::object text(std::string_view s) {
  return s.empty() ? py::object(py::none()) : py::object(py::str(std::string(s)));
}

py::dict gain(const control::ParamSpec& p) {
  // The default as --list-controllers shows it: on a six-joint arm (or the gain's smallest arm),
  // per unit of joint inertia for the inertia-scaled joint gains.
  const control::GainValue v = control::defaultValue(p, std::max(6, p.min_joints));
  std::vector<double> def(v.data(), v.data() + v.size());
  py::dict d;
  d["name"] = std::string(p.name);
  d["unit"] = std::string(p.unit);
  d["rot_unit"] =
      text(p.rot_unit.empty() || p.rot_unit == p.unit ? std::string_view() : p.rot_unit);
  d["shape"] = shapeName(p.shape);
  d["default"] = p.shape == control::GainShape::kScalar ? py::object(py::float_(def.at(0)))
                                                        : py::object(py::cast(def));
  d["default_per_joint_inertia"] = p.scale == control::GainScale::kJointInertia;
  d["default_from"] = text(p.default_from);
  d["min"] = p.min;
  d["max"] = p.max;
  d["min_joints"] = p.min_joints;
  d["doc"] = std::string(p.doc);
  return d;
}

py::list strategies() {
  py::list out;
  for (const control::StrategyInfo& s : control::strategies()) {
    py::dict d;
    d["type"] = std::string(s.type);
    d["equation"] = std::string(s.equation);
    d["title"] = std::string(s.title);
    d["law"] = std::string(s.law);
    d["hybrid"] = s.hybrid;
    d["joint_space"] = s.joint_space;
    py::list gains;
    for (const control::ParamSpec& p : s.params) gains.append(gain(p));
    d["gains"] = gains;
    d["paper_routine"] = text(s.paper_routine);
    d["paper_us"] = s.paper_us >= 0 ? py::object(py::float_(s.paper_us)) : py::object(py::none());
    out.append(d);
  }
  return out;
}

}  // namespace

void bindStrategies(py::module_& m) { m.def("strategies", &strategies); }

}  // namespace forcelab::python
