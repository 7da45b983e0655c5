// --set KEY=VALUE: overrides of scenario keys, applied to the YAML tree before the parser reads it
// (app/config/overrides.hpp). Valid overrides, every error family with the key it names, the
// replay rule for controller.type, and through the real program an override that equals editing
// the file (identical log.csv bytes).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/config/scenario.hpp"
#include "common/run_forcelab.hpp"
#include "control/strategies/strategy.hpp"

namespace {

namespace ft = forcelab::testing;
using forcelab::app::ConfigError;
using forcelab::app::Override;
using forcelab::app::ParseOptions;
using forcelab::app::parseOverride;
using forcelab::app::parseScenarioText;
using forcelab::app::Scenario;
using forcelab::app::ScenarioError;

const std::string kAssets = FORCELAB_ASSET_DIR;

ParseOptions opts(const std::vector<std::string>& sets, bool keep_events = false) {
  ParseOptions o;
  o.keep_events = keep_events;
  for (const auto& a : sets) {
    Override ov;
    ConfigError e;
    EXPECT_TRUE(parseOverride(a, ov, e)) << e.str();
    o.overrides.push_back(ov);
  }
  return o;
}

std::optional<Scenario> parse(const std::string& text, const std::vector<std::string>& sets,
                              ScenarioError& err, bool keep_events = false) {
  return parseScenarioText(text, kAssets + "/scenarios/override_test.yaml", kAssets, err,
                           opts(sets, keep_events));
}

Scenario ok(const std::string& text, const std::vector<std::string>& sets,
            bool keep_events = false) {
  ScenarioError err;
  auto s = parse(text, sets, err, keep_events);
  EXPECT_TRUE(s) << err.str();
  return s ? *s : Scenario{};
}

/// An override that must fail: the message is one line, names the override and the key.
ScenarioError bad(const std::string& text, const std::vector<std::string>& sets,
                  const std::string& key, const std::string& what) {
  ScenarioError err;
  const auto s = parse(text, sets, err);
  EXPECT_FALSE(s) << "accepted " << sets.back();
  const std::string m = err.str();
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_EQ(err.key, key) << m;
  EXPECT_EQ(m.rfind("--set " + sets.back() + ": key '" + key + "': found ", 0), 0u) << m;
  EXPECT_NE(m.find("; allowed "), std::string::npos) << m;
  EXPECT_NE(m.find(what), std::string::npos) << m;
  return err;
}

const std::string kBase =
    "controller: {type: integral, gains: {Kfi: 8}}\n"
    "surface: {stiffness: 1.0e4}\n";

double gain(const Scenario& s, const std::string& name, int i) {
  return s.controller.gains.at(name)[i];
}

TEST(Overrides, ScalarKeysListsAndNewKeys) {
  const Scenario s =
      ok(kBase, {"surface.stiffness=1e5", "surface.damping=5", "safety.max_force=80",
                 "duration=1.5", "arm.q0=[0, -0.3, 1.2, 0, 0.7, 0]", "hybrid.force_axes=[z, x]"});
  EXPECT_EQ(s.surface.stiffness, 1e5);
  EXPECT_EQ(s.surface.damping, 5);           // a key the file does not have
  EXPECT_EQ(s.safety.limits.max_force, 80);  // a section the file does not have
  EXPECT_EQ(s.duration, 1.5);
  EXPECT_EQ(s.arm.q0[2], 1.2);
  EXPECT_TRUE(s.hybrid.force_axes[0]);
  EXPECT_TRUE(s.hybrid.force_axes[2]);
}

TEST(Overrides, IndexIntoAListTheFileHas) {
  const Scenario s = ok("arm: {q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}\n", {"arm.q0[3]=0.1"});
  EXPECT_EQ(s.arm.q0[3], 0.1);
  EXPECT_EQ(s.arm.q0[1], -0.3688);
  EXPECT_EQ(s.arm.q0[4], 0.7486);
}

TEST(Overrides, IndexIntoADefaultListFillsTheRestFromTheDefault) {
  // The file sets no Kv: Kv[2] = 150 and the other axes keep integral's defaults.
  const auto* info = forcelab::control::findStrategy("integral");
  ASSERT_NE(info, nullptr);
  const auto def = forcelab::control::defaultValue(
      info->params[static_cast<std::size_t>(forcelab::control::paramIndex(*info, "Kv"))], 6);
  const Scenario s = ok(kBase, {"controller.gains.Kv[2]=150"});
  for (int i = 0; i < 6; ++i) EXPECT_EQ(gain(s, "Kv", i), i == 2 ? 150 : def[i]) << i;
  EXPECT_EQ(gain(s, "Kfi", 0), 8);  // the file's other gains stay

  // q0 defaults to the DD Arm II's start pose; an index changes one joint.
  const Scenario q = ok("", {"arm.q0[3]=0.1"});
  EXPECT_EQ(q.arm.q0[3], 0.1);
  EXPECT_EQ(q.arm.q0[2], forcelab::app::ddArmQ0()[2]);

  // Per-joint lists: torque_limit from the URDF's efforts, friction from 0.
  const Scenario t = ok("", {"actuator.torque_limit[0]=250", "actuator.friction[5]=0.2",
                             "filters.velocity_window[1]=9", "surface.position[2]=0.25"});
  EXPECT_EQ(t.actuator.torque_limit[0], 250);
  EXPECT_EQ(t.actuator.torque_limit[1], t.arm.desc->joints[1].effort);
  EXPECT_EQ(t.actuator.coulomb[5], 0.2);
  EXPECT_EQ(t.actuator.coulomb[0], 0);
  EXPECT_EQ(t.filters.velocity_window[1], 9);
  EXPECT_EQ(t.filters.velocity_window[0], 5);
  EXPECT_EQ(t.surface.position[2], 0.25);
  EXPECT_EQ(t.surface.position[0], 0.9);
}

TEST(Overrides, IndexIntoAScalarFollowsTheScalarRule) {
  // "Kv: 10" is 10 N s/m on x, y, z and the rotational defaults; Kv[2] then changes z only.
  const Scenario s =
      ok("controller: {type: integral, gains: {Kv: 10}}\n", {"controller.gains.Kv[2]=150"});
  EXPECT_EQ(gain(s, "Kv", 0), 10);
  EXPECT_EQ(gain(s, "Kv", 1), 10);
  EXPECT_EQ(gain(s, "Kv", 2), 150);
  EXPECT_EQ(gain(s, "Kv", 3), 1);  // rotational default, N m s/rad
  EXPECT_EQ(gain(s, "Kv", 5), 0.1);
  // A per-joint scalar fills every joint.
  const Scenario f = ok("actuator: {friction: 0.5}\n", {"actuator.friction[1]=0"});
  EXPECT_EQ(f.actuator.coulomb[0], 0.5);
  EXPECT_EQ(f.actuator.coulomb[1], 0);
}

TEST(Overrides, EventKeys) {
  const std::string text = kBase +
                           "events:\n"
                           "  - {t: 1.0, gains: {Kfi: 9}}\n"
                           "  - {t: 2.0, controller: {type: impact, gains: {Kfp: -0.4}}}\n";
  const Scenario s = ok(
      text, {"events[0].gains.Kfi=12", "events[1].controller.gains.Kv[2]=300", "events[1].t=2.5"});
  EXPECT_EQ(s.events[0].gains.at("Kfi")[0], 12);
  EXPECT_EQ(s.events[1].controller->gains.at("Kv")[2], 300);
  EXPECT_EQ(s.events[1].t, 2.5);
  EXPECT_TRUE(ok(text, {"events="}).events.empty());  // an empty value is null: no events
}

TEST(Overrides, ErrorFamilies) {
  ConfigError e;
  Override ov;
  // Syntax of the argument itself.
  EXPECT_FALSE(parseOverride("surface.stiffness", ov, e));
  EXPECT_EQ(e.str(),
            "--set surface.stiffness: found no '='; allowed KEY=VALUE with KEY a dotted "
            "scenario key with list indices, such as surface.stiffness or "
            "controller.gains.Kv[2]");
  for (const char* k : {"a..b=1", "Kv[x]=1", "Kv[2=1", ".a=1", "a.=1", "a b=1", "=1"}) {
    EXPECT_FALSE(parseOverride(k, ov, e)) << k;
    EXPECT_NE(e.str().find("malformed key"), std::string::npos) << e.str();
  }
  // The value's YAML.
  bad(kBase, {"surface.stiffness=[1,"}, "surface.stiffness", "malformed YAML");
  // What the parser says about the key, named after the override.
  bad(kBase, {"surface.stifness=1"}, "surface.stifness", "unknown key");
  bad(kBase, {"surfac.stiffness=1"}, "surfac", "unknown key");
  bad(kBase, {"surface.stiffness=5"}, "surface.stiffness", "[100, 1e+07] N/m");
  bad(kBase, {"surface.stiffness=stiff"}, "surface.stiffness", "found stiff");
  bad(kBase, {"controller.type=nonsense"}, "controller.type", "one of proportional");
  bad(kBase, {"controller.gains.Kfq=1"}, "controller.gains.Kfq", "does not have");
  bad(kBase, {"controller.gains.Kv[2]=-1"}, "controller.gains.Kv[2]", "[0, 5000]");
  bad(kBase, {"arm.q0=[1, 2]"}, "arm.q0", "a list of 6 numbers");
  // Indices.
  bad(kBase, {"arm.q0[6]=0"}, "arm.q0[6]", "beyond a list of 6");
  bad(kBase, {"controller.gains.Kv[6]=1"}, "controller.gains.Kv[6]", "beyond a list of 6");
  bad(kBase, {"surface.stiffness[0]=1"}, "surface.stiffness", "not a list");
  bad(kBase, {"duration[1]=2"}, "duration", "not a list");
  bad("controller: {type: impact}\n", {"controller.gains.t_impact[0]=0.1"},
      "controller.gains.t_impact", "one number");
  bad(kBase, {"events[0].t=1"}, "events", "needs a list");
  bad(kBase, {"surface[0]=1"}, "surface", "needs a list");
  // A key below a value that is not a map.
  bad(kBase, {"surface.stiffness.x=1"}, "surface.stiffness", "has no key 'x'");
}

TEST(Overrides, ErrorsAboutTheFileKeepTheirFileAndLine) {
  ScenarioError err;
  EXPECT_FALSE(parse("surface: {stiffness: 1}\n", {"surface.damping=3"}, err));
  EXPECT_EQ(err.key, "surface.stiffness");
  EXPECT_EQ(err.line, 1);
  EXPECT_EQ(err.file, kAssets + "/scenarios/override_test.yaml");
}

const std::string kSession =
    "controller: {type: integral, gains: {Kfi: 8, Kv: [60, 60, 250, 1, 1, 0.1]}}\n"
    "events:\n"
    "  - {t: 1.0, gains: {Kfi: 9}}\n"
    "  - {t: 1.5, gains: {Kfi: 10}, zero_sensor: true}\n"
    "  - {t: 2.0, controller: {type: impact, gains: {Kfp: -0.4}}}\n"
    "  - {t: 2.5, gains: {Kfp: -0.3}}\n";

TEST(Overrides, AnotherStrategyDropsTheOriginalTuning) {
  const Scenario s = ok(kSession, {"controller.type=impedance", "controller.gains.K[2]=800"});
  EXPECT_EQ(s.controller.type, "impedance");
  ASSERT_EQ(s.controller.gains.size(), 1u);  // the file's Kfi and Kv went, the override's K stays
  EXPECT_EQ(gain(s, "K", 2), 800);
  // The gain events before the first switch are gone (the second keeps its zero_sensor); the
  // switch to impact and what follows it stay.
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_EQ(s.events[0].t, 1.5);
  EXPECT_TRUE(s.events[0].zero_sensor);
  EXPECT_TRUE(s.events[0].gains.empty());
  EXPECT_EQ(s.events[1].controller->type, "impact");
  EXPECT_EQ(s.events[2].gains.at("Kfp")[0], -0.3);

  // --keep-events keeps them (pi has Kfi, so the original events are valid for it).
  const Scenario k = ok(kSession, {"controller.type=pi"}, /*keep_events=*/true);
  ASSERT_EQ(k.events.size(), 4u);
  EXPECT_EQ(k.events[0].gains.at("Kfi")[0], 9);
  EXPECT_TRUE(k.controller.gains.empty());  // the initial gains still belong to the original

  // Without it, an event gain of the original strategy that the new one lacks is not an error.
  ScenarioError err;
  EXPECT_TRUE(parse(kSession, {"controller.type=impedance"}, err)) << err.str();
  EXPECT_FALSE(parse(kSession, {"controller.type=impedance"}, err, /*keep_events=*/true));
  EXPECT_EQ(err.key, "events[0].gains.Kfi") << err.str();

  // The same type is no change: nothing is dropped.
  const Scenario same = ok(kSession, {"controller.type=integral"});
  EXPECT_EQ(same.events.size(), 4u);
  EXPECT_EQ(gain(same, "Kfi", 0), 8);
}

// ---- through the program ----------------------------------------------------------------------

TEST(Overrides, AnOverrideEqualsEditingTheFile) {
  ft::TempDir dir("forcelab-set");
  const std::string base = ft::scenarioText(
      "duration: 1.5\n"
      "surface: {stiffness: 1.0e4}\n"
      "controller: {type: integral}\n"
      "input:\n  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}\n");
  const std::string edited = ft::scenarioText(
      "duration: 1.5\n"
      "surface: {stiffness: 2.0e4, damping: 30}\n"
      "controller: {type: integral, gains: {Kv: [60, 60, 150, 1, 1, 0.1]}}\n"
      "input:\n  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}\n");
  ft::writeText(dir.file("base.yaml"), base);
  ft::writeText(dir.file("edited.yaml"), edited);
  const auto a = ft::runForcelab("--headless --scenario '" + dir.file("base.yaml") + "' --out '" +
                                 dir.file("a") +
                                 "' --set surface.stiffness=2.0e4 --set surface.damping=30 "
                                 "--set 'controller.gains.Kv[2]=150'");
  const auto b = ft::runForcelab("--headless --scenario '" + dir.file("edited.yaml") + "' --out '" +
                                 dir.file("b") + "'");
  const auto c = ft::runForcelab("--headless --scenario '" + dir.file("base.yaml") + "' --out '" +
                                 dir.file("c") + "'");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  ASSERT_EQ(c.status, 0) << c.err;
  const std::string la = ft::readText(dir.file("a/log.csv"));
  EXPECT_GT(la.size(), 1000u);
  EXPECT_TRUE(la == ft::readText(dir.file("b/log.csv"))) << "override and edit differ";
  EXPECT_FALSE(la == ft::readText(dir.file("c/log.csv"))) << "the override changed nothing";
}

TEST(Overrides, ProgramRejectsABadOverrideWithOneLineAndWritesNothing) {
  ft::TempDir dir("forcelab-set-bad");
  for (const std::string set :
       {"surface.stiffness=5", "arm.q0[9]=1", "nokey", "surface.stiffness[0]=1", "seed=-1"}) {
    const auto r = ft::runForcelab("--headless --scenario '" + ft::assetDir() +
                                   "/scenarios/default.yaml' --out '" + dir.file("o") +
                                   "' --set '" + set + "'");
    EXPECT_EQ(r.status, 2) << set;
    EXPECT_EQ(r.err.rfind("forcelab: --set " + set + ": ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o"))) << set;
  }
}

// Issue 21's minor cases: an index is decimal, so arm.q0[00] is arm.q0[0], and one key given twice
// is an error as in a file (it was two accepted overrides of one element); a long argument is
// quoted shortened (a 130 KB --set was echoed whole).
TEST(Overrides, AKeyIsGivenOnceWhateverItsIndexLooksLike) {
  Override a, b;
  ConfigError e;
  ASSERT_TRUE(parseOverride("arm.q0[0]=1", a, e)) << e.str();
  ASSERT_TRUE(parseOverride("arm.q0[00]=2", b, e)) << e.str();
  EXPECT_EQ(b.key, "arm.q0[0]");
  std::vector<Override> list;
  EXPECT_TRUE(forcelab::app::addOverride(list, a, e)) << e.str();
  EXPECT_FALSE(forcelab::app::addOverride(list, b, e));
  EXPECT_EQ(e.str(),
            "--set arm.q0[00]=2: key 'arm.q0[0]': found a second override of the key (also --set "
            "arm.q0[0]=1); allowed each key once");
  EXPECT_EQ(list.size(), 1u);
  for (const char* k : {"arm.q0[-1]=1", "arm.q0[+1]=1", "arm.q0[ 1]=1"}) {
    EXPECT_FALSE(parseOverride(k, a, e)) << k;
    EXPECT_NE(e.message.find("malformed key"), std::string::npos) << e.str();
  }
  // Through the program: exit 2, one line, nothing written.
  ft::TempDir dir("forcelab-set-twice");
  const auto r = ft::runForcelab("--headless --scenario '" + ft::assetDir() +
                                 "/scenarios/default.yaml' --out '" + dir.file("o") +
                                 "' --set 'arm.q0[0]=0.1' --set 'arm.q0[00]=0.2'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(
      r.err.rfind("forcelab: --set arm.q0[00]=0.2: key 'arm.q0[0]': found a second override", 0),
      0u)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
}

TEST(Overrides, ALongArgumentIsQuotedShortened) {
  const std::string value(130000, '1');
  ScenarioError err;
  EXPECT_FALSE(parse(kBase, {"surface.stiffness=" + value}, err));
  const std::string m = err.str();
  EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
  EXPECT_EQ(m.rfind("--set surface.stiffness=111", 0), 0u) << m.substr(0, 200);
  EXPECT_NE(m.find("...: key 'surface.stiffness': found "), std::string::npos) << m.substr(0, 400);
}

}  // namespace
