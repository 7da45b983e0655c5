// Command-line overrides of scenario keys (--set KEY=VALUE), applied to the parsed YAML tree
// before the scenario parser reads it, so an override goes through the same validation as the file
// and equals editing it.
//
// KEY is a dotted scenario key with list indices: `surface.stiffness`, `controller.gains.Kv[2]`,
// `arm.q0[3]`, `events[1].gains.Kfi`. VALUE is YAML (`1e5`, `impedance`, `[1, 2, 3]`, `{Kfi: 8}`;
// empty: null, so `events=` empties the list). The rules:
// - A map key the tree does not have is created (with its parents), as if typed into the file.
// - An index into a list the tree holds must be inside it. An index into a list key the file
//   leaves out, or gives as one number, first fills the whole list the way the parser would
//   (the default, or the scalar rule of that key: `Kv: 10` is [10, 10, 10, rx, ry, rz defaults]),
//   then sets the element. An index into a key that is not a list is an error.
// - Overriding controller.type with another strategy first drops what belongs to the original
//   one: the file's controller.gains and, unless keep_events, the `gains` of the events before the
//   first `controller` switch event (an event left with only its `t` is dropped). This is the
//   replay rule of a recorded session: the operator's inputs stay, the original law's tuning goes.
// Overrides apply in the order given (the controller.type rule first).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/config/validate.hpp"

namespace forcelab::app {

/// One --set KEY=VALUE.
struct Override {
  std::string raw;    // KEY=VALUE as given
  std::string key;    // the key, canonical (no spaces, no leading zeros in an index)
  std::string value;  // the YAML text after '='
};

/// How a scenario is parsed beyond its text: --set overrides and the replay rule.
struct ParseOptions {
  std::vector<Override> overrides;
  /// With a controller.type override: keep the events' gains of the original strategy.
  bool keep_events = false;
};

/// Parses "KEY=VALUE" (key syntax only; the value is checked when applied). The key is made
/// canonical ("arm.q0[00]" is "arm.q0[0]"). False with `err` ("--set ARG: ...", one line, ARG
/// shortened as every quoted input is).
bool parseOverride(const std::string& arg, Override& out, ConfigError& err);
/// An override from a key and a value (the sweep's axes).
Override makeOverride(const std::string& key, const std::string& value);
/// Appends a user's override to `list`, refusing a second one of the same (canonical) key, as a
/// file refuses a key given twice. False with `err`.
bool addOverride(std::vector<Override>& list, const Override& o, ConfigError& err);
/// Every "--set KEY=VALUE" argument of a command line, parsed and added in order (parseOverride,
/// then addOverride). False with `err` at the first bad one.
bool addOverrides(std::vector<Override>& list, const std::vector<std::string>& args,
                  ConfigError& err);
/// "--set ARG" for messages, ARG shortened (cfg::shorten).
std::string overrideLabel(const std::string& raw);

/// The whole list a key holds once parsed (its default or its scalar rule applied), for an index
/// into a key the tree does not give as a list: a YAML sequence, or nullopt with `why` ("found
/// X; allowed Y"). `key` is the list's key, e.g. "controller.gains.Kv".
using ListOf = std::function<std::optional<YAML::Node>(const std::string& key, std::string& why)>;

/// Applies `opt` to `root` (the controller.type rule, then every override in order). False with
/// `err` naming the override and the key.
bool applyOverrides(YAML::Node& root, const ParseOptions& opt, const ListOf& list_of,
                    ConfigError& err);

/// Which override (index into opt.overrides) an error at scenario key `key` is about: the last
/// one whose key is `key`, else the last inside it or above it; -1 when none.
int overrideFor(const ParseOptions& opt, const std::string& key);

/// A number as YAML text that reads back to the same double (shortest round-trip form).
std::string yamlNumber(double v);

}  // namespace forcelab::app
