// The one way forcelab reads YAML: scenarios, recorded sessions, gamepad mappings, sweep specs and
// --set values all go through loadYamlText().
//
// It parses one document itself, with yaml-cpp's YAML::Parser and a node builder of its own (a
// YAML::EventHandler that builds YAML::Nodes through the public API, anchors and aliases
// included), instead of YAML::Load / YAML::LoadAll. yaml-cpp 0.7.0 (Debian 12) loops forever in
// LoadAll on input its parser fails to consume (a file holding "\n,\n": one null document after
// another, until memory runs out; fixed upstream in jbeder/yaml-cpp#1319, not in 0.7.0). Here:
// - the parse stops at the second document: a real one (after "---" or "...") is "found 2 YAML
//   documents"; one that starts where the first did, or without a document marker, is input the
//   parser could not consume, reported as malformed YAML at its line;
// - the work is bounded: at most `max_nodes` nodes, counted with every alias expanded (an alias
//   weighs what its anchored node does, so nested aliases cannot multiply the work of whoever
//   walks the tree), collections nested at most `max_nesting` deep (checked on the text before
//   yaml-cpp recurses, and again on the events), no alias to a collection that contains it;
// - the stop check (installed by the program's signal handling: setYamlStopCheck) is read every
//   2 KiB of input the scanner reads and at every node, so SIGINT/SIGTERM end a parse at once.
//
// yaml-cpp's public API cannot set a node's source mark, so the builder keeps each node's line in
// the node's tag, as "!@LINE" (cfg::lineOf reads it; no reader of forcelab's looks at tags).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <optional>
#include <string>

namespace forcelab::app {

struct ConfigError;

struct YamlLimits {
  int max_nesting = 16;  // collections inside collections
  /// Nodes (scalars, nulls, lists, maps; aliases expanded). 0: two a byte of the text, plus 64
  /// (no alias-free document has more: every node but an empty one takes at least a byte, and
  /// an empty one a separator), so aliases can at most double the work the text itself gives.
  std::size_t max_nodes = 0;
  bool aliases = true;  // false: an anchor or an alias is an error (--set values)
  bool marks = true;    // false: no line on the nodes (a value from the command line has none)
  /// What the reader expects, for the "allowed" part of a malformed-YAML message.
  const char* allowed = "a YAML map";
};

/// Parses YAML text for `file` (used in messages): no NUL byte, one document, within `lim`. An
/// empty text is a null node. On failure: nullopt and `err` (one line: "found X; allowed Y"), also
/// when the stop check fired ("interrupted by a stop signal").
std::optional<YAML::Node> loadYamlText(const std::string& text, const std::string& file,
                                       const YamlLimits& lim, ConfigError& err);
/// The same with the default limits and `max_nesting`.
std::optional<YAML::Node> loadYamlText(const std::string& text, const std::string& file,
                                       int max_nesting, ConfigError& err);

/// What loadYamlText asks, often, whether the program should stop (the program's signal handler
/// installs it; none: never). Must be async-signal-safe to read and cheap.
using YamlStopCheck = bool (*)() noexcept;
void setYamlStopCheck(YamlStopCheck check) noexcept;
/// What the installed stop check says now (false without one): for the readers' own long loops.
bool yamlStopRequested() noexcept;

namespace cfg {
/// The 1-based line loadYamlText recorded on `n`; `fallback` when it has none (a node built in
/// code, a value from the command line, an undefined node).
int lineOf(const YAML::Node& n, int fallback);
}  // namespace cfg

}  // namespace forcelab::app
