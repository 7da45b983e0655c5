// forcelab.Model: the controller's arm model (control/model/arm_model.hpp) from a URDF, through
// the same loader the program uses, on float64 numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "app/config/scenario.hpp"
#include "app/config/urdf_loader.hpp"
#include "app/python/binding.hpp"
#include "app/python/model_calls.hpp"
#include "control/model/paper_signals.hpp"

namespace forcelab::python {

namespace {

namespace npy = py::detail;

[[noreturn]] void valueError(const std::string& msg) {
  PyErr_SetString(PyExc_ValueError, msg.c_str());
  throw py::error_already_set();
}

std::string shapeText(int nd, const py::ssize_t* dims) {
  std::string s = "(";
  for (int i = 0; i < nd; ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + (nd == 1 ? ",)" : ")");
}

/// One float64 argument, checked: its shape, and every value finite. A C-contiguous float64
/// ndarray is read where it is; anything else (a list, another dtype) is converted as
/// numpy.asarray(x, float64) would, and the conversion kept while the call runs. The checks read
/// numpy's C structures directly: pybind11's array_t caster and a py::array_t result cost several
/// microseconds a call here, the model's calls themselves less than one.
class Arg {
 public:
  Arg(py::handle h, const char* name, std::initializer_list<py::ssize_t> shape) {
    const auto& api = npy::npy_api::get();
    PyObject* o = h.ptr();
    if (!ready(o)) {
      constexpr int kFlags = npy::npy_api::NPY_ARRAY_C_CONTIGUOUS_ |
                             npy::npy_api::NPY_ARRAY_ALIGNED_ | npy::npy_api::NPY_ARRAY_FORCECAST_;
      keep_ = py::reinterpret_steal<py::object>(api.PyArray_FromAny_(
          o, api.PyArray_DescrFromType_(npy::npy_api::NPY_DOUBLE_), 0, 0, kFlags, nullptr));
      if (!keep_) throw py::error_already_set();  // numpy's own TypeError or ValueError
      o = keep_.ptr();
    }
    const npy::PyArray_Proxy* a = npy::array_proxy(o);
    bool ok = a->nd == static_cast<int>(shape.size());
    int k = 0;
    for (py::ssize_t n : shape) ok = ok && a->dimensions[k++] == n;
    if (!ok) {
      const std::vector<py::ssize_t> want(shape);
      valueError(std::string(name) + ": found shape " + shapeText(a->nd, a->dimensions) +
                 "; allowed " + shapeText(static_cast<int>(want.size()), want.data()));
    }
    data_ = reinterpret_cast<const double*>(a->data);
    py::ssize_t size = 1;
    for (py::ssize_t n : shape) size *= n;
    for (py::ssize_t i = 0; i < size; ++i)
      if (!std::isfinite(data_[i]))
        valueError(std::string(name) + ": found " + (std::isnan(data_[i]) ? "NaN" : "an infinity") +
                   " at flat index " + std::to_string(i) + "; allowed finite numbers");
  }
  [[nodiscard]] const double* data() const { return data_; }

 private:
  /// A native-order, aligned, C-contiguous float64 ndarray.
  static bool ready(PyObject* o) {
    const auto& api = npy::npy_api::get();
    if (!api.PyArray_Check_(o)) return false;
    const npy::PyArray_Proxy* a = npy::array_proxy(o);
    const npy::PyArrayDescr_Proxy* d = npy::array_descriptor_proxy(a->descr);
    constexpr int kNeed = npy::npy_api::NPY_ARRAY_C_CONTIGUOUS_ | npy::npy_api::NPY_ARRAY_ALIGNED_;
    return d->type_num == npy::npy_api::NPY_DOUBLE_ && d->byteorder != '>' &&
           (a->flags & kNeed) == kNeed;
  }
  const double* data_ = nullptr;
  py::object keep_;
};

/// A new float64 array of `shape` (C order) and its data.
struct Out {
  explicit Out(std::initializer_list<py::ssize_t> shape) {
    const auto& api = npy::npy_api::get();
    std::array<py::ssize_t, 2> dims{};
    int nd = 0;
    for (py::ssize_t n : shape) dims[static_cast<std::size_t>(nd++)] = n;
    array = py::reinterpret_steal<py::object>(api.PyArray_NewFromDescr_(
        api.PyArray_Type_, api.PyArray_DescrFromType_(npy::npy_api::NPY_DOUBLE_), nd, dims.data(),
        nullptr, nullptr, 0, nullptr));
    if (!array) throw py::error_already_set();
    data = reinterpret_cast<double*>(npy::array_proxy(array.ptr())->data);
  }
  py::object array;
  double* data = nullptr;
};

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

  py::object fk(py::handle q, py::handle frame) {
    calls::Frame f;
    if (PyLong_Check(frame.ptr())) {
      f.kind = calls::Frame::kLink;
      f.link = frame.cast<int>();
      if (f.link < 0 || f.link >= m_.nj)
        valueError("frame: found link " + std::to_string(f.link) + "; allowed 0.." +
                   std::to_string(m_.nj - 1) + ", \"sensor\" or \"tool\"");
    } else {
      const std::string name = py::str(frame);
      if (name == "sensor") {
        f.kind = calls::Frame::kSensor;
      } else if (name != "tool") {
        valueError("frame: found '" + name + "'; allowed \"tool\", \"sensor\" or a link index 0.." +
                   std::to_string(m_.nj - 1));
      }
    }
    const Arg qa = jointArg("q", q);
    Out out({4, 4});
    calls::fk(m_, d_, qa.data(), f, out.data);
    return out.array;
  }
  py::object jacobian(py::handle q) {
    const Arg qa = jointArg("q", q);
    Out out({6, m_.nj});
    calls::jacobian(m_, d_, qa.data(), out.data);
    return out.array;
  }
  py::object rnea(py::handle q, py::handle qd, py::handle qdd, bool with_gravity) {
    const Arg qa = jointArg("q", q), qda = jointArg("qd", qd), qdda = jointArg("qdd", qdd);
    Out out({m_.nj});
    calls::rnea(m_, d_, qa.data(), qda.data(), qdda.data(), with_gravity, out.data);
    return out.array;
  }
  py::object gravity(py::handle q) {
    const Arg qa = jointArg("q", q);
    Out out({m_.nj});
    calls::gravity(m_, d_, qa.data(), out.data);
    return out.array;
  }
  py::object massMatrix(py::handle q) {
    const Arg qa = jointArg("q", q);
    Out out({m_.nj, m_.nj});
    calls::massMatrix(m_, d_, qa.data(), out.data);
    return out.array;
  }
  py::object taskInverse(py::handle q, py::handle v, py::handle R, py::handle axes) {
    static constexpr double kIdentity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::optional<Arg> Ra;
    if (!R.is_none()) Ra.emplace(R, "R_task_world", std::initializer_list<py::ssize_t>{3, 3});
    control::AxisSet set = control::kAllAxes;
    if (!axes.is_none()) {
      set = 0;
      for (const std::string& a : axes.cast<std::vector<std::string>>()) {
        int i = 0;
        while (i < control::kAxes && a != control::kTaskAxisNames[static_cast<std::size_t>(i)]) ++i;
        if (i == control::kAxes) valueError("axes: found '" + a + "'; allowed x y z rx ry rz");
        set = static_cast<control::AxisSet>(set | (1u << i));
      }
    }
    const Arg qa = jointArg("q", q), va(v, "v", {6});
    Out out({m_.nj});
    calls::taskInverse(m_, d_, qa.data(), va.data(), Ra ? Ra->data() : kIdentity, set, out.data);
    return out.array;
  }

 private:
  [[nodiscard]] Arg jointArg(const char* name, py::handle a) const {
    return {a, name, {static_cast<py::ssize_t>(m_.nj)}};
  }

  control::ArmModel m_;
  control::ArmData d_;
  std::string path_;
};

// ---- the calls, as CPython vectorcall methods ----
// pybind11's dispatcher (argument vectors, overload resolution, casters) costs about a
// microsecond a call on the CI machine, more than the model's calls themselves; these methods
// take their arguments as CPython hands them over (METH_FASTCALL) and find the Model in the
// pybind11 instance directly.

PyTypeObject* g_model_type = nullptr;

Model& self(PyObject* o) {
  if (g_model_type == nullptr || !PyObject_TypeCheck(o, g_model_type))
    throw py::type_error("a forcelab.Model method called on another object");
  auto* inst = reinterpret_cast<py::detail::instance*>(o);
  void* p = inst->simple_layout ? inst->simple_value_holder[0] : nullptr;
  if (p == nullptr) throw py::type_error("forcelab.Model: not initialised (call Model(urdf))");
  return *static_cast<Model*>(p);
}

/// Positional and keyword arguments into `out` by the parameter names; the first `required` must
/// be given, the others default to nullptr. TypeError as Python's own for a wrong call.
template <std::size_t N>
void parse(const char* fn, const std::array<const char*, N>& names, std::size_t required,
           PyObject* const* args, Py_ssize_t nargsf, PyObject* kwnames,
           std::array<PyObject*, N>& out) {
  out.fill(nullptr);
  const auto npos = static_cast<std::size_t>(PyVectorcall_NARGS(nargsf));
  if (npos > N)
    throw py::type_error(std::string(fn) + "() takes at most " + std::to_string(N) +
                         " arguments (" + std::to_string(npos) + " given)");
  for (std::size_t i = 0; i < npos; ++i) out[i] = args[i];
  const Py_ssize_t nkw = kwnames != nullptr ? PyTuple_GET_SIZE(kwnames) : 0;
  for (Py_ssize_t k = 0; k < nkw; ++k) {
    const char* key = PyUnicode_AsUTF8(PyTuple_GET_ITEM(kwnames, k));
    if (key == nullptr) throw py::error_already_set();
    std::size_t i = 0;
    while (i < N && std::strcmp(key, names[i]) != 0) ++i;
    if (i == N)
      throw py::type_error(std::string(fn) + "() got an unexpected keyword argument '" + key + "'");
    if (out[i] != nullptr)
      throw py::type_error(std::string(fn) + "() got multiple values for argument '" + key + "'");
    out[i] = args[npos + static_cast<std::size_t>(k)];
  }
  for (std::size_t i = 0; i < required; ++i)
    if (out[i] == nullptr)
      throw py::type_error(std::string(fn) + "() missing required argument '" + names[i] + "'");
}

/// Runs `body`, turning a C++ or Python exception into the Python error (nullptr).
template <typename Body>
PyObject* guarded(Body&& body) noexcept {
  try {
    return body().release().ptr();
  } catch (py::error_already_set& e) {
    e.restore();
  } catch (const py::builtin_exception& e) {
    e.set_error();
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
  }
  return nullptr;
}

PyObject* fkCall(PyObject* o, PyObject* const* args, Py_ssize_t n, PyObject* kw) {
  return guarded([&] {
    std::array<PyObject*, 2> a{};
    parse("fk", std::array<const char*, 2>{"q", "frame"}, 1, args, n, kw, a);
    static PyObject* tool = PyUnicode_InternFromString("tool");
    return self(o).fk(a[0], a[1] != nullptr ? a[1] : tool);
  });
}
/// A call of one argument, q.
template <py::object (Model::*F)(py::handle), const char* Name>
PyObject* qCall(PyObject* o, PyObject* const* args, Py_ssize_t n, PyObject* kw) {
  return guarded([&] {
    std::array<PyObject*, 1> a{};
    parse(Name, std::array<const char*, 1>{"q"}, 1, args, n, kw, a);
    return (self(o).*F)(a[0]);
  });
}
constexpr char kJacobian[] = "jacobian", kGravity[] = "gravity", kMassMatrix[] = "mass_matrix";
PyObject* rneaCall(PyObject* o, PyObject* const* args, Py_ssize_t n, PyObject* kw) {
  return guarded([&] {
    std::array<PyObject*, 4> a{};
    parse("rnea", std::array<const char*, 4>{"q", "qd", "qdd", "gravity"}, 3, args, n, kw, a);
    const int g = a[3] != nullptr ? PyObject_IsTrue(a[3]) : 1;
    if (g < 0) throw py::error_already_set();
    return self(o).rnea(a[0], a[1], a[2], g != 0);
  });
}
PyObject* taskInverseCall(PyObject* o, PyObject* const* args, Py_ssize_t n, PyObject* kw) {
  return guarded([&] {
    std::array<PyObject*, 4> a{};
    parse("task_inverse", std::array<const char*, 4>{"q", "v", "R_task_world", "axes"}, 2, args, n,
          kw, a);
    return self(o).taskInverse(a[0], a[1], a[2] != nullptr ? a[2] : Py_None,
                               a[3] != nullptr ? a[3] : Py_None);
  });
}

template <auto F>
PyCFunction asCFunction() {
  return reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(F));
}

// The docstrings start with the signature in CPython's __text_signature__ form, so help() and
// inspect.signature show it.
PyMethodDef g_methods[] = {
    {"fk", asCFunction<&fkCall>(), METH_FASTCALL | METH_KEYWORDS,
     "fk($self, /, q, frame='tool')\n--\n\n"
     "Forward kinematics: world <- frame at joint angles q (rad, shape (joints,)), a 4 x 4\n"
     "homogeneous transform. frame: \"tool\" (the tool point), \"sensor\" (the force sensor's\n"
     "frame) or a link index 0..joints-1 (the frame of the link moved by that joint)."},
    {"jacobian", asCFunction<&qCall<&Model::jacobian, kJacobian>>(), METH_FASTCALL | METH_KEYWORDS,
     "jacobian($self, /, q)\n--\n\n"
     "The tool point's geometric Jacobian in the world frame, shape (6, joints):\n"
     "[v_tool; omega] = J @ qd (the paper's fkj, eq. 19)."},
    {"rnea", asCFunction<&rneaCall>(), METH_FASTCALL | METH_KEYWORDS,
     "rnea($self, /, q, qd, qdd, gravity=True)\n--\n\n"
     "Inverse dynamics by recursive Newton-Euler (eq. 13): the joint torques (N m, shape\n"
     "(joints,)) tau = D(q) qdd + h(q, qd) + g(q); without g(q) when gravity is False."},
    {"gravity", asCFunction<&qCall<&Model::gravity, kGravity>>(), METH_FASTCALL | METH_KEYWORDS,
     "gravity($self, /, q)\n--\n\n"
     "Gravity torques g(q) (N m, shape (joints,)): what holds the arm still (gravcomp, eq. 9)."},
    {"mass_matrix", asCFunction<&qCall<&Model::massMatrix, kMassMatrix>>(),
     METH_FASTCALL | METH_KEYWORDS,
     "mass_matrix($self, /, q)\n--\n\n"
     "The joint-space inertia D(q) (kg m^2, shape (joints, joints), symmetric positive\n"
     "definite)."},
    {"task_inverse", asCFunction<&taskInverseCall>(), METH_FASTCALL | METH_KEYWORDS,
     "task_inverse($self, /, q, v, R_task_world=None, axes=None)\n--\n\n"
     "The inverse Jacobian of the paper's fkjij: the joint rates (rad/s, shape (joints,)) that\n"
     "give the tool point the twist v = [v; omega] (shape (6,)) on the task axes `axes` (names\n"
     "of x y z rx ry rz; default all), in the frame whose rotation from the world is\n"
     "R_task_world (3 x 3; default the identity: the world frame). Exact for a six-joint arm\n"
     "away from singularities, the minimum-norm solution for a redundant arm, damped near a\n"
     "singularity."},
};

std::vector<double> listOf(const control::VecJ& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

void bindModel(py::module_& m) {
  py::class_<Model> cls(m, "Model", R"(The controller's model of a serial arm, from a URDF.

Model(urdf_path, sensor_frame=None, tool_frame=None, tip_radius=0.01) loads the URDF through the
loader the program uses (a relative path is also looked up in forcelab's asset folder, so
"assets/arms/ddarm2.urdf" works anywhere) and builds the constant model. Frames left None are
chosen as a scenario without arm.sensor_frame / arm.tool_frame chooses them. A URDF the loader
rejects raises ValueError with its one-line message.

Every method takes float64 arrays (lists and other dtypes are converted), checks their shapes
and that every value is finite (ValueError naming the argument otherwise), and returns new
float64 arrays. Frames: the base (= world) frame; twists and Jacobian rows are [linear; angular].
Not for concurrent use from several threads (one scratch ArmData per Model; the GIL is held).)");
  cls.def(py::init<const std::string&, const std::optional<std::string>&,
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
          "What the loader chose for this URDF, one line each.");
  g_model_type = reinterpret_cast<PyTypeObject*>(cls.ptr());
  for (PyMethodDef& d : g_methods) {
    py::object descr = py::reinterpret_steal<py::object>(PyDescr_NewMethod(g_model_type, &d));
    if (!descr) throw py::error_already_set();
    py::setattr(cls, d.ml_name, descr);
  }
}

}  // namespace forcelab::python
