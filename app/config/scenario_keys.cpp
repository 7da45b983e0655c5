// The scenario's key table: one row per key (app/config/key_table.hpp says what a row holds).
// Adding a key: its member (in the consumer's own config type, held by Scenario), one row here,
// and the consumer reading the member. The parser, --set, the session writer, --list-keys and
// README's table follow from the row.
#include "app/config/scenario_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/config/key_table.hpp"
#include "app/config/urdf_loader.hpp"
#include "app/config/yaml_load.hpp"
#include "control/model/start_pose.hpp"
#include "control/sensing/filters.hpp"

namespace forcelab::app {

namespace {

using namespace keys;
using cfg::closed;
using cfg::kInf;
using cfg::positive;
constexpr cfg::Range kAtLeast0{0, kInf, false, false, {}};
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kMaxCycles = 1e7;  // duration x control rate: bounds the preallocated log

// The member a row binds, as a typed accessor: AT(Struct, member.path).
#define AT(R, path)     \
  +[](R & r) -> auto& { \
    return r.path;      \
  }

template <class R>
constexpr Row<R> num(std::string_view k, double& (*at)(R&), std::string_view meaning,
                     cfg::Range range, std::string_view also = {}) {
  return {k, meaning, Number<R>{at}, range, also};
}
template <class R>
constexpr Row<R> whole(std::string_view k, int& (*at)(R&), std::string_view meaning,
                       cfg::Range range, std::string_view also = {}) {
  return {k, meaning, Whole<R>{at}, range, also};
}
template <class R>
constexpr Row<R> row(std::string_view k, Binding<R> b, std::string_view meaning,
                     std::string_view also = {}, cfg::Range range = {}) {
  return {k, meaning, b, range, also};
}

// ---- checks against what was read before ------------------------------------------------------

void dropNotOne(const cfg::Val& v, Scenario& s, Ctx&) {
  if (s.sensor.drop == 1)
    v.fail("1, which ignores every set (the controller would never see a force)",
           "0 (keep every set) or an integer in [2, 1e+06] (ignore one set of that many)");
}

/// Entries of a list come in time order: `t` is not before the previous one's.
template <class E>
void sortedByT(const cfg::Val& v, double t, const std::vector<E>& before, const char* one,
               const char* many) {
  if (before.empty() || t >= before.back().t) return;
  char buf[128];
  std::snprintf(buf, sizeof buf, "found %g s before the previous %s's %g s; allowed %s sorted by t",
                t, one, before.back().t, many);
  v.fail(buf);
}

void inputSorted(const cfg::Val& v, InputEntry& e, Ctx& c) {
  sortedByT(v, e.t, c.s.input, "entry", "entries");
}

void eventTime(const cfg::Val& v, Event& e, Ctx& c) {
  if (e.t > c.s.duration) {
    char allowed[64];
    std::snprintf(allowed, sizeof allowed, "a number in [0, %g] s (the duration)", c.s.duration);
    v.fail(cfg::found(v.node), allowed);
  }
  sortedByT(v, e.t, c.s.events, "event", "events");
}

void thresholdsOrdered(const cfg::Val& v, Event& e, Ctx&) {
  const auto& th = *e.thresholds;
  if (!(th[0] > th[1]))
    v.fail("to_force " + std::to_string(th[0]) + " N not above from_force " +
               std::to_string(th[1]) + " N",
           "[to_force, from_force] with to_force > from_force >= 0");
}

/// From a controller's type on, its strategy runs: the gains of the events after it are its.
void runs(const ControllerConfig& cc, Ctx& c) { c.running = control::findStrategy(cc.type); }

const control::StrategyInfo* lawOf(const ControllerConfig& cc, const Ctx&) {
  return control::findStrategy(cc.type);
}
const control::StrategyInfo* runningLaw(const Event&, const Ctx& c) { return c.running; }

double urdfEffort(const Ctx& c, int j) {
  return c.s.arm.desc ? c.s.arm.desc->joints[static_cast<std::size_t>(j)].effort : 0.0;
}
double urdfVelocity(const Ctx& c, int j) {
  return c.s.arm.desc ? c.s.arm.desc->joints[static_cast<std::size_t>(j)].velocity : 0.0;
}
double none(const Ctx&, int) { return 0.0; }

// ---- the tables ----------------------------------------------------------------------------

inline constexpr std::array kControllerRows = {
    row<ControllerConfig>("type", StrategyName<ControllerConfig>{AT(ControllerConfig, type)},
                          "the strategy (`forcelab --list-controllers`)")
        .then(runs),
    row<ControllerConfig>("gains",
                          Gains<ControllerConfig>{AT(ControllerConfig, gains), lawOf,
                                                  AT(ControllerConfig, gain_lines)},
                          "the strategy's gains, {NAME: value}")
        .phased(2),  // after the type, whatever the order in the file
};

inline constexpr std::array kInputRows = {
    num<InputEntry>("t", AT(InputEntry, t), "s, the entry holds until the next one",
                    closed(0, 3600, "s"), "sorted by t")
        .checked(inputSorted),
    row<InputEntry>("axes", Vec6<InputEntry>{AT(InputEntry, axes)},
                    "deflections of x y z rx ry rz, after dead zone and mapping", {},
                    closed(-1, 1)),
};

inline constexpr std::array kEventRows = {
    num<Event>("t", AT(Event, t), "s, when the event applies", kAtLeast0,
               "<= duration, sorted by t")
        .checked(eventTime),
    row<Event>("controller", nestedMap<&Event::controller, kControllerRows>(false, "type"),
               "switch strategy: {type, gains}", "type required")
        .asAction(),
    row<Event>("gains", Gains<Event>{AT(Event, gains), runningLaw},
               "gains of the strategy running at t")
        .phased(2)  // after a switch in the same event
        .asAction(),
    row<Event>("bidirectional", MaybeFlag<Event>{AT(Event, bidirectional)},
               "hybrid switching direction from t")
        .asAction(),
    row<Event>("thresholds", Pair<Event>{AT(Event, thresholds)},
               "N, hybrid [to_force, from_force] from t", "to_force > from_force",
               closed(0, 1e4, "N"))
        .checked(thresholdsOrdered)
        .asAction(),
    row<Event>("zero_sensor", Flag<Event>{AT(Event, zero_sensor), true},
               "re-zero the force sensor bias at t")
        .asAction(),
    row<Event>("safety_stop",
               Choice<Event>{[](const Event& e) {
                               return e.safety_stop == control::SafetyReason::kWatchdog ? 1 : 0;
                             },
                             [](Event& e, int k) {
                               e.safety_stop = k == 1 ? control::SafetyReason::kWatchdog
                                                      : control::SafetyReason::kOperator;
                             },
                             {"operator", "watchdog"},
                             [](const Event& e) { return e.safety_stop.has_value(); },
                             "true",
                             0},
               "a safety stop at t (operator: as the stop button)")
        .asAction(),
    row<Event>("clear_stop", Flag<Event>{AT(Event, clear_stop), true},
               "the operator clears a safety stop at t")
        .asAction(),
    row<Event>("sensor_fault", MaybeFlag<Event>{AT(Event, sensor_fault)},
               "the simulated force sensor stops producing sets (true) or works again (false)")
        .asAction(),
    row<Event>("resolver_fault", MaybeFlag<Event>{AT(Event, resolver_fault)},
               "the simulated resolvers freeze (true) or work again (false)")
        .asAction(),
};

using S = Scenario;

/// eq. 27's default window as a time, per joint.
double windowS(const Ctx&, int joint) {
  return joint < 3 ? kVelocityWindowS : kWristVelocityWindowS;
}

// ---- expect: one row, its entries read by their own parser ----------------------------------

/// The nodes of `n` as the reader counts them (every scalar, map key and collection).
std::size_t yamlNodes(const YAML::Node& n) {
  std::size_t k = 1;
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) k += 1 + yamlNodes(it->second);
  } else if (n.IsSequence()) {
    for (const YAML::Node& x : n) k += yamlNodes(x);
  }
  return k;
}

void readExpect(const cfg::Val& v, S& s, Ctx&, const Nested<S>&) {
  s.expect = parseExpectations(v, s);
}
void emitExpect(Out& out, const S& s, Ctx&) {
  out.e << YAML::BeginSeq;
  ++out.nodes;
  for (const Expectation& e : s.expect) {
    // The entry as it was written (its flow source, made by the parser): read back, the same.
    ConfigError err;
    YamlLimits lim;
    lim.marks = false;
    const std::optional<YAML::Node> n = loadYamlText(e.source, "expect", lim, err);
    if (!n) throw cfg::Fail{"expect", e.line, err.message};
    out.e << YAML::Flow << *n;
    out.nodes += yamlNodes(*n);
  }
  out.e << YAML::EndSeq;
}
bool expectPresent(const S& s) { return !s.expect.empty(); }
void equalExpect(const S& a, const S& b, Ctx&, const std::string& key, Diff& d) {
  if (a.expect.size() != b.expect.size()) {
    d = Diff{key, std::to_string(a.expect.size()) + " entries",
             std::to_string(b.expect.size()) + " entries"};
    return;
  }
  for (std::size_t i = 0; i < a.expect.size(); ++i)
    if (a.expect[i].source != b.expect[i].source) {
      d = Diff{key + "[" + std::to_string(i) + "]", a.expect[i].source, b.expect[i].source};
      return;
    }
}
void expectKeys(std::vector<KeyInfo>& out, const std::string& prefix) {
  for (const ExpectKey& e : kExpectKeys) {
    KeyInfo k;
    k.key = prefix + std::string(e.name);
    k.meaning = std::string(e.meaning);
    k.range = e.range;
    k.numeric = e.numeric;
    k.integer = e.integer;
    if (k.numeric) k.accepted = e.range.interval(k.integer);
    if (!e.also.empty()) k.accepted += (k.accepted.empty() ? "" : "; ") + std::string(e.also);
    out.push_back(std::move(k));
  }
}
std::optional<YAML::Node> expectListOf(const S&, Ctx&, std::string_view, std::string& why) {
  why = "an expect entry holds no list a --set index fills";
  return std::nullopt;
}
void expectReplay(const S&, Ctx&) {}
constexpr Nested<S> kExpectBinding{
    true,           false,        {},          false,         &readExpect,  &emitExpect,
    &expectPresent, &equalExpect, &expectKeys, &expectListOf, &expectReplay};

// The rates' lower limits are physical, not a matter of the default gains (which need about
// 200 Hz of control):
// - control and sensor >= 10 Hz: the safety filter acts once a cycle, on the newest force; at
//   10 Hz a tool at the 2 m/s speed limit moves 0.2 m between two looks. Slower is no
//   controller at all (and 1e-4 Hz made one cycle simulate 1e4 s).
// - joystick and interpolator >= 1 Hz: an operator's hand moves at a few Hz; a reader slower
//   than 1 Hz holds a deflection for longer than a second, and the script's times lose meaning.
// - physics >= 200 Hz: the power-up brakes are critically damped at 60 rad/s; at 100 Hz steps
//   they no longer hold the start pose (measured), at 200 Hz they do.
// The arm's file and frames are read first (phase 0): the URDF then loads, and its joint count
// sizes q0, the per-joint lists and the joint gains.
inline constexpr std::array kScenarioRows = {
    num<S>("duration", AT(S, duration), "s of simulated time", positive(3600, "s"),
           "at most 1e7 control cycles (duration x rates.control)"),
    row<S>("seed", Whole64<S>{AT(S, seed)},
           "sensor-noise seed: same file and seed give byte-identical log.csv", {},
           closed(0, 9.007199254740992e15)),
    num<S>("rates.control", AT(S, rates.control), "Hz, control cycle (the paper: 300)",
           closed(10, 20000, "Hz")),
    num<S>("rates.sensor", AT(S, rates.sensor),
           "Hz, strain-gauge sets on the sensor's own clock (Lord: 416)", closed(10, 20000, "Hz")),
    num<S>("rates.joystick", AT(S, rates.joystick), "Hz, the reader process (the paper: about 30)",
           closed(1, 20000, "Hz"), "<= rates.control"),
    num<S>("rates.interpolator", AT(S, rates.interpolator),
           "Hz, interpolator and hybrid switch (the paper: 150)", closed(1, 20000, "Hz"),
           "<= rates.control"),
    num<S>("rates.physics", AT(S, rates.physics), "Hz, simulator steps", closed(200, 200000, "Hz"),
           ">= rates.control and <= 1000 x rates.control"),
    row<S>("arm.model", Text<S>{AT(S, arm.model), "a path to a URDF file"},
           "URDF of a serial arm (1 to 7 revolute joints) with a sensor frame",
           "an existing URDF file")
        .phased(0),
    row<S>("arm.q0", Joints<S>{AT(S, arm.q0)},
           "rad, start joint angles (default on the DD Arm II: its shipped pose; on any other arm: "
           "the tool point 5 cm above the surface's centre, pointing into it, by inverse "
           "kinematics)",
           {}, closed(-kTwoPi, kTwoPi, "rad")),
    row<S>("arm.sensor_frame", Text<S>{AT(S, arm.request.sensor_frame), "a link name", true},
           "URDF link of the force sensor (ft_sensor)", "a link after the last moving joint")
        .phased(0),
    row<S>("arm.tool_frame", Text<S>{AT(S, arm.request.tool_frame), "a link name", true},
           "URDF link of the tool point (tool_tip)", "a link after the sensor frame")
        .phased(0),
    num<S>("arm.tip_radius", AT(S, arm.request.tip_radius),
           "m, radius of the contact tip forcelab adds at the tool frame when the URDF has no "
           "sphere there (default 0.01)",
           positive(0.1, "m"))
        .phased(0),
    num<S>("actuator.torque_scale", AT(S, actuator.torque_scale),
           "delivered / commanded joint torque (actuator inaccuracy)", positive(2)),
    row<S>("actuator.torque_limit", Joints<S>{AT(S, actuator.torque_limit), true, urdfEffort},
           "N m per joint (default: the URDF's effort); the to320s check and the motors' "
           "saturation",
           {}, positive(1e5, "N m")),
    row<S>("actuator.friction", Joints<S>{AT(S, actuator.coulomb), true, none},
           "N m, Coulomb friction per joint", {}, closed(0, 1e4, "N m")),
    row<S>("actuator.viscous", Joints<S>{AT(S, actuator.viscous), true, none},
           "N m s/rad, viscous friction per joint", {}, closed(0, 1e4, "N m s/rad")),
    num<S>("sensor.noise", AT(S, sensor.noise), "N, force noise std dev", closed(0, 1e4, "N")),
    whole<S>("sensor.drop", AT(S, sensor.drop),
             "ignore one of every `drop` sets, as the paper did (0: none)", closed(0, 1e6),
             "not 1 (that would ignore every set)")
        .checked(dropNotOne),
    num<S>("sensor.torque_noise_arm", AT(S, sensor.torque_noise_arm),
           "m: torque noise std dev = noise x this", closed(0, 10, "m")),
    whole<S>("sensor.resolver_bits", AT(S, sensor.resolver_bits),
             "joint resolver resolution (the paper: 16)", closed(8, 32)),
    row<S>("surface.type",
           Choice<S>{[](const S& s) {
                       return s.surface.kind == physics::SurfaceSpec::Kind::kWall ? 1 : 0;
                     },
                     [](S& s, int k) {
                       s.surface.kind = k == 1 ? physics::SurfaceSpec::Kind::kWall
                                               : physics::SurfaceSpec::Kind::kTable;
                     },
                     {"table", "wall"}},
           "`table` (top face, task +z = down) or `wall` (task +z = +x world)"),
    num<S>("surface.stiffness", AT(S, surface.stiffness),
           "N/m (compliant contact: penetration = F / k)", closed(1e2, 1e7, "N/m")),
    num<S>("surface.damping", AT(S, surface.damping), "N s/m", closed(0, 1e6, "N s/m")),
    num<S>("surface.friction", AT(S, surface.friction), "Coulomb coefficient", closed(0, 10)),
    row<S>("surface.position", Vec3<S>{AT(S, surface.position)},
           "m, world: centre of the contact face", {}, closed(-10, 10, "m")),
    row<S>("surface.size", Vec3<S>{AT(S, surface.size)}, "m, box extents (x, y, thickness)", {},
           positive(10, "m")),
    num<S>("teleop.max_speed", AT(S, teleop.max_speed), "m/s of tool speed at full deflection",
           closed(0, 10, "m/s")),
    num<S>("teleop.max_turn", AT(S, teleop.max_turn), "rad/s of tool turn rate at full deflection",
           closed(0, 50, "rad/s")),
    num<S>("teleop.max_force", AT(S, teleop.max_force), "N of force at full deflection",
           closed(0, 1e4, "N")),
    num<S>("teleop.max_torque", AT(S, teleop.max_torque), "N m of torque at full deflection",
           closed(0, 1e3, "N m")),
    row<S>("filters.velocity_window_s", Joints<S>{AT(S, velocity_window_s), true, windowS},
           "s, eq. 27's window per joint as a time, n = round(s x rates.control) (at least 1); "
           "default 16.7 ms on joints 1-3 and 10 ms on the others (the paper's 5 and 3 cycles at "
           "300 Hz)",
           "not with velocity_window", positive(0.1, "s")),
    row<S>("filters.velocity_window",
           JointInts<S>{AT(S, filters.velocity_window), true,
                        [](const S& s) { return s.velocity_window_s.size() == 0; }},
           "n of eq. 27 per joint (default: velocity_window_s in cycles of rates.control)",
           "not with velocity_window_s",
           closed(1, control::VelocityAverager::kMaxWindow, "cycles")),
    num<S>("filters.force_cutoff", AT(S, filters.force_cutoff),
           "a of eq. 5/6 (the pole of Filter_Forc)", positive(1e5, "rad/s")),
    row<S>("controller", nestedMap<&S::controller, kControllerRows>(true), "the strategy"),
    row<S>("hybrid.force_axes", AxisSet<S>{AT(S, hybrid.force_axes)},
           "task axes that may switch to force control"),
    num<S>("hybrid.to_force", AT(S, hybrid.to_force),
           "N, position -> force threshold (the paper: 2)", closed(0, 1e4, "N"), "> from_force"),
    num<S>("hybrid.from_force", AT(S, hybrid.from_force),
           "N, force -> position threshold (the paper: 1)", closed(0, 1e4, "N")),
    whole<S>("hybrid.release_ticks", AT(S, hybrid.release_ticks),
             "consecutive 150 Hz ticks below from_force before force -> position (1: the "
             "paper's single-sample rule; default 3)",
             closed(1, 1000, "interpolator ticks")),
    row<S>("hybrid.switching",
           Choice<S>{[](const S& s) { return s.hybrid.bidirectional ? 0 : 1; },
                     [](S& s, int k) { s.hybrid.bidirectional = k == 0; },
                     {"bidirectional", "unidirectional"}},
           "`unidirectional` switches only ever to force"),
    num<S>("safety.max_force", AT(S, safety.limits.max_force),
           "N, measured contact-force norm that stops the run", positive(1e5, "N")),
    num<S>("safety.max_speed", AT(S, safety.limits.max_speed), "m/s, tool speed that stops the run",
           positive(100, "m/s")),
    num<S>("safety.max_turn", AT(S, safety.limits.max_turn),
           "rad/s, tool angular speed that stops the run (default 10; 0: not watched)",
           closed(0, 1000, "rad/s")),
    row<S>("safety.joint_speed", Joints<S>{AT(S, safety.limits.joint_speed), true, urdfVelocity},
           "rad/s per joint, an eq. 27 joint speed that stops the run (default: the URDF's "
           "velocity limits; 0: not watched)",
           {}, closed(0, 1000, "rad/s")),
    num<S>("safety.torque_rate", AT(S, safety.limits.torque_rate),
           "N m/s, per-joint torque rate limit", positive(1e9, "N m/s")),
    num<S>("safety.hold_omega", AT(S, safety.limits.hold.omega),
           "rad/s, the hold after a stop: a joint PD on each joint's inertia, critically damped "
           "at this (default 20)",
           positive(100, "rad/s")),
    num<S>("safety.unload_force", AT(S, safety.limits.hold.unload_force),
           "N, the contact force a measured-force or speed stop unloads to before it holds "
           "(default 2)",
           closed(0, 1e5, "N"), "below safety.max_force"),
    whole<S>("safety.overrun_limit", AT(S, safety.overrun_limit),
             "consecutive real-time overruns that stop the run (default: 33 ms of them, 10 at "
             "300 Hz, in cycles of rates.control)",
             closed(1, 1e6)),
    num<S>("log.memory_mb", AT(S, log.memory_mb),
           "MiB, the desktop session's log ring (it keeps the newest rows)",
           closed(1, 65536, "MiB")),
    row<S>("input", nestedList<&S::input, kInputRows>("t, axes"), "the scripted gamepad").phased(2),
    row<S>("events", nestedList<&S::events, kEventRows>("t", true), "actions at times").phased(2),
    // Its entries keep their own grammar (app/config/expectations.hpp), read last: they are
    // checked against the duration, the rates, the force axes, the joints and the events.
    row<S>("expect", kExpectBinding, "the checks the run must pass").phased(3),
};

#undef AT

constexpr std::span<const Row<S>> kRows(kScenarioRows.data(), kScenarioRows.size());

// ---- what holds across keys ----------------------------------------------------------------

/// After the arm's file and frames: the URDF loads (its joint count sizes what follows) and q0
/// takes its default.
bool isDdArm(const control::ArmDescription& a) {
  return a.name == kDdArmName && a.joints_count() == 6;
}

void loadArm(Scenario& s, Ctx& c) {
  const bool given = c.lines && c.lines->count("arm.model") > 0;
  const int line = c.lineOf("arm.model");
  s.arm.model_path = resolvePath(s.arm.model, s.dir, std::string(c.asset_dir));
  if (s.arm.model_path.empty()) {
    const std::string what = "'" + s.arm.model + "'" + (given ? "" : " (the default)") +
                             ", which is not a file next to the scenario (" + s.dir +
                             ") nor in the asset folder (" + std::string(c.asset_dir) + ")";
    throw cfg::Fail{"arm.model", line,
                    "found " + what + "; allowed a path to an existing URDF file"};
  }
  std::string err;
  s.arm.desc = loadArmCached(s.arm.model_path, s.arm.request, err);
  // The loader's message names the URDF (and what in it); the scenario's file, line and key
  // come first, since the scenario chose that file and its frames.
  if (!s.arm.desc) throw cfg::Fail{"arm.model", line, err};
  const int n = s.arm.joints();
  s.arm.q0 = isDdArm(*s.arm.desc) ? ddArmQ0() : control::VecJ::Zero(n);
}

/// Without arm.q0, an arm other than the DD Arm II starts where inverse kinematics on its model
/// puts the tool point kStartHeight above the surface's centre, pointing into it (after the
/// surface keys: the pose depends on where the surface is).
void defaultStartPose(Scenario& s, const Ctx& c) {
  s.arm.q0_notice.clear();
  if ((c.lines && c.lines->count("arm.q0") > 0) || isDdArm(*s.arm.desc)) return;
  control::StartPoseGoal goal;
  goal.X_WS = physics::taskFrame(s.surface);
  goal.half_u = 0.5 * s.surface.size.x();
  goal.half_v = 0.5 * s.surface.size.y();
  goal.height = kStartHeight;
  const control::StartPose pose = control::startPoseAbove(control::buildModel(*s.arm.desc), goal);
  char buf[320];
  if (!pose.found) {
    std::snprintf(buf, sizeof buf,
                  "found none, and no pose of the arm '%s' puts its tool point %g m above the "
                  "surface's centre with the arm clear of the surface (the nearest is %.3f m off); "
                  "allowed: arm.q0, one angle per joint (rad), a pose that reaches the surface",
                  s.arm.desc->name.c_str(), kStartHeight, pose.miss);
    throw cfg::Fail{"arm.q0", c.lineOf("arm.model", c.lineOf("arm")), buf};
  }
  s.arm.q0 = pose.q;
  std::string q = "[";
  for (int j = 0; j < pose.q.size(); ++j) {
    std::snprintf(buf, sizeof buf, "%s%.4f", j ? ", " : "", pose.q[j]);
    q += buf;
  }
  q += "]";
  std::snprintf(
      buf, sizeof buf,
      "no arm.q0: the start pose %s puts the tool point %g m above the surface's "
      "centre%s (inverse kinematics; give arm.q0 to choose another)",
      q.c_str(), kStartHeight,
      pose.tilt < 1e-3 ? ", pointing into it" : ", as near to pointing into it as it can");
  s.arm.q0_notice = buf;
}

void ratesAgree(const Scenario& s, const Ctx& c) {
  const Rates& r = s.rates;
  char buf[160];
  if (r.physics < r.control) {
    std::snprintf(buf, sizeof buf,
                  "found %g Hz below rates.control %g Hz; allowed >= rates.control", r.physics,
                  r.control);
    throw cfg::Fail{"rates.physics", c.lineOf("rates.physics"), buf};
  }
  if (r.physics > kMaxPhysicsStepsPerCycle * r.control) {
    std::snprintf(buf, sizeof buf,
                  "found %g Hz, %g simulator steps a control cycle at rates.control %g Hz; "
                  "allowed at most %d steps a cycle",
                  r.physics, r.physics / r.control, r.control, kMaxPhysicsStepsPerCycle);
    throw cfg::Fail{"rates.physics", c.lineOf("rates.physics"), buf};
  }
  if (r.interpolator > r.control) {
    std::snprintf(buf, sizeof buf,
                  "found %g Hz above rates.control %g Hz; allowed <= rates.control (it runs on "
                  "the control clock)",
                  r.interpolator, r.control);
    throw cfg::Fail{"rates.interpolator", c.lineOf("rates.interpolator"), buf};
  }
  if (r.joystick > r.control) {
    std::snprintf(buf, sizeof buf,
                  "found %g Hz above rates.control %g Hz; allowed <= rates.control", r.joystick,
                  r.control);
    throw cfg::Fail{"rates.joystick", c.lineOf("rates.joystick"), buf};
  }
}

void hysteresis(const Scenario& s, const Ctx& c) {
  if (s.hybrid.to_force > s.hybrid.from_force) return;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "found to_force %g N not above from_force %g N; allowed to_force > from_force "
                ">= 0 (hysteresis)",
                s.hybrid.to_force, s.hybrid.from_force);
  throw cfg::Fail{"hybrid.to_force", c.lineOf("hybrid.to_force"), buf};
}

void unloadBelowLimit(const Scenario& s, const Ctx& c) {
  const control::SafetyLimits& l = s.safety.limits;
  if (l.hold.unload_force < l.max_force) return;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "found unload_force %g N not below max_force %g N; allowed unload_force < "
                "max_force (a stop unloads below the limit)",
                l.hold.unload_force, l.max_force);
  throw cfg::Fail{"safety.unload_force", c.lineOf("safety.unload_force"), buf};
}

void cyclesBounded(const Scenario& s, const Ctx& c) {
  if (s.duration * s.rates.control <= kMaxCycles) return;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "found %g s at %g Hz control (%g cycles); allowed at most %g control cycles",
                s.duration, s.rates.control, s.duration * s.rates.control, kMaxCycles);
  throw cfg::Fail{"duration", c.lineOf("duration"), buf};
}

/// The settings given as times, in cycles of rates.control (a faster loop is never worse: a
/// window or a watchdog keeps its meaning in seconds). A file that gives the cycles keeps them.
void rateScaled(Scenario& s, const Ctx& c) {
  const bool cycles = c.lines && c.lines->count("filters.velocity_window") > 0;
  const bool times = c.lines && c.lines->count("filters.velocity_window_s") > 0;
  if (cycles && times) {
    throw cfg::Fail{"filters.velocity_window_s", c.lineOf("filters.velocity_window_s"),
                    "found both velocity_window (cycles, line " +
                        std::to_string(c.lineOf("filters.velocity_window")) +
                        ") and velocity_window_s (seconds); allowed one of them"};
  }
  const auto cyclesOf = [&](double seconds) {
    return static_cast<int>(std::max(1L, std::lround(seconds * s.rates.control)));
  };
  if (!cycles) {
    const int n = s.arm.joints();
    for (int j = 0; j < control::kMaxJoints; ++j)
      s.filters.velocity_window[static_cast<std::size_t>(j)] = cyclesOf(
          j < n && s.velocity_window_s.size() == n ? s.velocity_window_s[j] : windowS(c, j));
  }
  if (!(c.lines && c.lines->count("safety.overrun_limit") > 0))
    s.safety.overrun_limit = cyclesOf(kOverrunLimitS);
}

void afterPhase(int phase, Scenario& s, Ctx& c) {
  if (phase == 0) {
    loadArm(s, c);
  } else if (phase == 1) {
    defaultStartPose(s, c);
    ratesAgree(s, c);
    hysteresis(s, c);
    unloadBelowLimit(s, c);
    rateScaled(s, c);
  } else {
    cyclesBounded(s, c);
  }
}

Ctx contextOf(const Scenario& s, std::string_view asset_dir = {}) {
  Ctx c{s, asset_dir};
  c.running = control::findStrategy(s.controller.type);
  return c;
}

}  // namespace

const std::vector<KeyInfo>& scenarioKeys() {
  static const std::vector<KeyInfo> keys = [] {
    std::vector<KeyInfo> out;
    listTable(kRows, "", out);
    return out;
  }();
  return keys;
}

std::string scenarioKeyTable() {
  std::string t = "| key | meaning | accepted |\n|---|---|---|\n";
  for (const KeyInfo& k : scenarioKeys())
    t += "| `" + k.key + "` | " + k.meaning + " | " + k.accepted + " |\n";
  return t;
}

void readScenarioTree(const cfg::Val& root, Scenario& s, const std::string& asset_dir) {
  std::map<std::string, int, std::less<>> lines;
  Ctx c = contextOf(s, asset_dir);
  c.lines = &lines;
  readTable(kRows, root, s, c, "a map of scenario keys", &afterPhase);
}

std::string scenarioYaml(const Scenario& s, const std::string& comment, std::size_t* nodes) {
  Out out;
  if (!comment.empty()) out.e << YAML::Comment(comment) << YAML::Newline;
  Ctx c = contextOf(s);
  emitTable(kRows, out, s, c);
  if (nodes) *nodes = out.nodes;
  std::string text = out.e.c_str();
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

bool sameScenario(const Scenario& a, const Scenario& b, std::string* difference) {
  Ctx c = contextOf(a);
  Diff d;
  equalTable(kRows, a, b, c, "", d);
  if (d.any() && difference) *difference = d.key + ": " + d.a + " / " + d.b;
  return !d.any();
}

std::optional<YAML::Node> scenarioListOf(const Scenario& s, const std::string& key,
                                         std::string& why) {
  Ctx c = contextOf(s);
  return listOfTable(kRows, s, c, key, why);
}

std::optional<double> scenarioNumber(const Scenario& s, std::string_view key) {
  return numberOfTable(kRows, s, key);
}

}  // namespace forcelab::app
