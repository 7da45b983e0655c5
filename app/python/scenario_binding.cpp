#include "app/python/scenario_binding.hpp"

#include <pybind11/stl.h>

#include <filesystem>
#include <vector>

#include "app/config/overrides.hpp"
#include "app/python/binding.hpp"
#include "app/python/scenario_values.hpp"

namespace forcelab::python {

namespace {

std::shared_ptr<const ScenarioHandle> parse(ScenarioHandle h) {
  app::ScenarioError err;
  std::optional<app::Scenario> sc =
      app::parseScenarioText(h.text, h.path, assetDir(), err, h.options);
  if (!sc) throw InputError(err, h.path);
  h.scenario = std::make_shared<const app::Scenario>(std::move(*sc));
  return std::make_shared<const ScenarioHandle>(std::move(h));
}

void addOverrides(app::ParseOptions& opt, const std::vector<std::string>& sets,
                  const std::string& file) {
  app::ConfigError ce;
  if (!app::addOverrides(opt.overrides, sets, ce)) throw InputError(ce, file);
}

}  // namespace

std::string resolveInputPath(const std::string& path, const char* folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty() || fs::exists(path, ec)) return path;
  std::string p = app::resolvePath(path, "", assetDir());
  if (p.empty()) p = app::resolvePath(path, "", (fs::path(assetDir()) / folder).string());
  return p.empty() ? path : p;
}

std::shared_ptr<const ScenarioHandle> loadScenario(const std::string& path,
                                                   const std::vector<std::string>& sets,
                                                   bool keep_events) {
  ScenarioHandle h;
  h.path = resolveInputPath(path, "scenarios");
  app::ConfigError err;
  std::optional<std::string> text =
      app::readConfigFile(h.path, app::kMaxScenarioBytes, "scenario", err);
  if (!text) throw InputError(err);
  h.text = std::move(*text);
  h.options.keep_events = keep_events;
  addOverrides(h.options, sets, h.path);
  return parse(std::move(h));
}

std::shared_ptr<const ScenarioHandle> withOverrides(const ScenarioHandle& base,
                                                    const std::vector<std::string>& sets,
                                                    bool keep_events) {
  ScenarioHandle h;
  h.path = base.path;
  h.text = base.text;
  h.options = base.options;
  h.options.keep_events = keep_events;
  // A copy's override of a key the original already overrides replaces it (applied after it);
  // within one call a key given twice is refused, as on the command line.
  app::ParseOptions more;
  addOverrides(more, sets, h.path);
  std::vector<app::Override>& list = h.options.overrides;
  for (const app::Override& o : more.overrides)
    std::erase_if(list, [&](const app::Override& b) { return b.key == o.key; });
  list.insert(list.end(), more.overrides.begin(), more.overrides.end());
  return parse(std::move(h));
}

void bindScenario(py::module_& m) {
  py::class_<ScenarioHandle, std::shared_ptr<ScenarioHandle>>(m, "ScenarioHandle")
      .def_readonly("path", &ScenarioHandle::path)
      .def_readonly("text", &ScenarioHandle::text)
      .def_property_readonly("overrides",
                             [](const ScenarioHandle& h) {
                               std::vector<std::string> out;
                               for (const auto& o : h.options.overrides) out.push_back(o.raw);
                               return out;
                             })
      .def_property_readonly("keep_events",
                             [](const ScenarioHandle& h) { return h.options.keep_events; })
      .def_property_readonly("notices",
                             [](const ScenarioHandle& h) {
                               return h.scenario->arm.desc ? h.scenario->arm.desc->notices
                                                           : std::vector<std::string>{};
                             })
      .def("values", [](const ScenarioHandle& h) { return scenarioValues(*h.scenario); })
      .def(
          "with_overrides",
          [](const ScenarioHandle& h, const std::vector<std::string>& sets, bool keep_events) {
            py::gil_scoped_release released;
            return std::const_pointer_cast<ScenarioHandle>(withOverrides(h, sets, keep_events));
          },
          py::arg("sets"), py::arg("keep_events"));
  m.def(
      "load_scenario",
      [](const std::string& path, const std::vector<std::string>& sets, bool keep_events) {
        py::gil_scoped_release released;
        return std::const_pointer_cast<ScenarioHandle>(loadScenario(path, sets, keep_events));
      },
      py::arg("path"), py::arg("sets"), py::arg("keep_events"));
  m.def("resolve_input_path", &resolveInputPath, py::arg("path"), py::arg("folder"));
}

}  // namespace forcelab::python
