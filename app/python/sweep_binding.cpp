// forcelab.sweep's C++ side: the command line's sweep (the same preparation, runner and results
// rows) on the runner's worker threads, with the GIL released and Ctrl-C watched.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <mutex>
#include <optional>

#include "app/python/binding.hpp"
#include "app/python/scenario_binding.hpp"
#include "app/sweep/prepare.hpp"
#include "app/sweep/results.hpp"
#include "app/sweep/runner.hpp"

namespace forcelab::python {

namespace {

namespace an = app::analysis;

py::dict progressDict(const app::sweep::Progress& p) {
  py::dict classes;
  for (an::Outcome o : an::kOutcomes)
    classes[py::str(std::string(an::outcomeName(o)))] = p.classes[static_cast<std::size_t>(o)];
  return py::dict(py::arg("done") = p.done, py::arg("total") = p.total,
                  py::arg("elapsed_s") = p.elapsed_s, py::arg("classes") = classes);
}

py::object number(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

/// results.csv's rows, read back by the sweep's own reader, as dicts keyed by its header.
py::list rowsOf(const app::sweep::Results& res) {
  py::list out;
  for (const app::sweep::ResultRow& r : res.rows) {
    py::dict d;
    for (std::size_t k = 0; k < res.axis_keys.size(); ++k) {
      double x = 0;
      const std::string& v = r.values[k];
      d[py::str(res.axis_keys[k])] =
          app::cfg::parseDouble(v, x) ? py::object(py::float_(x)) : py::object(py::str(v));
    }
    d["seed"] = r.seed;
    d["class"] = std::string(an::outcomeName(r.cls));
    d["safety_stop"] = r.safety_stop.empty() ? py::object(py::none()) : py::str(r.safety_stop);
    for (std::size_t a = 0; a < res.metric_axes.size(); ++a) {
      const std::string axis(control::kTaskAxisNames[static_cast<std::size_t>(res.metric_axes[a])]);
      for (std::size_t j = 0; j < an::kAxisMetricNames.size(); ++j) {
        const std::string name = axis + "." + std::string(an::kAxisMetricNames[j]);
        const std::optional<double>& v = r.metrics[a][j];
        d[py::str(name)] = an::kAxisMetricNames[j] == "contact_losses" && v
                               ? py::object(py::int_(static_cast<long long>(*v)))
                               : number(v);
      }
    }
    d["reason"] = r.reason.empty() ? py::object(py::none()) : py::str(r.reason);
    out.append(d);
  }
  return out;
}

py::list sweep(const std::string& spec_path, const std::vector<std::string>& sets, int jobs,
               const py::object& progress, double progress_period) {
  std::optional<app::sweep::Prepared> prep;
  {
    py::gil_scoped_release released;
    app::ConfigError ce;
    const std::string path = resolveInputPath(spec_path, "sweeps");
    prep = app::sweep::prepareSweep(path, sets, assetDir(), ce);
    if (!prep) throw InputError(ce, ce.file.rfind("--set ", 0) == 0 ? path : ce.file);
  }
  const app::sweep::Runner runner(prep->spec, prep->base_text, assetDir(), prep->metric_axes);
  std::atomic<bool> cancel{false};
  std::mutex mu;
  std::optional<app::sweep::Progress> latest;
  app::sweep::RunOptions ro;
  ro.jobs = jobs;
  ro.cancel = &cancel;
  // The runner's own loop wakes at this period to look at the stop flags (and report): short, so
  // Ctrl-C stops a sweep within about a cycle of kPollS; Python's callback keeps its own period.
  ro.progress_period_s = kPollS;
  ro.progress = [&](const app::sweep::Progress& p) {
    std::lock_guard<std::mutex> lock(mu);
    latest = p;
  };
  std::vector<app::sweep::PointResult> results;
  std::string err;
  bool complete = false;
  double reported_s = -1;
  auto tick = [&] {
    std::optional<app::sweep::Progress> p;
    {
      std::lock_guard<std::mutex> lock(mu);
      p.swap(latest);
    }
    if (!p || progress.is_none()) return;
    const bool last = p->done == p->total;
    if (!last && reported_s >= 0 && p->elapsed_s - reported_s < progress_period) return;
    reported_s = p->elapsed_s;
    progress(progressDict(*p));
  };
  runInterruptible([&] { complete = runner.runAll(ro, results, err); }, cancel, tick);
  if (!complete) {
    if (!err.empty()) {
      PyErr_SetString(PyExc_OSError, err.c_str());
    } else {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
    throw py::error_already_set();
  }
  std::string text = app::sweep::resultsHeader(prep->spec, prep->metric_axes);
  for (const auto& r : results) text += r.row;
  app::sweep::Results parsed;
  if (!app::sweep::parseResults(text, "results.csv", parsed, err)) throw std::logic_error(err);
  return rowsOf(parsed);
}

}  // namespace

void bindSweep(py::module_& m) {
  m.def("sweep", &sweep, py::arg("spec"), py::arg("sets"), py::arg("jobs"), py::arg("progress"),
        py::arg("progress_period"));
}

}  // namespace forcelab::python
