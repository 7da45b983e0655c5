// forcelab.Scenario's C++ side: a parsed scenario with the text and overrides it came from.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/config/scenario.hpp"

namespace forcelab::python {

/// A scenario as the command line would run it: the file's text as read once at load, the
/// --set overrides and the replay rule, and the parse of both (immutable; a modified copy is a
/// new parse of the same text with more overrides).
struct ScenarioHandle {
  std::string path;  // the file, resolved
  std::string text;  // its text when loaded
  app::ParseOptions options;
  std::shared_ptr<const app::Scenario> scenario;
};

/// An input file's path as Python takes it: the path as given if it exists, else relative to the
/// asset folder, then to its `folder` ("scenarios": "default.yaml" names the shipped default;
/// "sweeps"). As given when found nowhere (the reader's message then names it).
std::string resolveInputPath(const std::string& path, const char* folder);

/// Loads `path` with the overrides `sets` ("KEY=VALUE" each, as --set takes them). Throws
/// InputError (forcelab.ScenarioError) with the command line's message.
std::shared_ptr<const ScenarioHandle> loadScenario(const std::string& path,
                                                   const std::vector<std::string>& sets,
                                                   bool keep_events);
/// `base` with more overrides after its own (and the replay rule set or kept).
std::shared_ptr<const ScenarioHandle> withOverrides(const ScenarioHandle& base,
                                                    const std::vector<std::string>& sets,
                                                    bool keep_events);

}  // namespace forcelab::python
