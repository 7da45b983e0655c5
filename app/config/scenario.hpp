// The scenario file (YAML), parsed and validated (README.md, "Scenario files"). Parsing never
// throws past parseScenario(): every problem becomes one ScenarioError that names the file, the
// key (dotted path), the line where known, what was found and what is allowed.
//
// Every key, its meaning and what it accepts are in one table, app/config/scenario_keys.hpp (the
// parser's ranges; `forcelab --list-keys` prints it). Every key is optional; unknown keys are
// errors. Bounds beyond the contract's are sanity limits that keep a run finite. Force axes are
// each named once. An event needs `t` and at least one action. A null map ("rates:") keeps the
// defaults; a null list ("events:") is empty. Files over kMaxScenarioBytes or nested deeper than
// kMaxScenarioNesting are rejected before YAML parsing; a second YAML document is an error.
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
#include "app/config/validate.hpp"
#include "control/model/arm_description.hpp"
#include "control/model/types.hpp"
#include "control/stack/safety_filter.hpp"
#include "control/strategies/params.hpp"

namespace forcelab::app {

/// Largest scenario accepted, and deepest collection nesting (hostile-input guards).
inline constexpr std::size_t kMaxScenarioBytes = 64u << 10;
inline constexpr int kMaxScenarioNesting = 16;

struct Rates {
  double control = 300, sensor = 416, joystick = 30, interpolator = 150, physics = 3000;  // Hz
};

/// The DD Arm II's start pose of the shipped scenarios: tool 5 cm above the table, pointing down.
control::VecJ ddArmQ0();

struct ArmConfig {
  std::string model = "assets/arms/ddarm2.urdf";  // as written in the file
  std::string model_path;                         // resolved absolute path
  /// rad, one per joint of the URDF; default: ddArmQ0() for a six-joint arm, zeros otherwise.
  control::VecJ q0;
  /// Empty (not given): `ft_sensor` if the URDF has it, else the last link (urdf_loader.hpp).
  std::string sensor_frame;
  /// Empty (not given): `tool_tip` if the URDF has it, else the end of the chain.
  std::string tool_frame;
  double tip_radius = 0.01;  // m, of the contact tip added to an end effector without one
  /// The arm, loaded from `model_path` while the scenario is parsed (shared, never changed).
  std::shared_ptr<const control::ArmDescription> desc;
  [[nodiscard]] int joints() const { return desc ? desc->joints_count() : 0; }
};

/// Per-joint values have one entry per joint of the arm.
struct ActuatorConfig {
  double torque_scale = 1.0;   // delivered / commanded torque
  control::VecJ torque_limit;  // N m; empty or <0 = from URDF effort
  control::VecJ friction;      // N m, Coulomb (empty: none)
  control::VecJ viscous;       // N m s/rad (empty: none)
};

struct SensorConfig {
  double noise = 0.1;  // N, std dev of force noise (torque noise scales by `torque_noise_arm`)
  int drop = 4;        // ignore one of every `drop` sets (0: none)
  double torque_noise_arm = 0.05;  // m: torque noise std dev = noise * this
  int resolver_bits = 16;
};

struct SurfaceConfig {
  std::string type = "table";  // table (top face, +z task = down) or wall (+z task = +x world)
  double stiffness = 1.0e4;    // N/m
  double damping = 20;         // N s/m
  double friction = 0.3;       // Coulomb coefficient
  control::Vec3 position = control::Vec3(0.9, 0.0, 0.3);  // m, world: centre of the top face
  control::Vec3 size = control::Vec3(0.8, 0.8, 0.05);     // m, extents (x, y, thickness)
};

struct TeleopConfig {
  double max_speed = 0.2, max_turn = 0.5, max_force = 20, max_torque = 2;
};

/// eq. 27's default window as a time: the paper's 5 cycles at 300 Hz on the first three joints and
/// 3 on the wrist, 16.7 and 10 ms at any control rate.
inline constexpr double kVelocityWindowS = 5.0 / 300, kWristVelocityWindowS = 3.0 / 300;

struct FilterConfig {
  /// n of eq. 27 per joint, cycles: as the file gives it (`velocity_window`), or from
  /// velocity_window_s at rates.control (round(s x rate), at least 1) when it gives none.
  std::array<int, control::kMaxJoints> velocity_window = {5, 5, 5, 3, 3, 3, 3};
  /// s per joint, eq. 27's window as a time (`velocity_window_s`).
  std::array<double, control::kMaxJoints> velocity_window_s = {
      kVelocityWindowS,      kVelocityWindowS,      kVelocityWindowS,     kWristVelocityWindowS,
      kWristVelocityWindowS, kWristVelocityWindowS, kWristVelocityWindowS};
  bool velocity_window_given = false;  // the file gives n in cycles
  double force_cutoff = 10;            // a of eq. 5/6, rad/s
};

/// A strategy and its gains, as written (values per axis, per joint or one; a single number follows
/// control::scalarFill: it fills every value, except for task gains whose rotational axes have
/// their own unit, where it sets x, y, z and the rotational axes keep their defaults).
struct ControllerConfig {
  std::string type = "integral";
  std::map<std::string, control::GainValue> gains;  // only the gains the file sets
  std::map<std::string, int> gain_lines;            // line of each gain, for messages
  int line = 0;
};

struct HybridConfig {
  std::array<bool, control::kAxes> force_axes = {false, false, true, false, false, false};
  double to_force = 2.0, from_force = 1.0;  // N
  bool bidirectional = true;
  int release_ticks = 3;  // 150 Hz ticks below from_force before a release (1: the paper's rule)
};

/// The overrun watchdog's default as a time: 10 consecutive overruns at 300 Hz, 33 ms of a loop
/// that does not keep up, at any control rate.
inline constexpr double kOverrunLimitS = 10.0 / 300;

struct SafetyConfig {
  double max_force = 150;      // N, measured contact force norm that stops the run
  double max_speed = 2.0;      // m/s, tool speed that stops the run
  double max_turn = 10.0;      // rad/s, tool angular speed that stops the run (0: none)
  control::VecJ joint_speed;   // rad/s per joint (0: none); empty: the URDF's velocity limits
  double torque_rate = 20000;  // N m/s, per-joint torque rate limit
  /// Consecutive real-time overruns that stop the run: as the file gives it, or
  /// kOverrunLimitS of them at rates.control (10 at 300 Hz) when it gives none.
  int overrun_limit = 10;
  bool overrun_limit_given = false;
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
  ActuatorConfig actuator;
  SensorConfig sensor;
  SurfaceConfig surface;
  TeleopConfig teleop;
  FilterConfig filters;
  ControllerConfig controller;
  HybridConfig hybrid;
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
