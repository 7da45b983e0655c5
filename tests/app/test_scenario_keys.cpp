// The key table (app/config/scenario_keys.cpp) is the one loop: every key it holds is read,
// written by the session writer's YAML (scenarioYaml), read back the same, compared, and takes a
// --set override, with nothing written per key outside the table. These tests go over the table
// itself, so a key added to it is covered without a line here (a key that is neither a number nor
// listed in kOtherKeys below fails EveryKeyIsReadWrittenComparedAndOverridden until it is).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/config/scenario.hpp"
#include "app/config/scenario_keys.hpp"
#include "app/config/yaml_load.hpp"
#include "app/runtime/simulation.hpp"
#include "common/run_forcelab.hpp"

namespace {

namespace app = forcelab::app;
namespace fs = std::filesystem;
namespace ft = forcelab::testing;

app::Scenario parsed(const std::string& text, const std::string& path,
                     const std::vector<std::string>& sets = {}) {
  app::ParseOptions opt;
  for (const auto& a : sets) {
    app::Override ov;
    app::ConfigError e;
    EXPECT_TRUE(app::parseOverride(a, ov, e)) << e.str();
    opt.overrides.push_back(ov);
  }
  app::ScenarioError err;
  auto s = app::parseScenarioText(text, path, ft::assetDir(), err, opt);
  EXPECT_TRUE(s) << err.str() << "\n" << text.substr(0, 2000);
  return s ? *s : app::Scenario{};
}

/// Written and read back (as the same file), the scenario is the same, key by key; and written
/// again it is the same text.
void expectRoundTrip(const app::Scenario& s, const std::string& what) {
  const std::string text = app::scenarioYaml(s, "written by a test");
  const app::Scenario back = parsed(text, s.file);
  std::string diff;
  EXPECT_TRUE(app::sameScenario(s, back, &diff)) << what << ": " << diff << "\n" << text;
  EXPECT_EQ(app::scenarioYaml(back, "written by a test"), text) << what;
}

TEST(ScenarioKeys, TheDefaultAndEveryShippedScenarioReadBackEqualFromTheWriter) {
  const std::string dir = ft::assetDir() + "/scenarios";
  expectRoundTrip(parsed("", dir + "/empty.yaml"), "the default scenario");
  int n = 0;
  for (const std::string sub : {"/scenarios", "/scenarios/panda", "/sessions"}) {
    for (const auto& e : fs::directory_iterator(ft::assetDir() + sub)) {
      if (e.path().extension() != ".yaml") continue;
      const std::string text = ft::readText(e.path().string());
      expectRoundTrip(parsed(text, e.path().string()), e.path().string());
      ++n;
    }
  }
  EXPECT_GE(n, 25);
}

// Keys from the other branches are rows like every other: the velocity window as a time (issue
// 20) and the expectations (issue 16) are written, read back the same and written again the same.
TEST(ScenarioKeys, TheWindowAsATimeAndTheExpectationsAreRowsTheWriterWrites) {
  const std::string path = ft::assetDir() + "/scenarios/rates.yaml";
  const app::Scenario t =
      parsed("rates: {control: 1000}\nfilters: {velocity_window_s: 0.02}\n", path);
  EXPECT_EQ(t.filters.velocity_window[0], 20);
  const std::string text = app::scenarioYaml(t, "");
  EXPECT_NE(text.find("velocity_window_s"), std::string::npos) << text;
  // The cycles are not written beside the time (the reader takes one of the two).
  EXPECT_EQ(text.find("velocity_window:"), std::string::npos) << text;
  expectRoundTrip(t, "a window as a time");
  const app::Scenario e = parsed(
      "expect:\n  - {metric: steady_error, axis: z, min: -0.5, max: 0.5}\n"
      "  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.4}\n"
      "  - {count: contact_losses, max: 0}\n  - {safety_stop: none}\n",
      path);
  ASSERT_EQ(e.expect.size(), 4U);
  const std::string etext = app::scenarioYaml(e, "");
  EXPECT_NE(etext.find("expect:"), std::string::npos) << etext;
  EXPECT_NE(etext.find("safety_stop: none"), std::string::npos) << etext;
  expectRoundTrip(e, "four expectations");
}

// The writer counts the YAML nodes it writes as the reader counts them, so its check against
// kMaxScenarioNodes is the reader's: a text of N nodes reads with a bound of N, not of N - 1.
TEST(ScenarioKeys, TheWriterCountsNodesAsTheReaderDoes) {
  for (const std::string name : {"default.yaml", "impact.yaml", "panda/default.yaml"}) {
    const std::string path = ft::assetDir() + "/scenarios/" + name;
    if (!fs::exists(path)) continue;
    std::size_t nodes = 0;
    const std::string text = app::scenarioYaml(parsed(ft::readText(path), path), "c", &nodes);
    app::YamlLimits lim;
    lim.max_nodes = nodes;
    app::ConfigError err;
    EXPECT_TRUE(app::loadYamlText(text, path, lim, err)) << name << ": " << err.str();
    lim.max_nodes = nodes - 1;
    EXPECT_FALSE(app::loadYamlText(text, path, lim, err)) << name;
    EXPECT_NE(err.message.find("YAML nodes"), std::string::npos) << err.str();
  }
}

/// A scenario that sets an input entry and an event with every action, so every entry key has a
/// value to change.
const std::string kBase =
    "input:\n  - {t: 0, axes: [0, 0, 0.25, 0, 0, 0]}\n"
    "events:\n"
    "  - {t: 1, controller: {type: impact, gains: {Kfp: -0.4}}, gains: {Kfi: 20},\n"
    "     bidirectional: true, thresholds: [3, 1], zero_sensor: true, safety_stop: operator,\n"
    "     clear_stop: true, sensor_fault: false, resolver_fault: false}\n";

/// The keys that are not numbers, each with an override that changes it on kBase.
const std::map<std::string, std::string> kOtherKeys = {
    {"arm.model", "arm.model=arms/ddarm2.urdf"},
    {"arm.sensor_frame", "arm.sensor_frame=ft_sensor"},
    {"arm.tool_frame", "arm.tool_frame=tool_tip"},
    {"surface.type", "surface.type=wall"},
    {"controller.type", "controller.type=pi"},
    {"controller.gains", "controller.gains={Kfi: 7}"},
    {"hybrid.force_axes", "hybrid.force_axes=[x, z]"},
    {"hybrid.switching", "hybrid.switching=unidirectional"},
    {"events[i].controller", "events[0].controller={type: pi}"},
    {"events[i].gains", "events[0].gains={Kfi: 21}"},
    {"events[i].bidirectional", "events[0].bidirectional=false"},
    {"events[i].zero_sensor", "events[0].zero_sensor=false"},
    {"events[i].safety_stop", "events[0].safety_stop=watchdog"},
    {"events[i].clear_stop", "events[0].clear_stop=false"},
    {"events[i].sensor_fault", "events[0].sensor_fault=true"},
    {"events[i].resolver_fault", "events[0].resolver_fault=true"},
};

std::string numberText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// An override that changes number key `k` on `base`: its present value (the first of a list,
/// which a --set index fills from the default) nudged within its interval.
std::string nudge(const app::keys::KeyInfo& k, const app::Scenario& base) {
  std::string key = k.key;
  for (std::size_t at; (at = key.find("[i]")) != std::string::npos;) key.replace(at, 3, "[0]");
  std::string why;
  double v = 0;
  if (auto list = app::scenarioListOf(base, key, why); list && list->size() > 0) {
    v = std::stod((*list)[0].Scalar());
    key += "[0]";
  } else {
    app::ConfigError err;
    const auto root = app::loadYamlText(app::scenarioYaml(base, ""), "base", 16, err);
    EXPECT_TRUE(root) << err.str();
    YAML::Node n = *root;
    std::string path = key;
    std::size_t pos = 0;
    while (true) {  // e.g. events[0].t, rates.control
      const std::size_t dot = path.find('.', pos);
      std::string seg = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
      const std::size_t br = seg.find('[');
      if (br != std::string::npos) {
        n.reset(n[seg.substr(0, br)][std::stoul(seg.substr(br + 1))]);
      } else {
        n.reset(n[seg]);
      }
      if (dot == std::string::npos) break;
      pos = dot + 1;
    }
    v = std::stod(n.Scalar());
  }
  double w = 0;
  if (k.integer) {
    w = v + 1 <= k.range.hi ? v + 1 : v - 1;
    return key + "=" + std::to_string(std::llround(w));
  }
  w = v != 0 ? v * 1.01 : 0.01 * std::min(1.0, std::isfinite(k.range.hi) ? k.range.hi : 1.0);
  if (!k.range.contains(w)) w = v * 0.99;
  return key + "=" + numberText(w);
}

// Every key of the table: an override changes it (read through the table, by --set), the
// comparison sees the change at that key, and the writer writes it (read back, the same).
TEST(ScenarioKeys, EveryKeyIsReadWrittenComparedAndOverridden) {
  const std::string path = ft::assetDir() + "/scenarios/keys.yaml";
  const app::Scenario base = parsed(kBase, path);
  expectRoundTrip(base, "the base");
  int covered = 0;
  int expect_keys = 0;
  for (const app::keys::KeyInfo& k : app::scenarioKeys()) {
    // The expectations are one row whose entries keep their own grammar (their fields are
    // checked by the Expectations tests; written and read back by
    // TheWindowAsATimeAndTheExpectationsAreRowsTheWriterWrites).
    if (k.key.rfind("expect[i].", 0) == 0) {
      ++expect_keys;
      continue;
    }
    std::string set;
    if (const auto it = kOtherKeys.find(k.key); it != kOtherKeys.end()) {
      set = it->second;
    } else {
      ASSERT_TRUE(k.numeric) << k.key << ": a key that is not a number needs a case in kOtherKeys";
      set = nudge(k, base);
    }
    const app::Scenario changed = parsed(kBase, path, {set});
    std::string diff;
    EXPECT_FALSE(app::sameScenario(base, changed, &diff)) << set << " changed nothing";
    std::string key = k.key;
    for (std::size_t at; (at = key.find("[i]")) != std::string::npos;) key.replace(at, 3, "[0]");
    EXPECT_EQ(diff.rfind(key, 0), 0u) << set << ": the first difference is " << diff;
    expectRoundTrip(changed, set);
    ++covered;
  }
  EXPECT_EQ(covered + expect_keys, static_cast<int>(app::scenarioKeys().size()));
  EXPECT_EQ(expect_keys, 17);
  EXPECT_GE(covered, 55);
}

// An index into a per-joint key the file leaves out fills the whole list from its default:
// safety.joint_speed from the URDF's velocity limits (the table's fallback for that key).
TEST(ScenarioKeys, AnIndexIntoAPerJointKeyFillsItFromItsDefault) {
  const std::string path = ft::assetDir() + "/scenarios/keys.yaml";
  const app::Scenario s = parsed("", path, {"safety.joint_speed[1]=0.5"});
  ASSERT_EQ(s.safety.limits.joint_speed.size(), 6);
  EXPECT_EQ(s.safety.limits.joint_speed[1], 0.5);
  EXPECT_EQ(s.safety.limits.joint_speed[0], s.arm.desc->joints[0].velocity);
  EXPECT_EQ(s.safety.limits.joint_speed[5], s.arm.desc->joints[5].velocity);
}

// A key is its row: safety.hold_omega and safety.unload_force are rows in the table (their member
// and their consumer were control::SafetyLimits' already), and they reach the control stack's
// hold: kp = w^2 I_j and kd = 2 w I_j on the same start pose, and the unload's force.
TEST(ScenarioKeys, AKeyIsItsRowTheHoldOmegaReachesTheHold) {
  const std::string path = ft::assetDir() + "/scenarios/keys.yaml";
  std::string e;
  auto usual_made = app::Simulation::create(parsed("", path));
  e = usual_made ? std::string() : usual_made.error();
  std::unique_ptr<app::Simulation> usual = usual_made ? std::move(*usual_made) : nullptr;
  ASSERT_TRUE(usual) << e;
  auto stiff_made = app::Simulation::create(
      parsed("", path, {"safety.hold_omega=40", "safety.unload_force=3.5"}));
  e = stiff_made ? std::string() : stiff_made.error();
  std::unique_ptr<app::Simulation> stiff = stiff_made ? std::move(*stiff_made) : nullptr;
  ASSERT_TRUE(stiff) << e;
  const auto& a = usual->stack().hold();
  const auto& b = stiff->stack().hold();
  EXPECT_EQ(b.config().omega, 40);
  EXPECT_EQ(b.config().unload_force, 3.5);
  EXPECT_EQ(a.config().unload_force, 2);
  for (int j = 0; j < 6; ++j) {
    // The same inertias: only w differs, so the ratios are 4 and 2 to rounding (1e-12).
    EXPECT_NEAR(b.kp()[j] / a.kp()[j], 4.0, 1e-12) << j;
    EXPECT_NEAR(b.kd()[j] / a.kd()[j], 2.0, 1e-12) << j;
  }
}

}  // namespace
