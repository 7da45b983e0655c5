// The scenario file (YAML), parsed and validated (README.md, "Scenario files"). Parsing never
// throws past parseScenario(): every problem becomes one ScenarioError that names the file, the
// key (dotted path), the line where known, what was found and what is allowed.
//
// A Scenario holds its consumers' own configuration types (the plant's SurfaceSpec and
// ActuatorSpec, the controller's TeleopScale, FilterSettings, HybridSettings and SafetyLimits),
// so their defaults are written once, where they are used. Every key is one row of the key table
// (app/config/scenario_keys.cpp), which binds it to its member here, with its shape, range, unit
// and meaning: the parser, --set, the session writer, `forcelab --list-keys` and README's table
// all come from it. Every key is optional; unknown keys are errors. Bounds beyond the contract's
// are sanity limits that keep a run finite. A null map ("rates:") keeps the defaults; a null list
// ("events:") is empty. Files over kMaxScenarioBytes, nested deeper than kMaxScenarioNesting or
// of more than kMaxScenarioNodes YAML nodes are rejected; a second YAML document is an error.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/config/expectations.hpp"
#include "app/config/overrides.hpp"
#include "app/config/urdf_loader.hpp"
#include "app/config/validate.hpp"
#include "control/model/arm_description.hpp"
#include "control/model/types.hpp"
#include "control/stack/control_stack.hpp"
#include "control/strategies/params.hpp"
#include "physics/world.hpp"

namespace forcelab::app {

/// Largest scenario accepted, deepest collection nesting, most YAML nodes (aliases expanded):
/// the bounds of a parse (hostile input), sized for the longest session the desktop app records
/// (app/output/session_writer.hpp: its writer checks what it writes against the same three).
/// 4 Mi nodes take about 2 GB while parsed (yaml-cpp's nodes, about 500 B each).
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{64} << 20;
inline constexpr int kMaxScenarioNesting = 16;
inline constexpr std::size_t kMaxScenarioNodes = std::size_t{4} << 20;

/// Hz. The defaults are the consumers' own.
struct Rates {
  double control = control::StackConfig{}.control_rate;
  double sensor = physics::SensorSpec{}.rate;
  double joystick = control::StackConfig{}.joystick_rate;
  double interpolator = control::StackConfig{}.interpolator_rate;
  double physics = physics::WorldConfig{}.physics_rate;
};

/// The DD Arm II's start pose of the shipped scenarios: tool 5 cm above the table, pointing down.
control::VecJ ddArmQ0();
/// The URDF robot name of the DD Arm II (assets/arms/ddarm2.urdf): the one arm whose start pose
/// without arm.q0 is a fixed one, ddArmQ0().
inline constexpr std::string_view kDdArmName = "ddarm2";
/// m: where a start pose without arm.q0 puts the tool point, above the surface's centre.
inline constexpr double kStartHeight = 0.05;

struct ArmConfig {
  std::string model = "assets/arms/ddarm2.urdf";  // as written in the file
  std::string model_path;                         // resolved absolute path
  /// rad, one per joint of the URDF. Default: ddArmQ0() on the DD Arm II; on any other arm the
  /// pose that puts the tool point kStartHeight above the surface's centre, pointing into it
  /// (control::startPoseAbove, inverse kinematics on the arm's model).
  control::VecJ q0;
  /// Set when q0 was solved for (no arm.q0): what forcelab chose, one line for the fronts.
  std::string q0_notice;
  /// What the URDF loader is asked for: the sensor and tool frames (empty: the loader chooses)
  /// and the radius of the contact tip it adds to an end effector without one.
  ArmRequest request;
  /// The arm, loaded from `model_path` while the scenario is parsed (shared, never changed).
  std::shared_ptr<const control::ArmDescription> desc;
  [[nodiscard]] int joints() const { return desc ? desc->joints_count() : 0; }
};

/// The sensor as a scenario describes it (the plant's SensorSpec and the controller's drop rule
/// are made from it).
struct SensorConfig {
  double noise = physics::SensorSpec{}.force_noise;  // N, force noise std dev
  int drop = control::StackConfig{}.drop;            // ignore one of every `drop` sets (0: none)
  double torque_noise_arm = 0.05;                    // m: torque noise std dev = noise * this
  int resolver_bits = physics::SensorSpec{}.resolver_bits;
};

/// The strategy a scenario runs when it names none.
inline constexpr std::string_view kDefaultStrategy = "integral";

/// eq. 27's default window as a time: the paper's 5 cycles at 300 Hz on the first three joints and
/// 3 on the wrist, 16.7 and 10 ms at any control rate (filters.velocity_window_s).
inline constexpr double kVelocityWindowS = 5.0 / 300, kWristVelocityWindowS = 3.0 / 300;

/// A strategy and its gains, as written (values per axis, per joint or one; a single number follows
/// control::scalarFill: it fills every value, except for task gains whose rotational axes have
/// their own unit, where it sets x, y, z and the rotational axes keep their defaults).
struct ControllerConfig {
  std::string type = std::string(kDefaultStrategy);
  std::map<std::string, control::GainValue> gains;  // only the gains the file sets
  std::map<std::string, int> gain_lines;            // line of each gain, for messages
  int line = 0;
};

/// The safety filter's limits, and the real-time watchdog's (control::SafetyLimits::torque_limit
/// and sensor_rate are not keys: they come from actuator.torque_limit and rates.sensor).
/// The overrun watchdog's default as a time: 10 consecutive overruns at 300 Hz, 33 ms of a loop
/// that does not keep up, at any control rate.
inline constexpr double kOverrunLimitS = 10.0 / 300;

struct SafetyConfig {
  control::SafetyLimits limits;
  /// Consecutive real-time overruns that stop the run: as the file gives it, or kOverrunLimitS of
  /// them at rates.control (10 at 300 Hz) when it gives none.
  int overrun_limit = 10;
};

/// The in-memory log of an open-ended desktop session: a ring of this size keeps the newest rows
/// (a headless run keeps every row, sized from duration and rate).
struct LogConfig {
  double memory_mb = 256;  // MiB
};

struct InputEntry {
  double t = 0;
  control::Vec6 axes = control::Vec6::Zero();  // deflections in [-1, 1]
};

struct Event {
  double t = 0;
  std::optional<ControllerConfig> controller;        // switch strategy (with its gains)
  std::map<std::string, control::GainValue> gains;   // change gains of the running strategy
  std::optional<bool> bidirectional;                 // hybrid switching direction
  std::optional<std::array<double, 2>> thresholds;   // hybrid {to_force, from_force}, N
  bool zero_sensor = false;                          // re-zero the force sensor bias
  std::optional<bool> sensor_fault;                  // the plant's force sensor fails / recovers
  std::optional<bool> resolver_fault;                // the plant's resolvers freeze / recover
  std::optional<control::SafetyReason> safety_stop;  // a safety stop (operator or watchdog)
  bool clear_stop = false;                           // the operator clears a safety stop
  int line = 0;
};

struct Scenario {
  std::string file;       // as given
  std::string dir;        // folder of the file
  double duration = 4.0;  // s
  std::uint64_t seed = 1;
  Rates rates;
  ArmConfig arm;
  /// Per joint; empty torque_limit: the URDF's efforts; empty friction (coulomb) and viscous: none.
  physics::ActuatorSpec actuator;
  SensorConfig sensor;
  physics::SurfaceSpec surface;
  control::TeleopScale teleop;
  /// filters.velocity_window holds cycles: as the file gives them, else velocity_window_s at
  /// rates.control (round(s x rate), at least 1).
  control::FilterSettings filters;
  /// s per joint, eq. 27's window as a time (filters.velocity_window_s); empty: not given
  /// (kVelocityWindowS on joints 1-3, kWristVelocityWindowS on the others).
  control::VecJ velocity_window_s;
  ControllerConfig controller;
  control::HybridSettings hybrid;
  SafetyConfig safety;
  LogConfig log;
  std::vector<InputEntry> input;
  std::vector<Event> events;
  std::vector<Expectation> expect;  // the checks its run must pass (app/config/expectations.hpp)
};

/// A problem in the scenario (see app/config/validate.hpp).
using ScenarioError = ConfigError;

/// Parses and validates. On error returns std::nullopt and fills `err`.
/// `asset_dir` is forcelab's own asset folder (second place relative paths are looked up).
/// `opt`: --set overrides applied to the file's YAML tree before it is read, and the replay rule
/// (app/config/overrides.hpp); an error about an override names it ("--set KEY=VALUE: key ...").
std::optional<Scenario> parseScenario(const std::string& path, const std::string& asset_dir,
                                      ScenarioError& err, const ParseOptions& opt = {});
/// Same, from text already in memory (the fuzzer's entry point). `path` is used for messages and
/// to resolve relative paths.
std::optional<Scenario> parseScenarioText(const std::string& text, const std::string& path,
                                          const std::string& asset_dir, ScenarioError& err,
                                          const ParseOptions& opt = {});

/// Resolves a relative path against the scenario folder, then the asset folder (and the asset
/// folder's parent, so "assets/arms/x.urdf" works). Empty when found nowhere.
std::string resolvePath(const std::string& rel, const std::string& scenario_dir,
                        const std::string& asset_dir);

}  // namespace forcelab::app
