// The Python module's C++ part, `forcelab._forcelab` (pybind11): the pieces its files share.
// The package around it (app/python/forcelab/__init__.py) is the user's API; this part is a thin
// layer over the entry points the command line uses: the scenario parser and its --set overrides,
// app::Simulation and runFast, the output writers, the metrics, the sweep runner, forcelab test's
// suite, the arm model and the strategy registry. Nothing here runs a cycle or parses a file by
// itself.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <exception>
#include <functional>
#include <string>

#include "app/config/validate.hpp"

namespace forcelab::python {

namespace py = pybind11;

/// forcelab's asset folder for relative paths (scenarios, arms): an installed package's own copy
/// (set at import, from the package's folder) or the source tree's (FORCELAB_ASSET_DIR).
const std::string& assetDir();
void setAssetDir(std::string dir);

/// A scenario, sweep spec or arm description the parsers reject. Raised in Python as
/// forcelab.ScenarioError, whose message is the command line's one line (ConfigError::str())
/// and whose attributes are its parts.
class InputError : public std::exception {
 public:
  explicit InputError(app::ConfigError e) : error_(std::move(e)), line_(error_.str()) {}
  /// An error about an override ("--set KEY=VALUE: key ..."), in the scenario `file`.
  InputError(app::ConfigError e, const std::string& file);
  /// From a message already formatted as one line (Simulation::create's): `file` is the
  /// scenario's; the key and line are read back from "FILE:LINE: key 'K': ..." where present.
  static InputError fromLine(const std::string& line, const std::string& file);
  [[nodiscard]] const app::ConfigError& error() const { return error_; }
  /// The scenario file the error is in, and the override it is about (KEY=VALUE; empty: none).
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& override() const { return override_; }
  [[nodiscard]] const char* what() const noexcept override { return line_.c_str(); }

 private:
  app::ConfigError error_;
  std::string line_;
  std::string file_ = error_.file, override_;
};

/// The Python class InputError becomes (forcelab.ScenarioError, registered by the package).
void setScenarioErrorClass(py::object cls);

/// Runs `work` on a thread of its own with the GIL released, while the calling thread waits and,
/// every kPollS, takes the GIL back to run Python's signal handlers (PyErr_CheckSignals: on the
/// main thread, Ctrl-C raises KeyboardInterrupt there) and then `tick` (a progress callback; may
/// raise). When either raises, `cancel` is set, the work (which must watch `cancel`) is waited
/// for, and the Python exception propagates. An exception `work` throws is rethrown here. `work`
/// must not touch Python objects.
void runInterruptible(const std::function<void()>& work, std::atomic<bool>& cancel,
                      const std::function<void()>& tick = {});
/// The waiting thread's period: the latency of Ctrl-C is this plus one control cycle.
inline constexpr double kPollS = 0.01;

void bindScenario(py::module_& m);
void bindRun(py::module_& m);
void bindSweep(py::module_& m);
void bindTest(py::module_& m);
void bindModel(py::module_& m);
void bindStrategies(py::module_& m);

}  // namespace forcelab::python
