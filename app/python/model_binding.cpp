// forcelab.Model: the controller's arm model (control/model/arm_model.hpp) from a URDF, through
// the same loader the program uses, on float64 numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "app/config/scenario.hpp"
#include "app/config/urdf_loader.hpp"
#include "app/python/binding.hpp"
#include "app/python/model_calls.hpp"
#include "control/model/paper_signals.hpp"

namespace forcelab::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

[[noreturn]] void valueError(const std::string& msg) {
  PyErr_SetString(PyExc_ValueError, msg.c_str());
  throw py::error_already_set();
}

std::string shapeText(const Array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

class Model {
 public:
  Model(const std::string& urdf, const std::optional<std::string>& sensor_frame,
        const std::optional<std::string>& tool_frame, double tip_radius) {
    app::ArmRequest req;
    req.sensor_frame = sensor_frame.value_or("");
    req.tool_frame = tool_frame.value_or("");
    req.tip_radius = tip_radius;
    std::string path = urdf;
    if (!std::filesystem::exists(path)) {
      const std::string found = app::resolvePath(urdf, "", assetDir());
      if (!found.empty()) path = found;
    }
    std::string err;
    std::optional<control::ArmDescription> desc;
    {
      py::gil_scoped_release released;
      desc = app::loadArm(path, req, err);
    }
    if (!desc) valueError(err);
    m_ = control::buildModel(*desc);
    d_ = control::makeData(m_);
    path_ = path;
  }

  [[nodiscard]] int joints() const { return m_.nj; }
  [[nodiscard]] const control::ArmModel& model() const { return m_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  py::array fk(const Array& q, const py::object& frame) {
    calls::Frame f;
    if (py::isinstance<py::int_>(frame)) {
      f.kind = calls::Frame::kLink;
      f.link = frame.cast<int>();
      if (f.link < 0 || f.link >= m_.nj)
        valueError("frame: found link " + std::to_string(f.link) + "; allowed 0.." +
                   std::to_string(m_.nj - 1) + ", \"sensor\" or \"tool\"");
    } else {
      const std::string name = frame.cast<std::string>();
      if (name == "sensor") {
        f.kind = calls::Frame::kSensor;
      } else if (name != "tool") {
        valueError("frame: found '" + name + "'; allowed \"tool\", \"sensor\" or a link index 0.." +
                   std::to_string(m_.nj - 1));
      }
    }
    py::array_t<double> out({4, 4});
    calls::fk(m_, d_, jointArg("q", q), f, out.mutable_data());
    return out;
  }
  py::array jacobian(const Array& q) {
    py::array_t<double> out({6, m_.nj});
    calls::jacobian(m_, d_, jointArg("q", q), out.mutable_data());
    return out;
  }
  py::array rnea(const Array& q, const Array& qd, const Array& qdd, bool with_gravity) {
    py::array_t<double> out(m_.nj);
    calls::rnea(m_, d_, jointArg("q", q), jointArg("qd", qd), jointArg("qdd", qdd), with_gravity,
                out.mutable_data());
    return out;
  }
  py::array gravity(const Array& q) {
    py::array_t<double> out(m_.nj);
    calls::gravity(m_, d_, jointArg("q", q), out.mutable_data());
    return out;
  }
  py::array massMatrix(const Array& q) {
    py::array_t<double> out({m_.nj, m_.nj});
    calls::massMatrix(m_, d_, jointArg("q", q), out.mutable_data());
    return out;
  }
  py::array taskInverse(const Array& q, const Array& v, const std::optional<Array>& R,
                        const std::optional<std::vector<std::string>>& axes) {
    static constexpr double kIdentity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double* r = R ? checked("R_task_world", *R, {3, 3}) : kIdentity;
    control::AxisSet set = control::kAllAxes;
    if (axes) {
      set = 0;
      for (const std::string& a : *axes) {
        int i = 0;
        while (i < control::kAxes && a != control::kTaskAxisNames[static_cast<std::size_t>(i)]) ++i;
        if (i == control::kAxes) valueError("axes: found '" + a + "'; allowed x y z rx ry rz");
        set = static_cast<control::AxisSet>(set | (1u << i));
      }
    }
    py::array_t<double> out(m_.nj);
    calls::taskInverse(m_, d_, jointArg("q", q), checked("v", v, {6}), r, set, out.mutable_data());
    return out;
  }

 private:
  /// The array's data after checking its shape and that every value is finite.
  static const double* checked(const char* name, const Array& a,
                               std::initializer_list<py::ssize_t> shape) {
    bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
    py::ssize_t k = 0;
    for (py::ssize_t s : shape) ok = ok && a.shape(k++) == s;
    if (!ok) {
      std::string want = "(";
      k = 0;
      for (py::ssize_t s : shape) want += (k++ ? ", " : "") + std::to_string(s);
      want += shape.size() == 1 ? ",)" : ")";
      valueError(std::string(name) + ": found shape " + shapeText(a) + "; allowed " + want);
    }
    const double* p = a.data();
    for (py::ssize_t i = 0; i < a.size(); ++i)
      if (!std::isfinite(p[i]))
        valueError(std::string(name) + ": found " + (std::isnan(p[i]) ? "NaN" : "an infinity") +
                   " at flat index " + std::to_string(i) + "; allowed finite numbers");
    return p;
  }
  const double* jointArg(const char* name, const Array& a) const {
    return checked(name, a, {static_cast<py::ssize_t>(m_.nj)});
  }

  control::ArmModel m_;
  control::ArmData d_;
  std::string path_;
};

std::vector<double> listOf(const control::VecJ& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

void bindModel(py::module_& m) {
  py::class_<Model>(m, "Model", R"(The controller's model of a serial arm, from a URDF.

Model(urdf_path, sensor_frame=None, tool_frame=None, tip_radius=0.01) loads the URDF through the
loader the program uses (a relative path is also looked up in forcelab's asset folder, so
"assets/arms/ddarm2.urdf" works anywhere) and builds the constant model. Frames left None are
chosen as a scenario without arm.sensor_frame / arm.tool_frame chooses them. A URDF the loader
rejects raises ValueError with its one-line message.

Every method takes float64 arrays (lists and other dtypes are converted), checks their shapes
and that every value is finite (ValueError naming the argument otherwise), and returns new
float64 arrays. Frames: the base (= world) frame; twists and Jacobian rows are [linear; angular].
Not for concurrent use from several threads (one scratch ArmData per Model; the GIL is held).)")
      .def(py::init<const std::string&, const std::optional<std::string>&,
                    const std::optional<std::string>&, double>(),
           py::arg("urdf_path"), py::arg("sensor_frame") = py::none(),
           py::arg("tool_frame") = py::none(), py::arg("tip_radius") = app::kDefaultTipRadius)
      .def_property_readonly("joints", &Model::joints, "Number of joints (1..7).")
      .def_property_readonly("path", &Model::path, "The URDF file loaded.")
      .def_property_readonly(
          "joint_names",
          [](const Model& s) {
            std::vector<std::string> out;
            for (const auto& j : s.model().desc.joints) out.push_back(j.name);
            return out;
          },
          "The moving joints' names, base to tip.")
      .def_property_readonly(
          "sensor_frame", [](const Model& s) { return s.model().desc.sensor_frame; },
          "The force sensor's link.")
      .def_property_readonly(
          "tool_frame", [](const Model& s) { return s.model().desc.tool_frame; },
          "The tool point's link.")
      .def_property_readonly(
          "torque_limit", [](const Model& s) { return listOf(s.model().torque_limit); },
          "N m per joint, the URDF's effort limits.")
      .def_property_readonly(
          "velocity_limit", [](const Model& s) { return listOf(s.model().velocity_limit); },
          "rad/s per joint, the URDF's velocity limits (0: none given).")
      .def_property_readonly(
          "notices", [](const Model& s) { return s.model().desc.notices; },
          "What the loader chose for this URDF, one line each.")
      .def("fk", &Model::fk, py::arg("q"), py::arg("frame") = "tool",
           R"(Forward kinematics: world <- frame at joint angles q (rad, shape (joints,)), a 4 x 4
homogeneous transform. frame: "tool" (the tool point), "sensor" (the force sensor's frame) or a
link index 0..joints-1 (the frame of the link moved by that joint).)")
      .def("jacobian", &Model::jacobian, py::arg("q"),
           R"(The tool point's geometric Jacobian in the world frame, shape (6, joints):
[v_tool; omega] = J @ qd (the paper's fkj, eq. 19).)")
      .def("rnea", &Model::rnea, py::arg("q"), py::arg("qd"), py::arg("qdd"),
           py::arg("gravity") = true,
           R"(Inverse dynamics by recursive Newton-Euler (eq. 13): the joint torques (N m, shape
(joints,)) tau = D(q) qdd + h(q, qd) + g(q); without g(q) when gravity is False.)")
      .def("gravity", &Model::gravity, py::arg("q"),
           "Gravity torques g(q) (N m, shape (joints,)): what holds the arm still (gravcomp, eq. "
           "9).")
      .def("mass_matrix", &Model::massMatrix, py::arg("q"),
           "The joint-space inertia D(q) (kg m^2, shape (joints, joints), symmetric positive "
           "definite).")
      .def("task_inverse", &Model::taskInverse, py::arg("q"), py::arg("v"),
           py::arg("R_task_world") = py::none(), py::arg("axes") = py::none(),
           R"(The inverse Jacobian of the paper's fkjij: the joint rates (rad/s, shape (joints,))
that give the tool point the twist v = [v; omega] (shape (6,)) on the task axes `axes` (names
of x y z rx ry rz; default all), in the frame whose rotation from the world is R_task_world
(3 x 3; default the identity: the world frame). Exact for a six-joint arm away from
singularities, the minimum-norm solution for a redundant arm, damped near a singularity.)");
}

}  // namespace forcelab::python
