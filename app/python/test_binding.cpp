// forcelab.test's C++ side: `forcelab test`'s suite (the same file walk, the same run and judgement
// of each scenario, the sweep runner's workers) with the GIL released and Ctrl-C watched.
#include <pybind11/stl.h>

#include "app/front/test_cmd.hpp"
#include "app/output/run_outputs.hpp"
#include "app/python/binding.hpp"

namespace forcelab::python {

namespace {

/// The suite's results as dicts; `expectations_json` is summary.json's list (the package reads it).
py::list test(const std::vector<std::string>& paths, const std::vector<std::string>& sets,
              bool keep_events, int jobs, const std::string& filter, const std::string& out,
              bool keep_logs) {
  app::TestOptions o;
  if (app::ConfigError ce; !app::addOverrides(o.parse.overrides, sets, ce))
    throw InputError(ce, "");
  o.parse.keep_events = keep_events;
  o.out = out;
  o.keep_logs = keep_logs;
  o.asset_dir = assetDir();
  std::string err;
  if (!out.empty() && !app::checkOutputDir(out, err)) {
    PyErr_SetString(PyExc_OSError, err.c_str());
    throw py::error_already_set();
  }
  app::TestFiles files;
  bool found = false;
  {
    py::gil_scoped_release released;
    found = app::collectTestFiles(paths, filter, files, err);
  }
  if (!found) {
    PyErr_SetString(PyExc_FileNotFoundError, err.c_str());
    throw py::error_already_set();
  }
  if (files.tests.empty())
    throw py::value_error("found no scenario with expectations under the paths given");
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  std::vector<app::TestResult> results;
  bool complete = false;
  std::string pool_err;
  runInterruptible(
      [&] {
        complete = app::runTestSuite(files.tests, jobs, o, results, {}, {}, kPollS, pool_err);
      },
      cancel);
  if (!pool_err.empty()) throw std::runtime_error(pool_err);  // not one worker thread started
  if (!complete) {
    // Stopped by the program's own stop flag (SIGTERM through app::stop_signals).
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  py::list list;
  for (const app::TestResult& r : results) {
    list.append(py::dict(
        py::arg("path") = r.path, py::arg("passed") = r.pass, py::arg("wall_s") = r.wall_s,
        py::arg("message") =
            r.message.empty() ? py::object(py::none()) : py::object(py::str(r.message)),
        py::arg("failures") = r.failures,
        py::arg("expectations_json") = app::expectationsJson(r.expectations),
        py::arg("summary_line") = r.summary_line,
        py::arg("kept") = r.kept.empty() ? py::object(py::none()) : py::object(py::str(r.kept))));
  }
  return list;
}

}  // namespace

void bindTest(py::module_& m) {
  m.def("test", &test, py::arg("paths"), py::arg("sets"), py::arg("keep_events"), py::arg("jobs"),
        py::arg("filter"), py::arg("out"), py::arg("keep_logs"));
}

}  // namespace forcelab::python
