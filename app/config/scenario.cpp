// The scenario parser: YAML (yaml-cpp) -> Scenario, every key checked, one message per problem.
#include "app/config/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <string_view>

#include "app/config/scenario_keys.hpp"
#include "app/config/urdf_loader.hpp"
#include "app/config/validate.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::app {

control::VecJ ddArmQ0() {
  control::VecJ q(6);
  q << 0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0;
  return q;
}

std::string resolvePath(const std::string& rel, const std::string& scenario_dir,
                        const std::string& asset_dir) {
  namespace fs = std::filesystem;
  if (rel.empty()) return {};
  try {
    std::error_code ec;
    auto ok = [&](const fs::path& p) { return fs::exists(p, ec) && !ec; };
    auto norm = [&](const fs::path& p) {
      fs::path a = fs::absolute(p, ec);
      if (ec) a = p;
      return a.lexically_normal().string();
    };
    const fs::path r(rel);
    if (r.is_absolute()) return ok(r) ? norm(r) : std::string();
    std::vector<fs::path> bases;
    if (!scenario_dir.empty()) bases.emplace_back(scenario_dir);
    if (!asset_dir.empty()) {
      fs::path a = fs::path(asset_dir).lexically_normal();
      if (!a.has_filename()) a = a.parent_path();  // "assets/" -> "assets"
      bases.push_back(a);
      bases.push_back(a.parent_path());  // so "assets/arms/x.urdf" works too
    }
    for (const auto& b : bases) {
      const fs::path p = b / r;
      if (ok(p)) return norm(p);
    }
  } catch (const std::exception&) {
  }
  return {};
}

namespace {

using namespace cfg;
using control::Vec3;
using control::Vec6;

constexpr double kMaxCycles = 1e7;  // duration x control rate: bounds the preallocated log

std::string strategyNames() {
  std::string s;
  for (const auto& info : control::strategies())
    s += (s.empty() ? "" : ", ") + std::string(info.type);
  return s;
}

const control::StrategyInfo& strategyOf(const Val& v, std::string& type) {
  type = text(v, "one of " + strategyNames());
  const auto* info = control::findStrategy(type);
  if (!info) v.fail(found(v.node), "one of " + strategyNames());
  return *info;
}

/// Gains map of strategy `info` on an arm of `joints` joints.
void gains(const Val& m, const control::StrategyInfo& info, int joints,
           std::map<std::string, control::GainValue>& out, std::map<std::string, int>* lines) {
  std::string list;
  for (const auto& p : info.params)
    if (p.appliesTo(joints)) list += (list.empty() ? "" : ", ") + std::string(p.name);
  if (m.node.IsNull()) return;
  if (!m.node.IsMap())
    m.fail(found(m.node), "a map of gains of '" + std::string(info.type) + "': " + list);
  std::set<std::string> seen;
  for (auto it = m.node.begin(); it != m.node.end(); ++it) {
    const YAML::Node k = it->first;
    const int kl = lineOf(k, m.line());
    if (!k.IsScalar())
      throw Fail{m.key, kl, "found a key that is " + found(k) + "; allowed one of " + list};
    const std::string name = k.Scalar();
    const Val v{it->second, m.key + "." + shorten(name), kl};
    const int idx = control::paramIndex(info, name);
    if (idx < 0)
      throw Fail{v.key, kl,
                 "found a gain that '" + std::string(info.type) +
                     "' does not have; allowed one of " +
                     (list.empty() ? std::string("none") : list)};
    if (!seen.insert(name).second)
      throw Fail{v.key, kl, "found the gain a second time; allowed once"};
    const auto& spec = info.params[static_cast<std::size_t>(idx)];
    if (!spec.appliesTo(joints))
      throw Fail{v.key, kl,
                 "found a gain of arms of " + std::to_string(spec.min_joints) +
                     " joints or more (the null-space posture task) on a " +
                     std::to_string(joints) + "-joint arm, which has no null space; allowed " +
                     "one of " + (list.empty() ? std::string("none") : list)};
    const int n = spec.size(joints);
    std::string msg;
    const std::string unit_suffix = spec.unit.empty() ? "" : " " + std::string(spec.unit);
    char range[96];
    std::snprintf(range, sizeof range, "a number in [%g, %g]%s", spec.min, spec.max,
                  unit_suffix.c_str());
    auto one = [&](const Val& e) {
      double x = 0;
      if (!e.node.IsScalar() || !parseDouble(e.node.Scalar(), x)) e.fail(found(e.node), range);
      control::GainValue single(1);
      single[0] = x;
      control::ParamSpec scalar_spec = spec;
      scalar_spec.shape = control::GainShape::kScalar;
      if (!control::validateParam(scalar_spec, single, joints, msg)) e.fail(msg);
      return x;
    };
    control::GainValue value(n);
    const bool list_ok = spec.shape != control::GainShape::kScalar;
    if (list_ok && v.node.IsSequence() && v.node.size() == static_cast<std::size_t>(n)) {
      for (int i = 0; i < n; ++i) value[i] = one(v.at(static_cast<std::size_t>(i)));
    } else if (v.node.IsScalar() && spec.shape != control::GainShape::kVector) {
      // One number: control::scalarFill's rule ("Kv: 10" sets x, y, z to 10 N s/m and leaves
      // the rotational axes at their defaults).
      value = control::scalarFill(spec, control::defaultValue(spec, joints), one(v));
    } else {
      std::string allowed = spec.shape == control::GainShape::kVector
                                ? "a list of " + std::to_string(n) + " numbers, each " + range
                                : std::string(range);
      if (spec.shape == control::GainShape::kTask)
        allowed += " or a list of 6 of them (x y z rx ry rz)";
      else if (spec.shape == control::GainShape::kJoint)
        allowed += " or a list of " + std::to_string(n) + " of them (one per joint)";
      v.fail(found(v.node), allowed);
    }
    if (!control::validateParam(spec, value, joints, msg)) v.fail(msg);
    out[name] = value;
    if (lines) (*lines)[name] = v.line();
  }
}

void controller(const Val& m, ControllerConfig& c, bool require_type, int joints) {
  if (!m.node.IsMap()) m.fail(found(m.node), "a map with keys type, gains");
  c.line = m.line();
  // The type first: gains are checked against it, whatever the order in the file.
  const std::string prefix = m.key + ".";
  bool have_type = false;
  for (auto it = m.node.begin(); it != m.node.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == "type") {
      strategyOf(Val{it->second, prefix + "type", lineOf(it->first, m.line())}, c.type);
      have_type = true;
      break;
    }
  }
  if (!have_type && require_type)
    m.fail("no 'type'", "a map with a 'type' (one of " + strategyNames() + ") and 'gains'");
  const auto* info = control::findStrategy(c.type);
  if (!info) m.fail("type '" + c.type + "'", "one of " + strategyNames());
  forEach(m, {"type", "gains"}, [&](const std::string& k, const Val& v) {
    if (k == "gains") gains(v, *info, joints, c.gains, &c.gain_lines);
  });
}

constexpr std::string_view kAxisNames[6] = {"x", "y", "z", "rx", "ry", "rz"};

struct Parser {
  Scenario& s;
  std::string asset_dir;
  int velocity_window_line = 0, velocity_window_s_line = 0;

  void top(const Val& root) {
    if (!root.node.IsNull() && !root.node.IsMap())
      root.fail(found(root.node), "a map of scenario keys");
    // The arm first: the joint count sizes q0, the per-joint lists and the joint gains.
    arm(findKey(root, "arm"));
    if (root.node.IsNull()) return;  // an empty file: every default
    // Duration is needed by the events' check; read it first.
    std::optional<Val> events_val, input_val, expect_val;
    forEach(root,
            {"duration", "seed", "rates", "arm", "actuator", "sensor", "surface", "teleop",
             "filters", "controller", "hybrid", "safety", "log", "input", "events", "expect"},
            [&](const std::string& k, const Val& v) {
              if (k == "duration") {
                s.duration = number(v, keys::range("duration"));
              } else if (k == "seed") {
                s.seed = static_cast<std::uint64_t>(integer(v, keys::range("seed")));
              } else if (k == "rates") {
                rates(v);
              } else if (k == "actuator") {
                actuator(v);
              } else if (k == "sensor") {
                sensor(v);
              } else if (k == "surface") {
                surface(v);
              } else if (k == "teleop") {
                teleop(v);
              } else if (k == "filters") {
                filters(v);
              } else if (k == "controller") {
                s.controller.gains.clear();
                s.controller.gain_lines.clear();
                controller(v, s.controller, false, s.arm.joints());
              } else if (k == "hybrid") {
                hybrid(v);
              } else if (k == "safety") {
                safety(v);
              } else if (k == "log") {
                forEach(v, {"memory_mb"}, [&](const std::string&, const Val& e) {
                  s.log.memory_mb = number(e, keys::range("log.memory_mb"));
                });
              } else if (k == "input") {
                input_val = v;
              } else if (k == "events") {
                events_val = v;
              } else if (k == "expect") {
                expect_val = v;
              }
            });
    if (input_val) input(*input_val);
    if (events_val) events(*events_val);
    // Cross-key checks, after every key is read.
    rateScaled();
    if (s.duration * s.rates.control > kMaxCycles) {
      int line = 0;
      for (auto it = root.node.begin(); it != root.node.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == "duration")
          line = lineOf(it->second, lineOf(it->first, 0));
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "found %g s at %g Hz control (%g cycles); allowed at most %g control cycles",
                    s.duration, s.rates.control, s.duration * s.rates.control, kMaxCycles);
      throw Fail{"duration", line, buf};
    }
    // Last: the checks refer to the duration, the rates, the force axes, the joints and events.
    if (expect_val) s.expect = parseExpectations(*expect_val, s);
  }

  /// The settings given as times, in cycles of rates.control (A faster loop is never worse: a
  /// window or a watchdog keeps its meaning in seconds). A file that gives the cycles keeps them.
  void rateScaled() {
    if (velocity_window_line != 0 && velocity_window_s_line != 0) {
      throw Fail{"filters.velocity_window_s", velocity_window_s_line,
                 "found both velocity_window (cycles, line " +
                     std::to_string(velocity_window_line) +
                     ") and velocity_window_s (seconds); allowed one of them"};
    }
    if (!s.filters.velocity_window_given) {
      for (std::size_t j = 0; j < s.filters.velocity_window.size(); ++j)
        s.filters.velocity_window[j] = cyclesOf(s.filters.velocity_window_s[j]);
    }
    if (!s.safety.overrun_limit_given) s.safety.overrun_limit = cyclesOf(kOverrunLimitS);
  }
  /// A time in whole control cycles, at least one.
  [[nodiscard]] int cyclesOf(double seconds) const {
    return static_cast<int>(std::max(1L, std::lround(seconds * s.rates.control)));
  }

  void rates(const Val& m) {
    int control_line = m.line(), physics_line = m.line(), interp_line = m.line(),
        joy_line = m.line();
    forEach(m, {"control", "sensor", "joystick", "interpolator", "physics"},
            [&](const std::string& k, const Val& v) {
              if (k == "control") {
                s.rates.control = number(v, keys::range("rates.control"));
                control_line = v.line();
              } else if (k == "sensor") {
                s.rates.sensor = number(v, keys::range("rates.sensor"));
              } else if (k == "joystick") {
                s.rates.joystick = number(v, keys::range("rates.joystick"));
                joy_line = v.line();
              } else if (k == "interpolator") {
                s.rates.interpolator = number(v, keys::range("rates.interpolator"));
                interp_line = v.line();
              } else if (k == "physics") {
                s.rates.physics = number(v, keys::range("rates.physics"));
                physics_line = v.line();
              }
            });
    char buf[160];
    if (s.rates.physics < s.rates.control) {
      std::snprintf(buf, sizeof buf,
                    "found %g Hz below rates.control %g Hz; allowed >= rates.control",
                    s.rates.physics, s.rates.control);
      throw Fail{"rates.physics", physics_line, buf};
    }
    if (s.rates.physics > kMaxPhysicsStepsPerCycle * s.rates.control) {
      std::snprintf(buf, sizeof buf,
                    "found %g Hz, %g simulator steps a control cycle at rates.control %g Hz; "
                    "allowed at most %d steps a cycle",
                    s.rates.physics, s.rates.physics / s.rates.control, s.rates.control,
                    kMaxPhysicsStepsPerCycle);
      throw Fail{"rates.physics", physics_line, buf};
    }
    if (s.rates.interpolator > s.rates.control) {
      std::snprintf(buf, sizeof buf,
                    "found %g Hz above rates.control %g Hz; allowed <= rates.control (it runs on "
                    "the control clock)",
                    s.rates.interpolator, s.rates.control);
      throw Fail{"rates.interpolator", interp_line, buf};
    }
    if (s.rates.joystick > s.rates.control) {
      std::snprintf(buf, sizeof buf,
                    "found %g Hz above rates.control %g Hz; allowed <= rates.control",
                    s.rates.joystick, s.rates.control);
      throw Fail{"rates.joystick", joy_line, buf};
    }
    (void)control_line;
  }

  /// The value of a top-level key (a null Val, keeping every default, when absent).
  static Val findKey(const Val& root, const char* key) {
    if (root.node.IsMap()) {
      for (auto it = root.node.begin(); it != root.node.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == key)
          return Val{it->second, key, lineOf(it->first, root.line())};
    }
    return Val{YAML::Node(YAML::NodeType::Null), key, root.line()};
  }

  void arm(const Val& m) {
    std::optional<Val> model, q0;
    int line = m.line();
    forEach(m, {"model", "q0", "sensor_frame", "tool_frame", "tip_radius"},
            [&](const std::string& k, const Val& v) {
              if (k == "model") {
                s.arm.model = text(v, "a path to a URDF file");
                model = v;
              } else if (k == "q0") {
                q0 = v;
              } else if (k == "sensor_frame") {
                s.arm.sensor_frame = text(v, "a link name");
              } else if (k == "tool_frame") {
                s.arm.tool_frame = text(v, "a link name");
              } else if (k == "tip_radius") {
                s.arm.tip_radius = number(v, keys::range("arm.tip_radius"));
              }
            });
    s.arm.model_path = resolvePath(s.arm.model, s.dir, asset_dir);
    if (s.arm.model_path.empty()) {
      const std::string what = "'" + s.arm.model + "'" + (model ? "" : " (the default)") +
                               ", which is not a file next to the scenario (" + s.dir +
                               ") nor in the asset folder (" + asset_dir + ")";
      if (model) model->fail(what, "a path to an existing URDF file");
      throw Fail{"arm.model", line, "found " + what + "; allowed a path to an existing URDF file"};
    }
    std::string err;
    s.arm.desc = loadArmCached(
        s.arm.model_path, ArmRequest{s.arm.sensor_frame, s.arm.tool_frame, s.arm.tip_radius}, err);
    // The loader's message names the URDF (and what in it); the scenario's file, line and key
    // come first, since the scenario chose that file and its frames.
    if (!s.arm.desc) throw Fail{"arm.model", model ? model->line() : line, err};
    const int n = s.arm.joints();
    if (q0) {
      s.arm.q0 = vecN(*q0, n, keys::range("arm.q0"), false, true);
    } else {
      s.arm.q0 = n == 6 ? ddArmQ0() : control::VecJ::Zero(n);
    }
  }

  void actuator(const Val& m) {
    const int n = s.arm.joints();
    forEach(m, {"torque_scale", "torque_limit", "friction", "viscous"},
            [&](const std::string& k, const Val& v) {
              if (k == "torque_scale") {
                s.actuator.torque_scale = number(v, keys::range("actuator.torque_scale"));
              } else if (k == "torque_limit") {
                s.actuator.torque_limit =
                    vecN(v, n, keys::range("actuator.torque_limit"), true, true);
              } else if (k == "friction") {
                s.actuator.friction = vecN(v, n, keys::range("actuator.friction"), true, true);
              } else if (k == "viscous") {
                s.actuator.viscous = vecN(v, n, keys::range("actuator.viscous"), true, true);
              }
            });
  }

  void sensor(const Val& m) {
    forEach(m, {"noise", "drop", "torque_noise_arm", "resolver_bits"},
            [&](const std::string& k, const Val& v) {
              if (k == "noise") {
                s.sensor.noise = number(v, keys::range("sensor.noise"));
              } else if (k == "drop") {
                s.sensor.drop = static_cast<int>(integer(v, keys::range("sensor.drop")));
                if (s.sensor.drop == 1)
                  v.fail("1, which ignores every set (the controller would never see a force)",
                         "0 (keep every set) or an integer in [2, 1e+06] (ignore one set of that "
                         "many)");
              } else if (k == "torque_noise_arm") {
                s.sensor.torque_noise_arm = number(v, keys::range("sensor.torque_noise_arm"));
              } else if (k == "resolver_bits") {
                s.sensor.resolver_bits =
                    static_cast<int>(integer(v, keys::range("sensor.resolver_bits")));
              }
            });
  }

  void surface(const Val& m) {
    forEach(m, {"type", "stiffness", "damping", "friction", "position", "size"},
            [&](const std::string& k, const Val& v) {
              if (k == "type") {
                s.surface.type = text(v, "table or wall");
                if (s.surface.type != "table" && s.surface.type != "wall")
                  v.fail(found(v.node), "table or wall");
              } else if (k == "stiffness") {
                s.surface.stiffness = number(v, keys::range("surface.stiffness"));
              } else if (k == "damping") {
                s.surface.damping = number(v, keys::range("surface.damping"));
              } else if (k == "friction") {
                s.surface.friction = number(v, keys::range("surface.friction"));
              } else if (k == "position") {
                s.surface.position = vec<3>(v, keys::range("surface.position"), false);
              } else if (k == "size") {
                s.surface.size = vec<3>(v, keys::range("surface.size"), false);
              }
            });
  }

  void teleop(const Val& m) {
    forEach(m, {"max_speed", "max_turn", "max_force", "max_torque"},
            [&](const std::string& k, const Val& v) {
              if (k == "max_speed") {
                s.teleop.max_speed = number(v, keys::range("teleop.max_speed"));
              } else if (k == "max_turn") {
                s.teleop.max_turn = number(v, keys::range("teleop.max_turn"));
              } else if (k == "max_force") {
                s.teleop.max_force = number(v, keys::range("teleop.max_force"));
              } else if (k == "max_torque") {
                s.teleop.max_torque = number(v, keys::range("teleop.max_torque"));
              }
            });
  }

  void filters(const Val& m) {
    forEach(
        m, {"velocity_window", "velocity_window_s", "force_cutoff"},
        [&](const std::string& k, const Val& v) {
          const auto n = static_cast<std::size_t>(s.arm.joints());
          if (k == "velocity_window") {
            constexpr Range r = keys::range("filters.velocity_window");
            const std::string allowed = "an integer or a list of " + std::to_string(n) +
                                        " integers (one per joint of the arm), each " + r.str(true);
            if (v.node.IsScalar()) {
              s.filters.velocity_window.fill(static_cast<int>(integer(v, r)));
            } else {
              if (!v.node.IsSequence() || v.node.size() != n) v.fail(found(v.node), allowed);
              for (std::size_t i = 0; i < n; ++i)
                s.filters.velocity_window[i] = static_cast<int>(integer(v.at(i), r));
            }
            s.filters.velocity_window_given = true;
            velocity_window_line = v.line();
          } else if (k == "velocity_window_s") {
            constexpr Range r = keys::range("filters.velocity_window_s");
            const std::string allowed = "a number or a list of " + std::to_string(n) +
                                        " numbers (one per joint of the arm), each " + r.str(true);
            if (v.node.IsScalar()) {
              s.filters.velocity_window_s.fill(number(v, r));
            } else {
              if (!v.node.IsSequence() || v.node.size() != n) v.fail(found(v.node), allowed);
              for (std::size_t i = 0; i < n; ++i)
                s.filters.velocity_window_s[i] = number(v.at(i), r);
            }
            velocity_window_s_line = v.line();
          } else if (k == "force_cutoff") {
            s.filters.force_cutoff = number(v, keys::range("filters.force_cutoff"));
          }
        });
  }

  void hybrid(const Val& m) {
    int to_line = m.line();
    forEach(m, {"force_axes", "to_force", "from_force", "switching", "release_ticks"},
            [&](const std::string& k, const Val& v) {
              if (k == "force_axes") {
                const std::string allowed = "a list of axis names from x, y, z, rx, ry, rz";
                if (!v.node.IsSequence()) v.fail(found(v.node), allowed);
                s.hybrid.force_axes.fill(false);
                for (std::size_t i = 0; i < v.node.size(); ++i) {
                  const Val e = v.at(i);
                  const std::string name = text(e, "one of x, y, z, rx, ry, rz");
                  int axis = -1;
                  for (int a = 0; a < 6; ++a)
                    if (kAxisNames[a] == name) axis = a;
                  if (axis < 0) e.fail(found(e.node), "one of x, y, z, rx, ry, rz");
                  if (s.hybrid.force_axes[static_cast<std::size_t>(axis)])
                    e.fail("'" + name + "' a second time", "each axis once");
                  s.hybrid.force_axes[static_cast<std::size_t>(axis)] = true;
                }
              } else if (k == "to_force") {
                s.hybrid.to_force = number(v, keys::range("hybrid.to_force"));
                to_line = v.line();
              } else if (k == "from_force") {
                s.hybrid.from_force = number(v, keys::range("hybrid.from_force"));
              } else if (k == "release_ticks") {
                s.hybrid.release_ticks =
                    static_cast<int>(integer(v, keys::range("hybrid.release_ticks")));
              } else if (k == "switching") {
                const std::string w = text(v, "bidirectional or unidirectional");
                if (w == "bidirectional")
                  s.hybrid.bidirectional = true;
                else if (w == "unidirectional")
                  s.hybrid.bidirectional = false;
                else
                  v.fail(found(v.node), "bidirectional or unidirectional");
              }
            });
    if (!(s.hybrid.to_force > s.hybrid.from_force)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "found to_force %g N not above from_force %g N; allowed to_force > from_force "
                    ">= 0 (hysteresis)",
                    s.hybrid.to_force, s.hybrid.from_force);
      throw Fail{m.key + ".to_force", to_line, buf};
    }
  }

  void safety(const Val& m) {
    forEach(m,
            {"max_force", "max_speed", "max_turn", "joint_speed", "torque_rate", "overrun_limit"},
            [&](const std::string& k, const Val& v) {
              if (k == "max_force") {
                s.safety.max_force = number(v, keys::range("safety.max_force"));
              } else if (k == "max_speed") {
                s.safety.max_speed = number(v, keys::range("safety.max_speed"));
              } else if (k == "max_turn") {
                s.safety.max_turn = number(v, keys::range("safety.max_turn"));
              } else if (k == "joint_speed") {
                s.safety.joint_speed =
                    vecN(v, s.arm.joints(), keys::range("safety.joint_speed"), true, true);
              } else if (k == "torque_rate") {
                s.safety.torque_rate = number(v, keys::range("safety.torque_rate"));
              } else if (k == "overrun_limit") {
                s.safety.overrun_limit =
                    static_cast<int>(integer(v, keys::range("safety.overrun_limit")));
                s.safety.overrun_limit_given = true;
              }
            });
  }

  void input(const Val& list) {
    s.input.clear();
    if (list.node.IsNull()) return;
    if (!list.node.IsSequence())
      list.fail(found(list.node), "a list of {t, axes} entries sorted by t");
    double prev = -1;
    for (std::size_t i = 0; i < list.node.size(); ++i) {
      const Val e = list.at(i);
      if (!e.node.IsMap()) e.fail(found(e.node), "a map {t: s, axes: [6 numbers in [-1, 1]]}");
      InputEntry in;
      bool have_t = false, have_axes = false;
      forEach(e, {"t", "axes"}, [&](const std::string& k, const Val& v) {
        if (k == "t") {
          in.t = number(v, keys::range("input[i].t"));
          have_t = true;
          if (in.t < prev) {
            char buf[128];
            std::snprintf(
                buf, sizeof buf,
                "found %g s before the previous entry's %g s; allowed entries sorted by t", in.t,
                prev);
            v.fail(buf);
          }
        } else if (k == "axes") {
          in.axes = vec<6>(v, keys::range("input[i].axes"), false);
          have_axes = true;
        }
      });
      if (!have_t) e.fail("no 't'", "a map {t: s, axes: [6 numbers in [-1, 1]]}");
      if (!have_axes) e.fail("no 'axes'", "a map {t: s, axes: [6 numbers in [-1, 1]]}");
      prev = in.t;
      s.input.push_back(in);
    }
  }

  void events(const Val& list) {
    s.events.clear();
    if (list.node.IsNull()) return;
    const std::string shape =
        "a map {t: s, and any of controller: {type, gains}, gains: {...}, bidirectional: "
        "true|false, thresholds: [to_force, from_force], zero_sensor: true, safety_stop: "
        "operator|watchdog, clear_stop: true, sensor_fault: true|false, resolver_fault: "
        "true|false}";
    if (!list.node.IsSequence()) list.fail(found(list.node), "a list of events sorted by t");
    double prev = 0;
    std::string running = s.controller.type;
    for (std::size_t i = 0; i < list.node.size(); ++i) {
      const Val e = list.at(i);
      if (!e.node.IsMap()) e.fail(found(e.node), shape);
      Event ev;
      ev.line = e.line();
      bool have_t = false, have_action = false;
      std::optional<Val> gains_val;
      forEach(e,
              {"t", "controller", "gains", "bidirectional", "thresholds", "zero_sensor",
               "safety_stop", "clear_stop", "sensor_fault", "resolver_fault"},
              [&](const std::string& k, const Val& v) {
                if (k == "t") {
                  char allowed[64];
                  std::snprintf(allowed, sizeof allowed, "a number in [0, %g] s (the duration)",
                                s.duration);
                  ev.t = number(v, keys::range("events[i].t"));
                  if (ev.t > s.duration) v.fail(found(v.node), allowed);
                  if (ev.t < prev) {
                    char buf[128];
                    std::snprintf(buf, sizeof buf,
                                  "found %g s before the previous event's %g s; allowed events "
                                  "sorted by t",
                                  ev.t, prev);
                    v.fail(buf);
                  }
                  have_t = true;
                } else if (k == "controller") {
                  ControllerConfig c;
                  controller(v, c, true, s.arm.joints());
                  ev.controller = c;
                  have_action = true;
                } else if (k == "gains") {
                  gains_val = v;  // checked against the strategy running then, below
                  have_action = true;
                } else if (k == "bidirectional") {
                  ev.bidirectional = boolean(v);
                  have_action = true;
                } else if (k == "zero_sensor") {
                  ev.zero_sensor = boolean(v);
                  have_action = true;
                } else if (k == "thresholds") {
                  const Eigen::Vector2d th = vec<2>(v, keys::range("events[i].thresholds"), false);
                  if (!(th[0] > th[1]))
                    v.fail("to_force " + std::to_string(th[0]) + " N not above from_force " +
                               std::to_string(th[1]) + " N",
                           "[to_force, from_force] with to_force > from_force >= 0");
                  ev.thresholds = std::array<double, 2>{th[0], th[1]};
                  have_action = true;
                } else if (k == "safety_stop") {
                  const std::string w = text(v, "operator or watchdog");
                  if (w == "operator" || w == "true")
                    ev.safety_stop = control::SafetyReason::kOperator;
                  else if (w == "watchdog")
                    ev.safety_stop = control::SafetyReason::kWatchdog;
                  else
                    v.fail(found(v.node), "operator or watchdog");
                  have_action = true;
                } else if (k == "clear_stop") {
                  ev.clear_stop = boolean(v);
                  have_action = true;
                } else if (k == "sensor_fault") {
                  ev.sensor_fault = boolean(v);
                  have_action = true;
                } else if (k == "resolver_fault") {
                  ev.resolver_fault = boolean(v);
                  have_action = true;
                }
              });
      if (!have_t) e.fail("no 't'", shape);
      if (!have_action) e.fail("no action", shape);
      if (ev.controller) running = ev.controller->type;
      if (gains_val) {
        const auto* info = control::findStrategy(running);
        if (!info) gains_val->fail("running strategy '" + running + "'", strategyNames());
        gains(*gains_val, *info, s.arm.joints(), ev.gains, nullptr);
      }
      prev = ev.t;
      s.events.push_back(std::move(ev));
    }
  }
};

/// The whole list `key` holds in a parsed scenario (its default or scalar rule applied), for an
/// override's index into a key the file leaves out or gives as one number.
std::optional<YAML::Node> listOf(const Scenario& s, const std::string& key, std::string& why) {
  const int n = s.arm.joints();
  YAML::Node out(YAML::NodeType::Sequence);
  out.SetStyle(YAML::EmitterStyle::Flow);
  auto put = [&](const auto& v, int count) {
    for (int i = 0; i < count; ++i) out.push_back(yamlNumber(static_cast<double>(v[i])));
    return out;
  };
  auto perJoint = [&](const control::VecJ& v, auto fallback) {
    control::VecJ full(n);
    for (int j = 0; j < n; ++j) full[j] = v.size() == n ? v[j] : fallback(j);
    return put(full, n);
  };
  auto gainList = [&](const std::string& type, const std::map<std::string, control::GainValue>& g,
                      const std::string& name) -> std::optional<YAML::Node> {
    const auto* info = control::findStrategy(type);
    const int idx = info ? control::paramIndex(*info, name) : -1;
    if (idx < 0) {
      why = "found a gain that '" + type + "' does not have; allowed one of its gains";
      return std::nullopt;
    }
    const auto& spec = info->params[static_cast<std::size_t>(idx)];
    if (spec.shape == control::GainShape::kScalar) {
      why = "found an index into '" + name + "', one number; allowed " + key + "=VALUE";
      return std::nullopt;
    }
    control::GainValue v = control::defaultValue(spec, n);
    if (spec.default_from == "filters.force_cutoff") v.setConstant(s.filters.force_cutoff);
    if (auto it = g.find(name); it != g.end()) v = it->second;
    return put(v, static_cast<int>(v.size()));
  };
  if (key == "arm.q0") return put(s.arm.q0, n);
  if (key == "actuator.torque_limit")
    return perJoint(s.actuator.torque_limit,
                    [&](int j) { return s.arm.desc->joints[static_cast<std::size_t>(j)].effort; });
  if (key == "actuator.friction") return perJoint(s.actuator.friction, [](int) { return 0.0; });
  if (key == "actuator.viscous") return perJoint(s.actuator.viscous, [](int) { return 0.0; });
  if (key == "filters.velocity_window") return put(s.filters.velocity_window, n);
  if (key == "filters.velocity_window_s") return put(s.filters.velocity_window_s, n);
  if (key == "surface.position") return put(s.surface.position, 3);
  if (key == "surface.size") return put(s.surface.size, 3);
  if (key == "hybrid.force_axes") {
    for (int a = 0; a < control::kAxes; ++a)
      if (s.hybrid.force_axes[static_cast<std::size_t>(a)])
        out.push_back(std::string(kAxisNames[a]));
    return out;
  }
  constexpr std::string_view kGains = "controller.gains.";
  if (key.rfind(kGains, 0) == 0)
    return gainList(s.controller.type, s.controller.gains, key.substr(kGains.size()));
  // events[i].gains.NAME and events[i].controller.gains.NAME
  if (key.rfind("events[", 0) == 0) {
    std::size_t i = 0;
    const auto r = std::from_chars(key.data() + 7, key.data() + key.size(), i);
    const std::string rest(r.ptr, key.data() + key.size());
    if (r.ec == std::errc() && i < s.events.size()) {
      const Event& ev = s.events[i];
      if (rest.rfind("].gains.", 0) == 0) {
        std::string running = s.controller.type;
        for (std::size_t k = 0; k <= i; ++k)
          if (s.events[k].controller) running = s.events[k].controller->type;
        return gainList(running, ev.gains, rest.substr(8));
      }
      if (rest.rfind("].controller.gains.", 0) == 0 && ev.controller)
        return gainList(ev.controller->type, ev.controller->gains, rest.substr(19));
    }
  }
  why = "found an index into a key that is not a list; allowed " + key + "=VALUE";
  return std::nullopt;
}

/// Reads a YAML tree into `s` (the whole parser); false with `err`.
bool readTree(const YAML::Node& root, Scenario& s, const std::string& asset_dir,
              ScenarioError& err) {
  Parser p{s, asset_dir};
  try {
    p.top(Val{root, "", 1});
  } catch (const Fail& f) {
    err.key = f.key;
    err.line = f.line;
    err.message = f.message;
    err.whole = f.whole;
    return false;
  }
  return true;
}

}  // namespace

std::optional<Scenario> parseScenarioText(const std::string& text, const std::string& path,
                                          const std::string& asset_dir, ScenarioError& err,
                                          const ParseOptions& opt) {
  err = ScenarioError{};
  err.file = path;
  try {
    if (text.size() > kMaxScenarioBytes) {
      err.message = "found a file of " + std::to_string(text.size()) +
                    " bytes; allowed a scenario of at most " + std::to_string(kMaxScenarioBytes) +
                    " bytes";
      return std::nullopt;
    }
    std::optional<YAML::Node> root = loadYamlText(text, path, kMaxScenarioNesting, err);
    if (!root) return std::nullopt;
    Scenario blank;
    blank.file = path;
    {
      namespace fs = std::filesystem;
      std::error_code ec;
      fs::path a = fs::absolute(fs::path(path), ec);
      if (ec) a = fs::path(path);
      blank.dir = a.lexically_normal().parent_path().string();
    }
    // Overrides edit the tree; an index into a list the tree does not hold reads the list the
    // parser makes of the tree so far.
    const ListOf list_of = [&](const std::string& key,
                               std::string& why) -> std::optional<YAML::Node> {
      Scenario s = blank;
      ScenarioError e;
      e.file = path;
      if (!readTree(*root, s, asset_dir, e)) {
        why = "cannot fill the list from the scenario: " + e.str();
        return std::nullopt;
      }
      return listOf(s, key, why);
    };
    if (!applyOverrides(*root, opt, list_of, err)) return std::nullopt;
    Scenario s = blank;
    if (!readTree(*root, s, asset_dir, err)) {
      if (const int k = overrideFor(opt, err.key); k >= 0 && err.whole.empty()) {
        err.file = "--set " + opt.overrides[static_cast<std::size_t>(k)].raw;
        err.line = 0;
      }
      return std::nullopt;
    }
    return s;
  } catch (const YAML::Exception& e) {
    err.line = e.mark.is_null() ? 0 : e.mark.line + 1;
    err.message = "found YAML that cannot be read (" + e.msg + "); allowed a YAML map";
  } catch (const std::exception& e) {
    err.message = std::string("cannot read the scenario: ") + e.what();
  }
  return std::nullopt;
}

std::optional<Scenario> parseScenario(const std::string& path, const std::string& asset_dir,
                                      ScenarioError& err, const ParseOptions& opt) {
  std::optional<std::string> text = readConfigFile(path, kMaxScenarioBytes, "scenario", err);
  if (!text) return std::nullopt;
  return parseScenarioText(*text, path, asset_dir, err, opt);
}

}  // namespace forcelab::app
