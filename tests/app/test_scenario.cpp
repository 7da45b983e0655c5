// The scenario parser: defaults, every key, and each class of error with its key and line.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/config/scenario.hpp"
#include "app/config/scenario_keys.hpp"
#include "control/strategies/strategy.hpp"

namespace {

namespace fs = std::filesystem;
using forcelab::app::parseScenario;
using forcelab::app::parseScenarioText;
using forcelab::app::resolvePath;
using forcelab::app::Scenario;
using forcelab::app::ScenarioError;
using forcelab::control::Vec6;

const std::string kAssets = FORCELAB_ASSET_DIR;

/// A scenario text parsed as if it were the file /tmp/.../s.yaml (that folder exists).
struct Tmp {
  fs::path dir;
  explicit Tmp(const std::string& tag) {
    dir = fs::temp_directory_path() /
          ("forcelab_test_scenario_" + tag + "_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~Tmp() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  [[nodiscard]] std::string path(const std::string& name = "s.yaml") const {
    return (dir / name).string();
  }
};

std::optional<Scenario> parse(const std::string& text, ScenarioError& err) {
  static const Tmp tmp("text");
  return parseScenarioText(text, tmp.path(), kAssets, err);
}

/// Parses text that must fail; returns the one-line message.
std::string failure(const std::string& text, ScenarioError* out = nullptr) {
  ScenarioError err;
  const auto s = parse(text, err);
  EXPECT_FALSE(s) << "accepted:\n" << text;
  if (out) *out = err;
  const std::string m = err.str();
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  return m;
}

/// Expects the error's key and line exactly, and the message to contain `what`.
void expectError(const std::string& text, const std::string& key, int line,
                 const std::string& what) {
  ScenarioError err;
  const std::string m = failure(text, &err);
  EXPECT_EQ(err.key, key) << m;
  EXPECT_EQ(err.line, line) << m;
  EXPECT_NE(err.message.find(what), std::string::npos) << m;
  EXPECT_EQ(err.message.rfind("found ", 0), 0u) << "found X; allowed Y: " << m;
  EXPECT_NE(err.message.find("; allowed "), std::string::npos) << m;
}

TEST(Scenario, EmptyFileGivesDefaults) {
  ScenarioError err;
  const auto s = parse("", err);
  ASSERT_TRUE(s) << err.str();
  const Scenario d;
  EXPECT_EQ(s->duration, d.duration);
  EXPECT_EQ(s->seed, 1u);
  EXPECT_EQ(s->rates.control, 300);
  EXPECT_EQ(s->rates.sensor, 416);
  EXPECT_EQ(s->rates.joystick, 30);
  EXPECT_EQ(s->rates.interpolator, 150);
  EXPECT_EQ(s->rates.physics, 3000);
  EXPECT_EQ(s->controller.type, "integral");
  EXPECT_TRUE(s->controller.gains.empty());
  EXPECT_TRUE(s->hybrid.force_axes[2]);
  EXPECT_TRUE(s->hybrid.bidirectional);
  EXPECT_EQ(s->filters.velocity_window, d.filters.velocity_window);
  EXPECT_EQ(s->sensor.drop, 4);
  EXPECT_TRUE(s->input.empty());
  EXPECT_TRUE(s->events.empty());
  // The default arm is found through the asset folder.
  EXPECT_TRUE(fs::is_regular_file(s->arm.model_path)) << s->arm.model_path;
  EXPECT_EQ(fs::path(s->arm.model_path).filename(), "ddarm2.urdf");
  // Null maps keep defaults too.
  const auto s2 = parse("rates:\nsensor:\n", err);
  ASSERT_TRUE(s2) << err.str();
  EXPECT_EQ(s2->rates.control, 300);
}

constexpr const char* kFull = R"(duration: 6.5
seed: 42
rates: {control: 500, sensor: 416, joystick: 25, interpolator: 125, physics: 5000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.1, -0.3, 1.2, 0.0, 0.7, 0.2], sensor_frame: ft_sensor, tool_frame: tool_tip}
actuator: {torque_scale: 0.8, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0.5, viscous: [1, 1, 1, 0.1, 0.1, 0.1]}
sensor: {noise: 0.2, drop: 0, torque_noise_arm: 0.04, resolver_bits: 14}
surface: {type: wall, stiffness: 2.0e4, damping: 30, friction: 0.4, position: [1.0, 0.1, 0.5], size: [0.5, 0.6, 0.04]}
teleop: {max_speed: 0.1, max_turn: 0.4, max_force: 25, max_torque: 3}
filters: {velocity_window: [4, 4, 4, 2, 2, 2], force_cutoff: 12}
controller: {type: pi, gains: {Kfp: 0.4, Kfi: [5, 5, 6, 5, 5, 5], Kv: 10}}
hybrid: {force_axes: [z, rx], to_force: 3.0, from_force: 0.5, switching: unidirectional}
safety: {max_force: 120, max_speed: 1.5, torque_rate: 10000, overrun_limit: 5}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 1.5, axes: [0.2, -1, 1, 0, 0, -0.3]}
events:
  - {t: 2.0, controller: {type: impact, gains: {Kfp: -0.5, Kfi: 22.5}}}
  - {t: 2.5, gains: {Kfi: 30}}
  - {t: 3.0, bidirectional: true, zero_sensor: true}
)";

TEST(Scenario, EveryKeyParsed) {
  ScenarioError err;
  const auto s = parse(kFull, err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_EQ(s->duration, 6.5);
  EXPECT_EQ(s->seed, 42u);
  EXPECT_EQ(s->rates.control, 500);
  EXPECT_EQ(s->rates.joystick, 25);
  EXPECT_EQ(s->rates.interpolator, 125);
  EXPECT_EQ(s->rates.physics, 5000);
  EXPECT_EQ(s->arm.q0[5], 0.2);
  EXPECT_EQ(s->arm.model, "assets/arms/ddarm2.urdf");
  EXPECT_TRUE(fs::equivalent(s->arm.model_path, kAssets + "/arms/ddarm2.urdf"));
  EXPECT_EQ(s->actuator.torque_scale, 0.8);
  EXPECT_EQ(s->actuator.torque_limit[2], 150);
  EXPECT_EQ(s->actuator.coulomb, Vec6::Constant(0.5));
  EXPECT_EQ(s->actuator.viscous[3], 0.1);
  EXPECT_EQ(s->sensor.noise, 0.2);
  EXPECT_EQ(s->sensor.drop, 0);
  EXPECT_EQ(s->sensor.torque_noise_arm, 0.04);
  EXPECT_EQ(s->sensor.resolver_bits, 14);
  EXPECT_EQ(s->surface.kind, forcelab::physics::SurfaceSpec::Kind::kWall);
  EXPECT_EQ(s->surface.stiffness, 2.0e4);
  EXPECT_EQ(s->surface.damping, 30);
  EXPECT_EQ(s->surface.friction, 0.4);
  EXPECT_EQ(s->surface.position.x(), 1.0);
  EXPECT_EQ(s->surface.size.z(), 0.04);
  EXPECT_EQ(s->teleop.max_speed, 0.1);
  EXPECT_EQ(s->teleop.max_turn, 0.4);
  EXPECT_EQ(s->teleop.max_force, 25);
  EXPECT_EQ(s->teleop.max_torque, 3);
  EXPECT_EQ(s->filters.velocity_window[0], 4);
  EXPECT_EQ(s->filters.velocity_window[5], 2);
  EXPECT_EQ(s->filters.force_cutoff, 12);
  EXPECT_EQ(s->controller.type, "pi");
  ASSERT_EQ(s->controller.gains.size(), 3u);
  EXPECT_EQ(s->controller.gains.at("Kfp"), Vec6::Constant(0.4));
  EXPECT_EQ(s->controller.gains.at("Kfi")[2], 6);
  EXPECT_EQ(s->controller.gain_lines.at("Kv"), 10);
  EXPECT_EQ(s->controller.line, 10);
  EXPECT_TRUE(s->hybrid.force_axes[2]);
  EXPECT_TRUE(s->hybrid.force_axes[3]);
  EXPECT_FALSE(s->hybrid.force_axes[0]);
  EXPECT_EQ(s->hybrid.to_force, 3.0);
  EXPECT_EQ(s->hybrid.from_force, 0.5);
  EXPECT_FALSE(s->hybrid.bidirectional);
  EXPECT_EQ(s->safety.limits.max_force, 120);
  EXPECT_EQ(s->safety.overrun_limit, 5);
  ASSERT_EQ(s->input.size(), 2u);
  EXPECT_EQ(s->input[1].t, 1.5);
  EXPECT_EQ(s->input[1].axes[1], -1);
  ASSERT_EQ(s->events.size(), 3u);
  ASSERT_TRUE(s->events[0].controller);
  EXPECT_EQ(s->events[0].controller->type, "impact");
  EXPECT_EQ(s->events[0].controller->gains.at("Kfp"), Vec6::Constant(-0.5));
  EXPECT_EQ(s->events[0].line, 17);
  EXPECT_EQ(s->events[1].gains.at("Kfi"), Vec6::Constant(30));
  EXPECT_FALSE(s->events[1].controller);
  EXPECT_EQ(s->events[2].bidirectional, std::optional<bool>(true));
  EXPECT_TRUE(s->events[2].zero_sensor);
}

TEST(Scenario, MessageFormatFromTheBrief) {
  ScenarioError err;
  failure("duration: 4\ncontroller:\n  type: integral\n  gains: {Kfi: -3}\n", &err);
  EXPECT_EQ(err.str(), err.file +
                           ":4: key 'controller.gains.Kfi': found -3; allowed a number in "
                           "[0, 1000] 1/s");
}

TEST(Scenario, UnknownKeysAtEveryLevel) {
  expectError("duration: 4\nspeed: 3\n", "speed", 2, "unknown key");
  expectError("rates:\n  control: 300\n  contrl: 200\n", "rates.contrl", 3, "unknown key");
  expectError("controller: {type: integral, gain: {Kfi: 1}}\n", "controller.gain", 1,
              "unknown key");
  expectError("input:\n  - {t: 0, axes: [0,0,0,0,0,0], button: 1}\n", "input[0].button", 2,
              "unknown key");
  expectError("events:\n  - {t: 1, zero_sensor: true}\n  - {t: 2, gain: {Kfi: 1}}\n",
              "events[1].gain", 3, "unknown key");
  // A gain the running strategy does not have.
  expectError("controller: {type: integral, gains: {Kfd: 1}}\n", "controller.gains.Kfd", 1,
              "does not have");
  expectError("duration: 1\nduration: 2\n", "duration", 2, "second time");
}

TEST(Scenario, WrongTypes) {
  expectError("duration: [1, 2]\n", "duration", 1, "found a list of 2 items");
  expectError("duration: four\n", "duration", 1, "found four");
  expectError("seed: 1.5\n", "seed", 1, "an integer");
  expectError("rates: 300\n", "rates", 1, "a map");
  expectError("arm: {q0: [0, 0, 0]}\n", "arm.q0", 1, "a list of 3 items");
  expectError("hybrid: {switching: sideways}\n", "hybrid.switching", 1,
              "bidirectional or unidirectional");
  expectError("hybrid: {force_axes: z}\n", "hybrid.force_axes", 1, "a list of axis names");
  expectError("hybrid: {force_axes: [z, w]}\n", "hybrid.force_axes[1]", 1, "found w");
  expectError("hybrid: {force_axes: [z, z]}\n", "hybrid.force_axes[1]", 1, "second time");
  expectError("controller: {type: fuzzy}\n", "controller.type", 1, "found fuzzy");
  expectError("events:\n  - {t: 1, zero_sensor: maybe}\n", "events[0].zero_sensor", 2,
              "true or false");
  expectError("input: {t: 0}\n", "input", 1, "a list");
  expectError("surface: {type: floor}\n", "surface.type", 1, "table or wall");
}

TEST(Scenario, OutOfRange) {
  expectError("rates: {control: 0}\n", "rates.control", 1, "found 0");
  expectError("rates: {control: 300, physics: 200}\n", "rates.physics", 1, "rates.control");
  // physics need not be a multiple of control.
  ScenarioError err;
  EXPECT_TRUE(parse("rates: {control: 300, physics: 1000}\n", err)) << err.str();
  expectError("duration: 0\n", "duration", 1, "(0, 3600] s");
  expectError("duration: 3600.5\n", "duration", 1, "(0, 3600] s");
  expectError("sensor: {noise: -0.1}\n", "sensor.noise", 1, "found -0.1");
  expectError("sensor: {drop: -1}\n", "sensor.drop", 1, "found -1");
  expectError("surface: {stiffness: 50}\n", "surface.stiffness", 1, "[100, 1e+07] N/m");
  expectError("surface: {stiffness: 2e7}\n", "surface.stiffness", 1, "[100, 1e+07] N/m");
  expectError("actuator: {torque_scale: 0}\n", "actuator.torque_scale", 1, "(0, 2]");
  expectError("actuator: {torque_scale: 2.01}\n", "actuator.torque_scale", 1, "(0, 2]");
  expectError("actuator: {friction: [0, 0, -1, 0, 0, 0]}\n", "actuator.friction[2]", 1, "found -1");
  expectError("filters: {velocity_window: [5, 5, 0, 3, 3, 3]}\n", "filters.velocity_window[2]", 1,
              "[1, 2000]");
  expectError("filters: {velocity_window: [5, 5, 5, 3, 3, 2001]}\n", "filters.velocity_window[5]",
              1, "[1, 2000]");
  expectError("filters: {velocity_window_s: [0.01, 0.01, 0.01, 0.01, 0.01, 0]}\n",
              "filters.velocity_window_s[5]", 1, "(0, 0.1] s");
  expectError("hybrid:\n  to_force: 1.0\n  from_force: 1.0\n", "hybrid.to_force", 2,
              "to_force > from_force");
  expectError("hybrid: {from_force: -1, to_force: 2}\n", "hybrid.from_force", 1, "found -1");
  expectError("input:\n  - {t: 0, axes: [0, 0, 1.5, 0, 0, 0]}\n", "input[0].axes[2]", 2, "[-1, 1]");
  expectError(
      "input:\n  - {t: 1, axes: [0, 0, 0, 0, 0, 0]}\n  - {t: 0.5, axes: [0, 0, 0, 0, 0, 0]}\n",
      "input[1].t", 3, "sorted");
  expectError("duration: 4\nevents:\n  - {t: 5, zero_sensor: true}\n", "events[0].t", 3,
              "[0, 4] s");
  expectError("events:\n  - {t: 2, zero_sensor: true}\n  - {t: 1, zero_sensor: true}\n",
              "events[1].t", 3, "sorted");
  expectError("controller: {type: integral, gains: {Kfi: 2000}}\n", "controller.gains.Kfi", 1,
              "[0, 1000] 1/s");
  expectError("controller: {type: integral, gains: {Kfi: [1, 2, 3, 4, 5, 5000]}}\n",
              "controller.gains.Kfi[5]", 1, "found 5000");
  expectError("duration: 3600\nrates: {control: 5000, physics: 5000}\n", "duration", 1,
              "control cycles");
}

TEST(Scenario, EventGainsCheckedAgainstRunningStrategy) {
  // After the switch to cartesian_pd, Kfi is not a gain of the running strategy.
  expectError(
      "events:\n  - {t: 1, controller: {type: cartesian_pd}}\n  - {t: 2, gains: {Kfi: 3}}\n",
      "events[1].gains.Kfi", 3, "'cartesian_pd' does not have");
  expectError("events:\n  - {t: 1, controller: {gains: {Kfi: 3}}}\n", "events[0].controller", 2,
              "no 'type'");
  expectError("events:\n  - {t: 1}\n", "events[0]", 2, "no action");
  expectError("events:\n  - {zero_sensor: true}\n", "events[0]", 2, "no 't'");
}

TEST(Scenario, NanAndInfRejected) {
  expectError("sensor: {noise: .nan}\n", "sensor.noise", 1, "found .nan");
  expectError("duration: .inf\n", "duration", 1, "found .inf");
  expectError("surface: {damping: nan}\n", "surface.damping", 1, "found nan");
  expectError("controller: {gains: {Kfi: .nan}}\n", "controller.gains.Kfi", 1, "found");
  expectError("input:\n  - {t: 0, axes: [0, 0, -.inf, 0, 0, 0]}\n", "input[0].axes[2]", 2,
              "found -.inf");
  expectError("arm: {q0: [0, 0, 0, 0, 0, 1e999]}\n", "arm.q0[5]", 1, "found 1e999");
}

TEST(Scenario, ScalarFillsSix) {
  ScenarioError err;
  const auto s = parse(
      "actuator: {torque_limit: 50, friction: 0.25}\nfilters: {velocity_window: 7}\n"
      "controller: {type: integral, gains: {Kv: 12, Kfi: 3}}\n",
      err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_EQ(Vec6(s->actuator.torque_limit), Vec6::Constant(50));
  EXPECT_EQ(Vec6(s->actuator.coulomb), Vec6::Constant(0.25));
  for (int n : s->filters.velocity_window) EXPECT_EQ(n, 7);
  // Kfi has one unit on every axis: the scalar fills six.
  EXPECT_EQ(Vec6(s->controller.gains.at("Kfi")), Vec6::Constant(3));
  // Kv is N s/m on x, y, z but N m s/rad on rx, ry, rz: a scalar sets the linear axes only and
  // the rotational ones keep their defaults (10 N m s/rad on a wrist would be another gain).
  const auto* info = forcelab::control::findStrategy("integral");
  const Vec6 def = forcelab::control::defaultValue(
      info->params[static_cast<std::size_t>(forcelab::control::paramIndex(*info, "Kv"))], 6);
  const Vec6 kv = s->controller.gains.at("Kv");
  EXPECT_EQ(kv.head<3>(), Vec6::Constant(12).head<3>());
  EXPECT_EQ(kv.tail<3>(), def.tail<3>());
}

TEST(Scenario, MalformedYamlGivesParserLine) {
  ScenarioError err;
  failure("duration: 4\nrates: {control: 300\nseed: 2\n", &err);
  EXPECT_GT(err.line, 1) << err.str();
  EXPECT_NE(err.message.find("malformed YAML"), std::string::npos) << err.str();
  failure("- a\n- b\n", &err);
  EXPECT_NE(err.message.find("a map of scenario keys"), std::string::npos) << err.str();
}

TEST(Scenario, RelativePaths) {
  const Tmp tmp("paths");
  // Next to the scenario first.
  fs::copy_file(kAssets + "/arms/ddarm2.urdf", tmp.dir / "mine.urdf");
  std::ofstream(tmp.path("a.yaml")) << "arm: {model: mine.urdf}\n";
  ScenarioError err;
  auto s = parseScenario(tmp.path("a.yaml"), kAssets, err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_TRUE(fs::equivalent(s->arm.model_path, tmp.dir / "mine.urdf"));
  // Then the asset folder ("arms/...") and its parent ("assets/arms/...").
  std::ofstream(tmp.path("b.yaml")) << "arm: {model: arms/ddarm2.urdf}\n";
  s = parseScenario(tmp.path("b.yaml"), kAssets, err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_TRUE(fs::equivalent(s->arm.model_path, kAssets + "/arms/ddarm2.urdf"));
  std::ofstream(tmp.path("c.yaml")) << "arm: {model: assets/arms/ddarm2.urdf}\n";
  s = parseScenario(tmp.path("c.yaml"), kAssets, err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_TRUE(fs::equivalent(s->arm.model_path, kAssets + "/arms/ddarm2.urdf"));
  // The scenario folder wins over the asset folder.
  fs::create_directories(tmp.dir / "arms");
  fs::copy_file(kAssets + "/arms/ddarm2.urdf", tmp.dir / "arms" / "ddarm2.urdf");
  s = parseScenario(tmp.path("b.yaml"), kAssets, err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_TRUE(fs::equivalent(s->arm.model_path, tmp.dir / "arms" / "ddarm2.urdf"));
  // Found nowhere: names arm.model and its line.
  std::ofstream(tmp.path("d.yaml")) << "duration: 1\narm:\n  model: nowhere.urdf\n";
  EXPECT_FALSE(parseScenario(tmp.path("d.yaml"), kAssets, err));
  EXPECT_EQ(err.key, "arm.model");
  EXPECT_EQ(err.line, 3);
  EXPECT_NE(err.str().find(tmp.path("d.yaml") + ":3: key 'arm.model': found 'nowhere.urdf'"),
            std::string::npos)
      << err.str();
  EXPECT_EQ(resolvePath("nowhere.urdf", tmp.dir.string(), kAssets), "");
  EXPECT_EQ(resolvePath("", tmp.dir.string(), kAssets), "");
}

TEST(Scenario, MissingAndOversizedFiles) {
  ScenarioError err;
  EXPECT_FALSE(parseScenario("/nonexistent/s.yaml", kAssets, err));
  EXPECT_EQ(err.str(),
            "/nonexistent/s.yaml: found no file there (No such file or directory); allowed a "
            "path to an existing scenario file");
  const Tmp tmp("big");
  {
    // One byte over the limit (sparse: refused from its size, before it is read).
    std::ofstream big(tmp.path("big.yaml"));
    big << "duration: 4\n";
  }
  fs::resize_file(tmp.path("big.yaml"), forcelab::app::kMaxScenarioBytes + 1);
  EXPECT_FALSE(parseScenario(tmp.path("big.yaml"), kAssets, err));
  EXPECT_NE(err.message.find("at most 67108864 bytes"), std::string::npos) << err.str();
  // Deep nesting is refused before yaml-cpp recurses.
  EXPECT_NE(failure(std::string(5000, '[')).find("nested"), std::string::npos);
}

TEST(Scenario, ShippedScenariosParse) {
  // Every scenario the project ships must be valid (none yet is not a failure of this test).
  const fs::path dir = fs::path(kAssets) / "scenarios";
  if (!fs::exists(dir)) GTEST_SKIP() << "no assets/scenarios";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ScenarioError err;
    EXPECT_TRUE(parseScenario(e.path().string(), kAssets, err)) << err.str();
    ++n;
  }
  RecordProperty("scenarios", n);
}

TEST(Scenario, SecondYamlDocumentIsAnError) {
  ScenarioError err;
  failure("duration: 2\n---\nduration: 3\n", &err);
  EXPECT_EQ(err.line, 3) << err.str();
  EXPECT_NE(err.message.find("found 2 YAML documents (separated by '---'); allowed one"),
            std::string::npos)
      << err.str();
  // A document end marker alone is still one document.
  EXPECT_TRUE(parse("duration: 2\n...\n", err)) << err.str();
}

// The issue's hang: 1e-4 Hz made one cycle simulate 1e4 s of physics (3e7 steps) and ignore
// SIGTERM. Every rate has a physical lower limit (app/config/scenario_keys.hpp says why), and one
// cycle runs at most kMaxPhysicsStepsPerCycle simulator steps.
TEST(Scenario, RatesHavePhysicalLowerLimits) {
  expectError("rates: {control: 1e-4, joystick: 1e-4, interpolator: 1e-4}\n", "rates.control", 1,
              "found 1e-4; allowed a number in [10, 20000] Hz");
  expectError("rates: {sensor: 9.5}\n", "rates.sensor", 1, "[10, 20000] Hz");
  expectError("rates: {joystick: 0.5}\n", "rates.joystick", 1, "[1, 20000] Hz");
  expectError("rates: {interpolator: 0.99}\n", "rates.interpolator", 1, "[1, 20000] Hz");
  expectError("rates: {control: 100, interpolator: 100, physics: 150}\n", "rates.physics", 1,
              "[200, 200000] Hz");
  expectError("rates: {control: 10, joystick: 10, interpolator: 10, physics: 10010}\n",
              "rates.physics", 1, "1001 simulator steps a control cycle");
  ScenarioError err;
  EXPECT_TRUE(
      parse("rates: {control: 10, joystick: 1, interpolator: 1, sensor: 10, physics: "
            "10000}\n",
            err))
      << err.str();
  EXPECT_EQ(forcelab::app::kMaxPhysicsStepsPerCycle, 1000);
}

TEST(Scenario, FifoAndDeviceRefusedWithoutBlocking) {
  const Tmp tmp("fifo");
  const std::string fifo = tmp.path("s.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ScenarioError err;
  EXPECT_FALSE(parseScenario(fifo, kAssets, err));  // would block forever if it opened the FIFO
  EXPECT_EQ(err.str(), fifo + ": found a FIFO; allowed a regular scenario file");
  EXPECT_FALSE(parseScenario("/dev/zero", kAssets, err));
  EXPECT_EQ(err.str(), "/dev/zero: found a character device; allowed a regular scenario file");
  EXPECT_FALSE(parseScenario("", kAssets, err));
  EXPECT_NE(err.message.find("found an empty file name"), std::string::npos) << err.str();
  // A FIFO where the URDF should be: refused by the same reader.
  const std::string arm_fifo = tmp.path("arm.urdf");
  ASSERT_EQ(::mkfifo(arm_fifo.c_str(), 0600), 0);
  std::ofstream(tmp.path("a.yaml")) << "arm: {model: arm.urdf}\n";
  EXPECT_FALSE(parseScenario(tmp.path("a.yaml"), kAssets, err));
  // The scenario's file, line and key first (it chose the URDF), then the loader's message.
  EXPECT_EQ(err.str(), tmp.path("a.yaml") + ":1: key 'arm.model': " + arm_fifo +
                           ": found a FIFO; allowed a regular URDF file");
}

/// A scenario text that sets `key` (a dotted entry of the key table) to the number `v`, and the
/// key the parser's message must name.
std::pair<std::string, std::string> settingOf(const std::string& key, const std::string& v) {
  const std::string six = "[" + v + ", 0, 0, 0, 0, 0]";
  if (key == "input[i].t")
    return {"input:\n  - {t: " + v + ", axes: [0, 0, 0, 0, 0, 0]}\n", "input[0].t"};
  if (key == "input[i].axes")
    return {"input:\n  - {t: 0, axes: " + six + "}\n", "input[0].axes[0]"};
  if (key == "events[i].t")
    return {"events:\n  - {t: " + v + ", zero_sensor: true}\n", "events[0].t"};
  if (key == "events[i].thresholds")
    return {"events:\n  - {t: 0, thresholds: [" + v + ", 0]}\n", "events[0].thresholds[0]"};
  if (key == "arm.q0") return {"arm: {q0: " + six + "}\n", "arm.q0[0]"};
  if (key.rfind("expect[i].", 0) == 0) {
    // One entry of the kind that takes the field (app/config/expectations.hpp), valid but for it.
    const std::string f = key.substr(10);
    const std::string entry =
        f == "joint"  ? "{signal: Tau, joint: " + v + ", stat: max, max: 1}"
        : f == "tol"  ? "{metric: peak_force, near: 1, tol: " + v + "}"
        : f == "last" ? "{signal: TrueForc, axis: z, stat: mean, last: " + v + ", min: 0}"
        : f == "index"
            ? "{signal: TrueForc, axis: z, stat: mean, after: contact, index: " + v + ", min: 0}"
        : f == "equal" ? "{count: contacts, equal: " + v + "}"
                       : "{count: contacts, " + f + ": " + v + "}";
    return {"expect:\n  - " + entry + "\n", "expect[0]." + f};
  }
  if (key == "surface.position" || key == "surface.size") {
    const auto dot = key.find('.');
    return {"surface: {" + key.substr(dot + 1) + ": [" + v + ", 0.5, 0.5]}\n", key + "[0]"};
  }
  const auto dot = key.find('.');
  if (dot == std::string::npos) return {key + ": " + v + "\n", key};
  return {key.substr(0, dot) + ": {" + key.substr(dot + 1) + ": " + v + "}\n", key};
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The key table is the parser's ranges: for every number key, the value just outside each finite
// bound of the table's interval is refused naming that key, and the bound itself is refused when
// the table says the interval is open there. (A parser with its own literal ranges would let one of
// these through or name another range.)
TEST(Scenario, KeyTableIsWhatTheParserEnforces) {
  int checked = 0;
  for (const auto& k : forcelab::app::scenarioKeys()) {
    if (!k.numeric) continue;
    const auto& r = k.range;
    const std::string key(k.key);
    std::vector<std::string> outside;
    // Just outside: one for integers (in integer arithmetic: 2^53 + 1 is no double), a relative
    // 1e-9 (far above rounding, far below any step a user would write) for real numbers.
    auto beyond = [&](double b, bool open, int dir) {
      if (k.integer) return std::to_string(std::llround(b) + (open ? 0 : dir));
      return number(open ? b : b + dir * std::max(1e-9 * std::fabs(b), 1e-12));
    };
    // An expectation's bounds (min, max, near) take any finite number: nothing lies outside.
    if (key.rfind("expect[i].", 0) == 0 && !std::isfinite(r.lo) && !std::isfinite(r.hi)) continue;
    if (std::isfinite(r.lo)) outside.push_back(beyond(r.lo, r.lo_open, -1));
    if (std::isfinite(r.hi)) outside.push_back(beyond(r.hi, r.hi_open, +1));
    ASSERT_FALSE(outside.empty()) << key << ": a number key without a bound";
    for (const std::string& v : outside) {
      const auto [yaml, name] = settingOf(key, v);
      ScenarioError err;
      EXPECT_FALSE(parse(yaml, err)) << key << " accepted " << yaml;
      EXPECT_EQ(err.key, name) << yaml << " -> " << err.str();
      EXPECT_NE(err.message.find(r.str(k.integer)), std::string::npos)
          << yaml << " -> " << err.str() << " (table: " << r.str(k.integer) << ")";
      ++checked;
    }
  }
  EXPECT_GE(checked, 70);
}

// README's YAML block says it shows every key with its default: parsed, it gives the defaults.
TEST(Scenario, ReadmeExampleParsesToTheDefaults) {
  std::ifstream f(std::string(FORCELAB_TEST_SOURCE) + "/README.md");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string readme = ss.str();
  const auto sec = readme.find("## Scenario files");
  ASSERT_NE(sec, std::string::npos);
  const auto a = readme.find("```yaml\n", sec);
  ASSERT_NE(a, std::string::npos);
  const auto b = readme.find("```", a + 8);
  const std::string block = readme.substr(a + 8, b - a - 8);
  ScenarioError err;
  const auto s = parse(block, err);
  ASSERT_TRUE(s) << err.str() << "\n" << block;
  const auto d = parse("", err);
  ASSERT_TRUE(d);
  EXPECT_EQ(s->duration, d->duration);
  EXPECT_EQ(s->seed, d->seed);
  EXPECT_EQ(s->rates.control, d->rates.control);
  EXPECT_EQ(s->rates.sensor, d->rates.sensor);
  EXPECT_EQ(s->rates.joystick, d->rates.joystick);
  EXPECT_EQ(s->rates.interpolator, d->rates.interpolator);
  EXPECT_EQ(s->rates.physics, d->rates.physics);
  EXPECT_EQ(Vec6(s->arm.q0), Vec6(d->arm.q0));
  EXPECT_EQ(s->actuator.torque_scale, d->actuator.torque_scale);
  EXPECT_EQ(s->sensor.noise, d->sensor.noise);
  EXPECT_EQ(s->sensor.drop, d->sensor.drop);
  EXPECT_EQ(s->sensor.torque_noise_arm, d->sensor.torque_noise_arm);
  EXPECT_EQ(s->sensor.resolver_bits, d->sensor.resolver_bits);
  EXPECT_EQ(s->surface.kind, d->surface.kind);
  EXPECT_EQ(s->surface.stiffness, d->surface.stiffness);
  EXPECT_EQ(s->surface.damping, d->surface.damping);
  EXPECT_EQ(s->surface.friction, d->surface.friction);
  EXPECT_EQ(s->surface.position, d->surface.position);
  EXPECT_EQ(s->surface.size, d->surface.size);
  EXPECT_EQ(s->teleop.max_speed, d->teleop.max_speed);
  EXPECT_EQ(s->teleop.max_turn, d->teleop.max_turn);
  EXPECT_EQ(s->teleop.max_force, d->teleop.max_force);
  EXPECT_EQ(s->teleop.max_torque, d->teleop.max_torque);
  for (int j = 0; j < 6; ++j)
    EXPECT_EQ(s->filters.velocity_window[static_cast<std::size_t>(j)],
              d->filters.velocity_window[static_cast<std::size_t>(j)]);
  EXPECT_EQ(s->filters.force_cutoff, d->filters.force_cutoff);
  EXPECT_EQ(s->controller.type, d->controller.type);
  EXPECT_EQ(s->hybrid.force_axes, d->hybrid.force_axes);
  EXPECT_EQ(s->hybrid.to_force, d->hybrid.to_force);
  EXPECT_EQ(s->hybrid.from_force, d->hybrid.from_force);
  EXPECT_EQ(s->hybrid.bidirectional, d->hybrid.bidirectional);
  EXPECT_EQ(s->safety.limits.max_force, d->safety.limits.max_force);
  EXPECT_EQ(s->safety.limits.max_speed, d->safety.limits.max_speed);
  EXPECT_EQ(s->safety.limits.torque_rate, d->safety.limits.torque_rate);
  EXPECT_EQ(s->safety.overrun_limit, d->safety.overrun_limit);
  EXPECT_EQ(s->log.memory_mb, d->log.memory_mb);
}

}  // namespace

namespace {

// The joint count comes from the URDF: q0 and every per-joint list must have that many numbers,
// and the message says how many (7 for the Panda), naming the key and its line.
TEST(Scenario, JointCountComesFromTheUrdf) {
  const std::string panda = "arm: {model: assets/arms/panda.urdf, q0: [0, -0.5, 0, -2.4, 0, 1.9]}";
  expectError(panda, "arm.q0", 1, "allowed a list of 7 numbers (one per joint of the arm)");
  EXPECT_NE(failure(panda).find("found a list of 6"), std::string::npos) << failure(panda);
  ScenarioError err;
  const auto s = parse(
      "arm: {model: assets/arms/panda.urdf, q0: [0, -0.5, 0, -2.4, 0, 1.9, 0.8]}\n"
      "actuator: {torque_limit: [87, 87, 87, 87, 12, 12, 12]}\n"
      "filters: {velocity_window: [5, 5, 5, 5, 3, 3, 3]}\n"
      "controller: {type: joint_pid, gains: {Ktheta: [1, 2, 3, 4, 5, 6, 7]}}\n",
      err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_EQ(s->arm.joints(), 7);
  EXPECT_EQ(s->arm.q0.size(), 7);
  EXPECT_EQ(s->actuator.torque_limit.size(), 7);
  expectError("arm: {model: assets/arms/panda.urdf}\nactuator: {torque_limit: [87, 87, 87]}",
              "actuator.torque_limit", 2, "a list of 7 numbers");
  expectError(
      "arm: {model: assets/arms/panda.urdf}\ncontroller: {type: joint_pid, gains: {Ktheta: "
      "[1, 2, 3, 4, 5, 6]}}",
      "controller.gains.Ktheta", 2, "a list of 7 of them (one per joint)");
  // Without q0 a seven-joint arm gets a pose of its own joint count, solved for its tool
  // (tests/app/test_arms.cpp's StartPose checks where it puts the tool), and a note saying so.
  const auto z = parse("arm: {model: assets/arms/panda.urdf}\n", err);
  ASSERT_TRUE(z) << err.str();
  EXPECT_EQ(z->arm.q0.size(), 7);
  EXPECT_NE(z->arm.q0, forcelab::control::VecJ::Zero(7));
  EXPECT_NE(z->arm.q0_notice.find("no arm.q0: the start pose"), std::string::npos);
}

// arm.tip_radius sizes the contact tip the loader adds (a URDF without one); (0, 0.1] m.
TEST(Scenario, TipRadiusKey) {
  ScenarioError err;
  const auto s = parse("arm: {tip_radius: 0.02}\n", err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_DOUBLE_EQ(s->arm.request.tip_radius, 0.02);
  expectError("arm: {tip_radius: 0}", "arm.tip_radius", 1, "allowed");
  expectError("arm: {tip_radius: 0.5}", "arm.tip_radius", 1, "allowed");
}

// The null-space posture gains exist on arms of seven joints: on the six-joint DD Arm II they are
// refused with a message that says why, and accepted on the Panda.
TEST(Scenario, PostureGainsOnlyOnArmsWithANullSpace) {
  expectError("controller: {type: integral, gains: {Kn: 10}}", "controller.gains.Kn", 1,
              "on a 6-joint arm, which has no null space");
  ScenarioError err;
  const auto s = parse(
      "arm: {model: assets/arms/panda.urdf}\ncontroller: {type: integral, gains: {Kn: 10, Dn: "
      "[1, 1, 1, 1, 0.1, 0.1, 0.1]}}\n",
      err);
  ASSERT_TRUE(s) << err.str();
  EXPECT_EQ(s->controller.gains.at("Dn").size(), 7);
}

}  // namespace
