// forcelab._forcelab: the module's entry, its error translation and the interruptible wait.
#include <pybind11/stl.h>

#include <cctype>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "app/python/binding.hpp"

namespace forcelab::python {

namespace {

std::string& assetDirStore() {
  static std::string dir = FORCELAB_ASSET_DIR;
  return dir;
}

py::object& scenarioErrorClass() {
  // Leaked on purpose: a Python object must not be released after the interpreter is gone.
  static auto* cls = new py::object();
  return *cls;
}

/// The "found X; allowed Y" parts of a message (empty when it is not of that form).
void splitFoundAllowed(const std::string& msg, py::object& found, py::object& allowed) {
  found = py::none();
  allowed = py::none();
  if (msg.rfind("found ", 0) != 0) return;
  const std::size_t sep = msg.rfind("; allowed ");
  if (sep == std::string::npos) return;
  found = py::str(msg.substr(6, sep - 6));
  allowed = py::str(msg.substr(sep + 10));
}

void raiseScenarioError(const InputError& e) {
  const app::ConfigError& c = e.error();
  py::object cls = scenarioErrorClass();
  if (!cls) cls = py::reinterpret_borrow<py::object>(PyExc_ValueError);
  py::object found, allowed;
  splitFoundAllowed(c.message, found, allowed);
  py::object exc;
  if (cls.ptr() == PyExc_ValueError) {
    exc = cls(e.what());
  } else {
    auto text = [](const std::string& v) {
      return v.empty() ? py::object(py::none()) : py::object(py::str(v));
    };
    exc = cls(e.what(), py::arg("file") = text(e.file()), py::arg("override") = text(e.override()),
              py::arg("line") = c.line > 0 ? py::object(py::int_(c.line)) : py::object(py::none()),
              py::arg("key") = text(c.key), py::arg("found") = found, py::arg("allowed") = allowed);
  }
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

}  // namespace

const std::string& assetDir() { return assetDirStore(); }
void setAssetDir(std::string dir) { assetDirStore() = std::move(dir); }
void setScenarioErrorClass(py::object cls) { scenarioErrorClass() = std::move(cls); }

InputError::InputError(app::ConfigError e, const std::string& file) : InputError(std::move(e)) {
  constexpr std::string_view kSet = "--set ";
  file_ = file;
  if (error_.file.rfind(kSet, 0) == 0) override_ = error_.file.substr(kSet.size());
}

InputError InputError::fromLine(const std::string& line, const std::string& file) {
  app::ConfigError c;
  c.file = file;
  std::string rest = line;
  if (!file.empty() && rest.rfind(file + ":", 0) == 0) {
    rest = rest.substr(file.size() + 1);
    std::size_t digits = 0;
    while (digits < rest.size() && std::isdigit(static_cast<unsigned char>(rest[digits]))) ++digits;
    if (digits > 0 && digits < rest.size() && rest[digits] == ':') {
      c.line = std::stoi(rest.substr(0, digits));
      rest = rest.substr(digits + 1);
    }
    if (rest.rfind(" ", 0) == 0) rest = rest.substr(1);
    if (rest.rfind("key '", 0) == 0) {
      const std::size_t end = rest.find("': ");
      if (end != std::string::npos) {
        c.key = rest.substr(5, end - 5);
        rest = rest.substr(end + 3);
      }
    }
    c.message = rest;
    InputError e(c);
    if (e.line_ == line) return e;  // read back exactly; else keep the line as it came
  }
  c = app::ConfigError{};
  c.file = file;
  c.whole = line;
  return InputError(c);
}

void runInterruptible(const std::function<void()>& work, std::atomic<bool>& cancel,
                      const std::function<void()>& tick) {
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mu);
    done = true;
    cv.notify_all();
  });
  auto finishedWithin = [&](double s) {
    py::gil_scoped_release released;
    std::unique_lock<std::mutex> lock(mu);
    return cv.wait_for(lock, std::chrono::duration<double>(s), [&] { return done; });
  };
  try {
    while (!finishedWithin(kPollS)) {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (tick) tick();
    }
    if (tick) tick();
  } catch (...) {
    cancel.store(true);
    {
      py::gil_scoped_release released;
      worker.join();
    }
    throw;
  }
  worker.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace forcelab::python

PYBIND11_MODULE(_forcelab, m) {
  namespace fp = forcelab::python;
  namespace py = pybind11;
  m.doc() = "forcelab's C++ part; use the package forcelab (its __init__ documents the API).";
  m.attr("__version__") = FORCELAB_VERSION;
  m.def("asset_dir", &fp::assetDir,
        "forcelab's asset folder (relative paths are looked up there).");
  m.def("_set_asset_dir", &fp::setAssetDir);
  m.def("_set_scenario_error", &fp::setScenarioErrorClass);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fp::InputError& e) {
      fp::raiseScenarioError(e);
    }
  });
  fp::bindScenario(m);
  fp::bindRun(m);
  fp::bindSweep(m);
  fp::bindTest(m);
  fp::bindModel(m);
  fp::bindStrategies(m);
}
