// The scenario file (YAML), parsed and validated. See ../shared/CONTRACT.md and README.md.
// Parsing never throws past parseScenario(): every problem becomes one ScenarioError that names
// the file, the key (dotted path), the line where known, what was found and what is allowed.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "control/types.hpp"

namespace forcelab::app {

struct Rates {
  double control = 300, sensor = 416, joystick = 30, interpolator = 150, physics = 3000;  // Hz
};

struct ArmConfig {
  std::string model = "assets/arms/ddarm2.urdf";  // as written in the file
  std::string model_path;                         // resolved absolute path
  control::Vec6 q0 = (control::Vec6() << 0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0).finished();  // rad: tool 5 cm above the table, pointing down
  std::string sensor_frame = "ft_sensor";
  std::string tool_frame = "tool_tip";
};

struct ActuatorConfig {
  double torque_scale = 1.0;                  // delivered / commanded torque
  control::Vec6 torque_limit = control::Vec6::Constant(-1);  // N m; <0 = from URDF effort
  control::Vec6 friction = control::Vec6::Zero();            // N m, Coulomb
  control::Vec6 viscous = control::Vec6::Zero();             // N m s/rad
};

struct SensorConfig {
  double noise = 0.1;   // N, std dev of force noise (torque noise scales by `torque_noise_arm`)
  int drop = 4;         // ignore one of every `drop` sets (0: none)
  double torque_noise_arm = 0.05;  // m: torque noise std dev = noise * this
  int resolver_bits = 16;
};

struct SurfaceConfig {
  std::string type = "table";    // table (top face, +z task = down) or wall (+z task = +x world)
  double stiffness = 1.0e4;      // N/m
  double damping = 20;           // N s/m
  double friction = 0.3;         // Coulomb coefficient
  control::Vec3 position = control::Vec3(0.9, 0.0, 0.3);  // m, world: centre of the top face
  control::Vec3 size = control::Vec3(0.8, 0.8, 0.05);     // m, extents (x, y, thickness)
};

struct TeleopConfig {
  double max_speed = 0.2, max_turn = 0.5, max_force = 20, max_torque = 2;
};

struct FilterConfig {
  std::array<int, control::kJoints> velocity_window = {5, 5, 5, 3, 3, 3};  // n of eq. 27
  double force_cutoff = 10;   // a of eq. 5/6, rad/s
};

/// A strategy and its gains, as written (values are per-axis; a scalar fills all six).
struct ControllerConfig {
  std::string type = "integral";
  std::map<std::string, control::Vec6> gains;   // only the gains the file sets
  std::map<std::string, int> gain_lines;         // line of each gain, for messages
  int line = 0;
};

struct HybridConfig {
  std::array<bool, control::kAxes> force_axes = {false, false, true, false, false, false};
  double to_force = 2.0, from_force = 1.0;  // N
  bool bidirectional = true;
};

struct InputEntry {
  double t = 0;
  control::Vec6 axes = control::Vec6::Zero();   // deflections in [-1, 1]
};

struct Event {
  double t = 0;
  std::optional<ControllerConfig> controller;    // switch strategy (with its gains)
  std::map<std::string, control::Vec6> gains;    // change gains of the running strategy
  std::optional<bool> bidirectional;             // hybrid switching direction
  bool zero_sensor = false;                      // re-zero the force sensor bias
  int line = 0;
};

struct Scenario {
  std::string file;        // as given
  std::string dir;         // folder of the file
  double duration = 4.0;   // s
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
  std::vector<InputEntry> input;
  std::vector<Event> events;
};

struct ScenarioError {
  std::string file, key;
  int line = 0;         // 1-based; 0 when unknown
  std::string message;  // "found X; allowed Y"
  /// One line for stderr: "FILE:LINE: key 'KEY': MESSAGE".
  [[nodiscard]] std::string str() const;
};

/// Parses and validates. On error returns std::nullopt and fills `err`.
/// `asset_dir` is forcelab's own asset folder (second place relative paths are looked up).
std::optional<Scenario> parseScenario(const std::string& path, const std::string& asset_dir,
                                      ScenarioError& err);
/// Same, from text already in memory (the fuzzer's entry point). `path` is used for messages and
/// to resolve relative paths.
std::optional<Scenario> parseScenarioText(const std::string& text, const std::string& path,
                                          const std::string& asset_dir, ScenarioError& err);

/// Resolves a relative path against the scenario folder, then the asset folder (and the asset
/// folder's parent, so "assets/arms/x.urdf" works). Empty when found nowhere.
std::string resolvePath(const std::string& rel, const std::string& scenario_dir,
                        const std::string& asset_dir);

}  // namespace forcelab::app
