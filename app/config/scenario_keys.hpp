// The scenario file's keys, once: app/config/scenario_keys.cpp holds one table row per key, which
// binds the key to its member of Scenario (or of an input entry, an event, a controller), with
// its shape, the interval of numbers accepted (with its unit), what else it accepts and its
// meaning. Everything below comes from that one table through one loop (app/config/key_table.hpp):
// the parser, the list a --set index fills, the YAML a session is written as, the comparison of
// two scenarios, `forcelab --list-keys` and README's "Scenario files" table (a test checks the
// README against that output). Defaults are the members' initialisers (README's YAML block is
// checked by a test that parses it).
#pragma once

#include <yaml-cpp/yaml.h>

#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/config/scenario.hpp"
#include "app/config/validate.hpp"

namespace forcelab::app {

/// At most this many simulator steps in one control cycle (rates.physics <= this x
/// rates.control). The parser refuses more; the plant's loop never runs more (a cycle then costs
/// at most about 12 ms of wall time at Bullet's 12 us a contact step).
inline constexpr int kMaxPhysicsStepsPerCycle = 1000;

namespace keys {
/// One key as listed (`forcelab --list-keys`, README's table, the tests of the ranges).
struct KeyInfo {
  std::string key;  // dotted, list entries as input[i].t
  std::string meaning;
  cfg::Range range{};
  bool numeric = false;  // the key holds numbers checked against `range`
  bool integer = false;  // ... whole numbers
  std::string accepted;  // the table's "accepted" cell: "[10, 20000] Hz; <= rates.control"
};
}  // namespace keys

/// Every key, in the table's order.
const std::vector<keys::KeyInfo>& scenarioKeys();
/// The table in Markdown (key, meaning, accepted), as README's "Scenario files" shows it.
std::string scenarioKeyTable();

/// Reads a scenario's YAML tree into `s` (its file and folder set): every key, checked. Throws
/// cfg::Fail with the first problem.
void readScenarioTree(const cfg::Val& root, Scenario& s, const std::string& asset_dir);

/// The scenario as YAML, every key it sets (through yaml-cpp's emitter), after `comment` (lines
/// of a leading comment; empty: none). Read back, it gives the same scenario (sameScenario).
/// `nodes`, when given, receives the count of YAML nodes written (a reader's bound).
std::string scenarioYaml(const Scenario& s, const std::string& comment,
                         std::size_t* nodes = nullptr);

/// Whether `a` and `b` hold the same value for every key; else the first key that differs, with
/// both values, in `difference` ("surface.stiffness: 10000 / 20000").
bool sameScenario(const Scenario& a, const Scenario& b, std::string* difference = nullptr);

/// The whole list `key` holds in a parsed scenario (its default or scalar rule applied), for a
/// --set index into a key the file leaves out or gives as one number; nullopt with `why`.
std::optional<YAML::Node> scenarioListOf(const Scenario& s, const std::string& key,
                                         std::string& why);

/// The value of a number key (a gain's default_from: "filters.force_cutoff"); nullopt when `key`
/// is not one.
std::optional<double> scenarioNumber(const Scenario& s, std::string_view key);

}  // namespace forcelab::app
