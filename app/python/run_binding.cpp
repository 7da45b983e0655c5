// forcelab.run's C++ side: a scenario run by the same Simulation and loop as the command line's
// headless run, and its log handed to numpy as views on the run's own ring.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <map>
#include <stdexcept>

#include "app/analysis/metrics.hpp"
#include "app/analysis/run_judge.hpp"
#include "app/output/log_csv.hpp"
#include "app/output/run_outputs.hpp"
#include "app/python/binding.hpp"
#include "app/python/scenario_binding.hpp"
#include "app/runtime/run_fast.hpp"
#include "app/runtime/simulation.hpp"
#include "control/stack/safety_filter.hpp"

namespace forcelab::python {

namespace {

/// A finished run: its log ring and what the command line would write of it. The simulation
/// (the world, the controller: about 7 MiB, mostly Bullet's pools) is freed when the run ends.
struct RunData {
  explicit RunData(app::RunLog&& l) : log(std::move(l)) {}
  app::RunLog log;
  int joints = 0;
  std::string summary_json;  // summary.json's text
  std::string metrics_json;  // compare.json's text for this run (named "run")
  bool passed = false;       // the CLI's exit status 0: expectations met, no unexpected stop
  std::vector<std::string> notices;
};

std::shared_ptr<const RunData> runScenario(const ScenarioHandle& h) {
  std::shared_ptr<RunData> data;
  std::atomic<bool> cancel{false};
  runInterruptible(
      [&] {
        auto made = app::Simulation::create(*h.scenario);
        if (!made) throw InputError::fromLine(made.error(), h.scenario->file);
        std::unique_ptr<app::Simulation> sim = std::move(*made);
        const auto w0 = std::chrono::steady_clock::now();
        if (!app::runFast(*sim, &cancel)) return;  // stopped: nothing is kept
        sim->stats().wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        // Everything read from the simulation first: the log is taken last. The expectations
        // are judged as the headless run judges them (summary.json's `expectations`).
        const app::analysis::Judgement verdict = app::analysis::judgeRun(*sim);
        const bool judged = !sim->scenario().expect.empty();
        std::string summary = app::summaryJson(
            *sim, nullptr, app::ExpectReport{judged ? &verdict.results : nullptr, verdict.wall_s});
        std::string metrics = app::analysis::compareJson(
            {{"run", judged
                         ? verdict.metrics
                         : app::analysis::computeMetrics(app::analysis::signalsOf(sim->log()))}});
        auto d = std::make_shared<RunData>(sim->takeLog());
        d->summary_json = std::move(summary);
        d->metrics_json = std::move(metrics);
        d->passed = !verdict.failed() && (!sim->stats().safety || verdict.stop_expected);
        d->joints = sim->joints();
        d->notices = sim->notices();
        data = std::move(d);
      },
      cancel);
  if (!data) {
    // Stopped by the program's own stop flag (SIGINT/SIGTERM through app::stop_signals).
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return data;
}

std::string columnName(const char* base, int i) {
  return std::string(base) + "[" + std::to_string(i) + "]";
}

/// Fills an object array's slots with new references (replacing whatever numpy put there).
void setObject(py::array& a, std::size_t i, const py::object& v) {
  auto** slot = static_cast<PyObject**>(a.mutable_data()) + i;
  Py_XDECREF(*slot);
  *slot = v.inc_ref().ptr();
}

/// The log's columns in log.csv's order, each a read-only numpy array. Numbers are views on the
/// ring (strided by RunLog::kRowBytes) kept alive by a capsule that owns a reference to the run;
/// SHybrid (bits of one byte) and the text columns are made from the rows.
py::dict columns(const std::shared_ptr<const RunData>& d) {
  const app::RunLog& log = d->log;
  if (log.written() > log.capacity()) throw std::logic_error("a headless run's log wrapped");
  const auto n = static_cast<py::ssize_t>(log.size());
  const int joints = d->joints;
  const std::byte* rows = log.data();
  py::capsule owner(new std::shared_ptr<const RunData>(d),
                    [](void* p) { delete static_cast<std::shared_ptr<const RunData>*>(p); });
  const app::LogRow probe{};
  auto offset = [&probe](const void* field) {
    return reinterpret_cast<const char*>(field) - reinterpret_cast<const char*>(&probe);
  };
  const auto stride = static_cast<py::ssize_t>(app::RunLog::kRowBytes);
  auto view = [&](const py::dtype& dt, const void* field) {
    py::array a(dt, {n}, {stride}, rows + offset(field), owner);
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
  };
  const py::dtype f32 = py::dtype::of<float>();

  // The made columns, in one pass over the rows.
  std::array<py::array_t<std::uint8_t>, control::kAxes> shybrid;
  for (auto& a : shybrid) a = py::array_t<std::uint8_t>(n);
  const py::dtype object("O");
  const py::array::ShapeContainer shape{n};
  py::array controller(object, shape), safety(object, shape), event(object, shape);
  std::vector<py::str> controller_names;
  for (const std::string& c : log.controller_names) controller_names.emplace_back(c);
  std::map<std::string, py::str> texts;
  auto text = [&texts](const std::string& s) -> const py::str& {
    auto it = texts.find(s);
    if (it == texts.end()) it = texts.emplace(s, py::str(s)).first;
    return it->second;
  };
  app::LogRow r;
  std::string cell;
  for (py::ssize_t k = 0; k < n; ++k) {
    if (!log.read(static_cast<std::uint64_t>(k), r)) throw std::logic_error("a log row is gone");
    for (int i = 0; i < control::kAxes; ++i)
      shybrid[static_cast<std::size_t>(i)].mutable_at(k) = r.sig.shybrid.force(i) ? 1 : 0;
    const auto i = static_cast<std::size_t>(k);
    setObject(controller, i,
              r.controller < controller_names.size() ? controller_names[r.controller] : text("?"));
    setObject(safety, i,
              text(r.safety != 0 ? std::string(control::safetyReasonName(
                                       static_cast<control::SafetyReason>(r.safety)))
                                 : std::string()));
    cell.clear();
    app::appendEventName(cell, r);
    setObject(event, i, text(cell));
  }
  for (py::array* a : {&controller, &safety, &event})
    py::detail::array_proxy(a->ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  for (auto& a : shybrid)
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;

  py::dict out;
  std::string header = "t";
  auto put = [&](const std::string& name, py::object a) {
    if (name != "t") header += "," + name;
    out[py::str(name)] = std::move(a);
  };
  put("t", view(py::dtype::of<double>(), &probe.t));
  for (const auto& f : control::kPaperSignalFields<control::Float6>)
    for (int i = 0; i < 6; ++i)
      put(columnName(f.name, i), view(f32, &(probe.sig.*(f.member))[static_cast<std::size_t>(i)]));
  for (int i = 0; i < 6; ++i) put(columnName("SHybrid", i), shybrid[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 6; ++i)
    put(columnName("TrueForc", i), view(f32, &probe.true_forc[static_cast<std::size_t>(i)]));
  put("contact", view(py::dtype::of<bool>(), &probe.contact));
  put("controller", controller);
  for (int j = 0; j < joints; ++j)
    put(columnName("Tau", j), view(f32, &probe.tau[static_cast<std::size_t>(j)]));
  for (int i = 0; i < 6; ++i)
    put(columnName("RefP", i), view(f32, &probe.ref_p[static_cast<std::size_t>(i)]));
  put("safety", safety);
  put("event", event);
  // The same columns as log.csv, in its order: a column added to the CSV must be added here.
  if (header + "\n" != app::logHeader(joints))
    throw std::logic_error("the Python log's columns differ from log.csv's header");
  return out;
}

void write(const RunData& d, const std::string& dir) {
  std::string err;
  bool ok = false;
  {
    py::gil_scoped_release released;
    ok = app::writeRunOutputs(d.summary_json, d.log, d.joints, dir, err);
  }
  if (!ok) {
    PyErr_SetString(PyExc_OSError, err.c_str());
    throw py::error_already_set();
  }
}

}  // namespace

void bindRun(py::module_& m) {
  py::class_<RunData, std::shared_ptr<RunData>>(m, "RunData")
      .def("columns", [](const std::shared_ptr<RunData>& d) { return columns(d); })
      .def_readonly("summary_json", &RunData::summary_json)
      .def_readonly("metrics_json", &RunData::metrics_json)
      .def_readonly("passed", &RunData::passed)
      .def_readonly("notices", &RunData::notices)
      .def_property_readonly("rows", [](const RunData& d) { return d.log.size(); })
      .def_readonly("joints", &RunData::joints)
      .def("write", &write, py::arg("dir"));
  m.def(
      "run",
      [](const ScenarioHandle& h) { return std::const_pointer_cast<RunData>(runScenario(h)); },
      py::arg("scenario"));
}

}  // namespace forcelab::python
