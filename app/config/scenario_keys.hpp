// The scenario file's keys, once: each key's meaning, the interval of numbers the parser accepts
// (with its unit) and what else it accepts. The parser takes its ranges from this table (a key
// missing from it does not compile), `forcelab --list-keys` prints it as README's "Scenario
// files" table, and a test checks the README against that output. Defaults are the members'
// initialisers in scenario.hpp (and README's YAML block, checked by a test that parses it).
#pragma once

#include <array>
#include <numbers>
#include <string>
#include <string_view>

#include "app/config/validate.hpp"

namespace forcelab::app {

/// At most this many simulator steps in one control cycle (rates.physics <= this x
/// rates.control). The parser refuses more; the plant's loop never runs more (a cycle then costs
/// at most about 12 ms of wall time at Bullet's 12 us a contact step).
inline constexpr int kMaxPhysicsStepsPerCycle = 1000;

struct ScenarioKey {
  std::string_view key;      // dotted path; list entries as input[i].t
  std::string_view meaning;  // unit and meaning
  cfg::Range range{};        // numbers: the interval the parser enforces (unit inside)
  bool numeric = false;      // the key holds numbers (checked against `range`)
  bool integer = false;      // ... whole numbers
  std::string_view also;     // what else is accepted or required (after the interval)

  /// The table's "accepted" cell: "[10, 20000] Hz; <= rates.control".
  [[nodiscard]] std::string accepted() const;
};

namespace keys {
using cfg::closed;
using cfg::kInf;
using cfg::positive;
constexpr cfg::Range kAtLeast0{0, kInf, false, false, {}};
constexpr double kTwoPi = 2 * std::numbers::pi;

constexpr ScenarioKey num(std::string_view k, std::string_view meaning, cfg::Range r,
                          std::string_view also = {}) {
  return {k, meaning, r, true, false, also};
}
constexpr ScenarioKey whole(std::string_view k, std::string_view meaning, cfg::Range r,
                            std::string_view also = {}) {
  return {k, meaning, r, true, true, also};
}
constexpr ScenarioKey other(std::string_view k, std::string_view meaning, std::string_view also) {
  return {k, meaning, {}, false, false, also};
}

// The rates' lower limits are physical, not a matter of the default gains (which need about
// 200 Hz of control):
// - control and sensor >= 10 Hz: the safety filter acts once a cycle, on the newest force; at
//   10 Hz a tool at the 2 m/s speed limit moves 0.2 m between two looks. Slower is no
//   controller at all (and 1e-4 Hz made one cycle simulate 1e4 s).
// - joystick and interpolator >= 1 Hz: an operator's hand moves at a few Hz; a reader slower
//   than 1 Hz holds a deflection for longer than a second, and the script's times lose meaning.
// - physics >= 200 Hz: the power-up brakes are critically damped at 60 rad/s; at 100 Hz steps
//   they no longer hold the start pose (measured), at 200 Hz they do.
inline constexpr std::array kScenarioKeys = {
    num("duration", "s of simulated time", positive(3600, "s"),
        "at most 1e7 control cycles (duration x rates.control)"),
    whole("seed", "sensor-noise seed: same file and seed give byte-identical log.csv",
          closed(0, 9.007199254740992e15)),
    num("rates.control", "Hz, control cycle (the paper: 300)", closed(10, 20000, "Hz")),
    num("rates.sensor", "Hz, strain-gauge sets on the sensor's own clock (Lord: 416)",
        closed(10, 20000, "Hz")),
    num("rates.joystick", "Hz, the reader process (the paper: about 30)", closed(1, 20000, "Hz"),
        "<= rates.control"),
    num("rates.interpolator", "Hz, interpolator and hybrid switch (the paper: 150)",
        closed(1, 20000, "Hz"), "<= rates.control"),
    num("rates.physics", "Hz, simulator steps", closed(200, 200000, "Hz"),
        ">= rates.control and <= 1000 x rates.control"),
    other("arm.model", "URDF of a serial arm (1 to 7 revolute joints) with a sensor frame",
          "an existing URDF file"),
    num("arm.q0",
        "rad, start joint angles (default: the DD Arm II's pose on six joints, zeros otherwise)",
        closed(-kTwoPi, kTwoPi, "rad"), "one per joint"),
    other("arm.sensor_frame", "URDF link of the force sensor (ft_sensor)",
          "a link after the last moving joint"),
    other("arm.tool_frame", "URDF link of the tool point (tool_tip)",
          "a link after the sensor frame"),
    num("arm.tip_radius",
        "m, radius of the contact tip forcelab adds at the tool frame when the URDF has no sphere "
        "there (default 0.01)",
        positive(0.1, "m")),
    num("actuator.torque_scale", "delivered / commanded joint torque (actuator inaccuracy)",
        positive(2)),
    num("actuator.torque_limit",
        "N m per joint (default: the URDF's effort); the to320s check and the motors' saturation",
        positive(1e5, "N m"), "one number or one per joint"),
    num("actuator.friction", "N m, Coulomb friction per joint", closed(0, 1e4, "N m"),
        "one number or one per joint"),
    num("actuator.viscous", "N m s/rad, viscous friction per joint", closed(0, 1e4, "N m s/rad"),
        "one number or one per joint"),
    num("sensor.noise", "N, force noise std dev", closed(0, 1e4, "N")),
    whole("sensor.drop", "ignore one of every `drop` sets, as the paper did (0: none)",
          closed(0, 1e6), "not 1 (that would ignore every set)"),
    num("sensor.torque_noise_arm", "m: torque noise std dev = noise x this", closed(0, 10, "m")),
    whole("sensor.resolver_bits", "joint resolver resolution (the paper: 16)", closed(8, 32)),
    other("surface.type", "`table` (top face, task +z = down) or `wall` (task +z = +x world)",
          "table or wall"),
    num("surface.stiffness", "N/m (compliant contact: penetration = F / k)",
        closed(1e2, 1e7, "N/m")),
    num("surface.damping", "N s/m", closed(0, 1e6, "N s/m")),
    num("surface.friction", "Coulomb coefficient", closed(0, 10)),
    num("surface.position", "m, world: centre of the contact face", closed(-10, 10, "m"),
        "3 numbers"),
    num("surface.size", "m, box extents (x, y, thickness)", positive(10, "m"), "3 numbers"),
    num("teleop.max_speed", "m/s of tool speed at full deflection", closed(0, 10, "m/s")),
    num("teleop.max_turn", "rad/s of tool turn rate at full deflection", closed(0, 50, "rad/s")),
    num("teleop.max_force", "N of force at full deflection", closed(0, 1e4, "N")),
    num("teleop.max_torque", "N m of torque at full deflection", closed(0, 1e3, "N m")),
    whole("filters.velocity_window",
          "n of eq. 27 per joint (default: velocity_window_s in cycles of rates.control)",
          closed(1, 2000, "cycles"), "one number or one per joint; not with velocity_window_s"),
    num("filters.velocity_window_s",
        "s, eq. 27's window per joint as a time, n = round(s x rates.control) (at least 1); "
        "default 16.7 ms on joints 1-3 and 10 ms on the others (the paper's 5 and 3 cycles at "
        "300 Hz)",
        positive(0.1, "s"), "one number or one per joint; not with velocity_window"),
    num("filters.force_cutoff", "a of eq. 5/6 (the pole of Filter_Forc)", positive(1e5, "rad/s")),
    other("controller.type", "the strategy (`forcelab --list-controllers`)", "a registered name"),
    other("controller.gains", "the strategy's gains, {NAME: value}",
          "each gain's range (`forcelab --list-controllers`)"),
    other("hybrid.force_axes", "task axes that may switch to force control",
          "a list of x y z rx ry rz, each once"),
    num("hybrid.to_force", "N, position -> force threshold (the paper: 2)", closed(0, 1e4, "N"),
        "> from_force"),
    num("hybrid.from_force", "N, force -> position threshold (the paper: 1)", closed(0, 1e4, "N")),
    whole("hybrid.release_ticks",
          "consecutive 150 Hz ticks below from_force before force -> position (1: the paper's "
          "single-sample rule; default 3)",
          closed(1, 1000, "interpolator ticks")),
    other("hybrid.switching", "`unidirectional` switches only ever to force",
          "bidirectional or unidirectional"),
    num("safety.max_force", "N, measured contact-force norm that stops the run",
        positive(1e5, "N")),
    num("safety.max_speed", "m/s, tool speed that stops the run", positive(100, "m/s")),
    num("safety.max_turn",
        "rad/s, tool angular speed that stops the run (default 10; 0: not watched)",
        closed(0, 1000, "rad/s")),
    num("safety.joint_speed",
        "rad/s per joint, an eq. 27 joint speed that stops the run (default: the URDF's velocity "
        "limits; 0: not watched)",
        closed(0, 1000, "rad/s"), "one number or one per joint"),
    num("safety.torque_rate", "N m/s, per-joint torque rate limit", positive(1e9, "N m/s")),
    whole("safety.overrun_limit",
          "consecutive real-time overruns that stop the run (default: 33 ms of them, 10 at 300 Hz, "
          "in cycles of rates.control)",
          closed(1, 1e6)),
    num("log.memory_mb", "MiB, the desktop session's log ring (it keeps the newest rows)",
        closed(1, 65536, "MiB")),
    num("input[i].t", "s, the entry holds until the next one", closed(0, 3600, "s"), "sorted by t"),
    num("input[i].axes", "deflections of x y z rx ry rz, after dead zone and mapping",
        closed(-1, 1), "6 numbers"),
    num("events[i].t", "s, when the event applies", kAtLeast0, "<= duration, sorted by t"),
    other("events[i].controller", "switch strategy: {type, gains}", "type required"),
    other("events[i].gains", "gains of the strategy running at t", "as controller.gains"),
    other("events[i].bidirectional", "hybrid switching direction from t", "true or false"),
    num("events[i].thresholds", "N, hybrid [to_force, from_force] from t", closed(0, 1e4, "N"),
        "2 numbers, to_force > from_force"),
    other("events[i].zero_sensor", "re-zero the force sensor bias at t", "true or false"),
    other("events[i].safety_stop", "a safety stop at t (operator: as the stop button)",
          "operator or watchdog"),
    other("events[i].clear_stop", "the operator clears a safety stop at t", "true or false"),
    other("events[i].sensor_fault",
          "the simulated force sensor stops producing sets (true) or works again (false)",
          "true or false"),
    other("events[i].resolver_fault", "the simulated resolvers freeze (true) or work again (false)",
          "true or false"),
    // expect: the checks the run must pass (app/config/expectations.hpp; README "Scenarios as
    // tests"). One kind key per entry: metric, signal, count or safety_stop.
    other("expect[i].metric", "a metric of the run on a force axis (README \"Metrics\")",
          "peak_force overshoot settle_time steady_error ringing_rms contact_losses "
          "first_contact"),
    other("expect[i].signal", "a statistic of a log column over a window",
          "RefForc MezForc Filter_Forc Fdot MezXVel MezP SHybrid TrueForc contact Tau RefP"),
    other("expect[i].count", "how many times something happened in the run (or the window)",
          "switches gain_changes mode_switches safety_stops contacts contact_losses"),
    other("expect[i].safety_stop",
          "the safety stop: none in the window, or one with this reason (any: whichever)",
          "none, any or a stop's name (README \"Safety filter\")"),
    other("expect[i].axis",
          "task axis of the metric or column (a metric's default: the first of hybrid.force_axes)",
          "x y z rx ry rz; a metric's: one of hybrid.force_axes"),
    whole("expect[i].joint", "joint of a per-joint column (Tau)", closed(0, 6),
          "below the arm's joint count"),
    other("expect[i].stat", "statistic of the column over the window",
          "mean min max rms std final"),
    other("expect[i].from", "s, start of the window (default: the run's start, or the event)",
          "a number, end or end-X; inside [0, duration]"),
    other("expect[i].to", "s, end of the window (default: the run's end)",
          "a number, end or end-X; after from, inside [0, duration]"),
    num("expect[i].last", "s, the window is the run's last this many seconds", positive(3600, "s"),
        "<= duration; not with from or to"),
    other("expect[i].after", "the window's numbers are offsets (s) from this event's row",
          "switch gains mode_switch safety_stop contact contact_loss"),
    whole("expect[i].index", "which occurrence of the event (0: the first)", closed(0, 1e6),
          "a switch or gain change the scenario's events hold"),
    num("expect[i].min", "the lowest value that passes", cfg::Range{}),
    num("expect[i].max", "the highest value that passes", cfg::Range{}, ">= min"),
    num("expect[i].near", "the value expected, within tol", cfg::Range{},
        "with tol; not with min or max"),
    num("expect[i].tol", "how far from near still passes", kAtLeast0, "with near"),
    whole("expect[i].equal", "the count expected (count only)", closed(0, 1e9)),
};

/// The key's entry; a key that is not in the table does not compile.
consteval const ScenarioKey& key(std::string_view k) {
  for (const auto& e : kScenarioKeys)
    if (e.key == k) return e;
  throw "a scenario key missing from kScenarioKeys";
}
/// The key's interval; a key that is not a number does not compile.
consteval cfg::Range range(std::string_view k) {
  const ScenarioKey& e = key(k);
  if (!e.numeric) throw "a scenario key that is not a number";
  return e.range;
}
}  // namespace keys

/// The table in Markdown (key, meaning, accepted), as README's "Scenario files" shows it.
std::string scenarioKeyTable();

}  // namespace forcelab::app
