// README facts that are figures of the code, checked against the code (and the program): the
// scenario key table (printed by `forcelab --list-keys` from the parser's own table), the
// power-up's brake and bias times, the log's bytes a row and its memory check, the steps a cycle
// may run, and what scripts/test.sh runs where.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "app/config/scenario_keys.hpp"
#include "app/runtime/run_log.hpp"
#include "app/runtime/simulation.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
namespace app = forcelab::app;

namespace {

std::string readme() { return ft::readText(ft::sourceDir() + "/README.md"); }

/// The README's section `title` ("## Title" up to the next "## ").
std::string section(const std::string& text, const std::string& title) {
  const auto a = text.find("\n## " + title + "\n");
  if (a == std::string::npos) return {};
  const auto b = text.find("\n## ", a + 4);
  return text.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

TEST(Docs, ReadmeKeyTableIsWhatListKeysPrints) {
  const auto r = ft::runForcelab("--list-keys");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, app::scenarioKeyTable());
  const std::string text = section(readme(), "Scenario files");
  const std::string begin = "<!-- scenario keys: the output of forcelab --list-keys -->\n";
  const std::string end = "<!-- end of scenario keys -->";
  const auto a = text.find(begin);
  const auto b = text.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(text.substr(a + begin.size(), b - a - begin.size()), r.out)
      << "README's table differs from `forcelab --list-keys`: paste its output between the markers";
  // Every key of the contract's scenario is in the table.
  for (const char* k : {"duration",
                        "seed",
                        "rates.control",
                        "rates.sensor",
                        "rates.joystick",
                        "rates.interpolator",
                        "rates.physics",
                        "arm.model",
                        "arm.q0",
                        "actuator.torque_scale",
                        "actuator.torque_limit",
                        "actuator.friction",
                        "sensor.noise",
                        "sensor.drop",
                        "surface.stiffness",
                        "surface.damping",
                        "surface.friction",
                        "teleop.max_speed",
                        "teleop.max_turn",
                        "teleop.max_force",
                        "teleop.max_torque",
                        "filters.velocity_window",
                        "filters.force_cutoff",
                        "controller.type",
                        "controller.gains",
                        "hybrid.force_axes",
                        "hybrid.to_force",
                        "hybrid.from_force",
                        "hybrid.switching",
                        "input[i].t",
                        "input[i].axes",
                        "events[i].t",
                        "events[i].controller",
                        "events[i].gains"})
    EXPECT_NE(r.out.find(std::string("| `") + k + "` |"), std::string::npos) << k;
  // The old hand-written copy in scenario.hpp is gone.
  const std::string hpp = ft::readText(ft::sourceDir() + "/app/config/scenario.hpp");
  EXPECT_EQ(hpp.find("| rates.control"), std::string::npos);
}

TEST(Docs, ReadmeFiguresAreTheCodes) {
  const std::string text = readme();
  // The power-up (Simulation::powerUp).
  EXPECT_NE(text.find("joint brakes for " + fmt(app::kPowerUpBrakeS) + " s"), std::string::npos);
  EXPECT_NE(text.find("(averaged over the last " + fmt(app::kPowerUpBiasS) + " s)"),
            std::string::npos);
  // The log's row and its memory check.
  const std::string row = std::string("(") + std::to_string(app::RunLog::kRowBytes) + " B a row,";
  EXPECT_NE(text.find(row), std::string::npos) << row;
  EXPECT_EQ(app::kMaxLogMemoryFraction, 0.5);
  EXPECT_NE(text.find("a log larger than half of it is refused"), std::string::npos);
  // The steps one cycle may run.
  const std::string n = std::to_string(app::kMaxPhysicsStepsPerCycle);
  EXPECT_NE(text.find("runs at most " + n + " simulator steps (`rates.physics` <= " + n +
                      " x `rates.control`)"),
            std::string::npos);
}

/// The suites of a ctest -R/-E regex of scripts/test.sh: '^(A|B|C)' -> {A, B, C}.
std::vector<std::string> suitesOf(const std::string& script, const std::string& flag) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(script, m, std::regex(flag + " '\\^\\(([A-Za-z0-9|]+)\\)")))
      << flag;
  std::vector<std::string> out;
  std::stringstream ss(m.size() > 1 ? m[1].str() : "");
  std::string s;
  while (std::getline(ss, s, '|')) out.push_back(s);
  return out;
}

// README's "Tests and CI" says which suites run where; the script is the truth.
TEST(Docs, ReadmeSaysWhatTestShRunsWhere) {
  const std::string script = ft::readText(ft::sourceDir() + "/scripts/test.sh");
  const std::string ci = section(readme(), "Tests and CI");
  ASSERT_FALSE(ci.empty());
  const auto excluded = suitesOf(script, "-E");
  EXPECT_EQ(excluded.size(), 4u);
  const auto asan = ci.find("AddressSanitizer");
  const auto tsan = ci.find("ThreadSanitizer");
  ASSERT_NE(asan, std::string::npos);
  ASSERT_NE(tsan, std::string::npos);
  for (const auto& s : excluded) {
    const auto at = ci.find("`" + s + "`", asan);
    EXPECT_TRUE(at != std::string::npos && at < tsan) << s << " (excluded under ASan)";
  }
  // The files the sanitizer stage does not build (FORCELAB_LONG_TESTS=OFF), each named there.
  EXPECT_NE(script.find("-DFORCELAB_LONG_TESTS=OFF"), std::string::npos);
  const std::string cmake = ft::readText(ft::sourceDir() + "/tests/CMakeLists.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(set\(FORCELAB_LONG_TEST_FILES([^)]*)\))")));
  std::stringstream files(m[1].str());
  int named = 0;
  for (std::string f; files >> f; ++named) {
    const auto at = ci.find("`" + f + "`", asan);
    EXPECT_TRUE(at != std::string::npos && at < tsan) << f << " (not built under ASan)";
    EXPECT_TRUE(std::filesystem::exists(ft::sourceDir() + "/tests/" + f)) << f;
  }
  EXPECT_GE(named, 8);
  for (const auto& s : suitesOf(script, "-R"))
    EXPECT_NE(ci.find("`" + s + "`", tsan), std::string::npos) << s << " (run under TSan)";
  EXPECT_NE(ci.find("for 30 s (`FUZZ_SECONDS`)"), std::string::npos);
  EXPECT_NE(script.find("FUZZ_SECONDS=${FUZZ_SECONDS:-30}"), std::string::npos);
}

// docs/architecture.md is linked from the README's top, holds what a developer needs (the rooms,
// the threads, one cycle's data path, how to add a strategy, a key and a command), and every
// source path it names exists, so it cannot drift from the tree unnoticed.
TEST(Docs, ArchitectureIsLinkedFromTheTopAndNamesFilesThatExist) {
  const std::string r = readme();
  const auto link = r.find("(docs/architecture.md)");
  ASSERT_NE(link, std::string::npos);
  EXPECT_LT(link, r.find("\n## ")) << "linked before the README's first section";
  const std::string doc = ft::readText(ft::sourceDir() + "/docs/architecture.md");
  for (const char* title :
       {"## The rooms", "## The threads", "## One cycle: the data's path", "## How to add",
        "**Adding a strategy.**", "**Adding a scenario key.**", "Adding a command"})
    EXPECT_NE(doc.find(title), std::string::npos) << title;
  const std::regex path(
      R"(`((control|physics|ui|app|tests|assets|scripts)/[A-Za-z0-9_./]+\.(hpp|cpp|txt|md|yaml|sh))`)");
  int named = 0;
  for (std::sregex_iterator it(doc.begin(), doc.end(), path), end; it != end; ++it, ++named)
    EXPECT_TRUE(std::filesystem::exists(ft::sourceDir() + "/" + (*it)[1].str())) << (*it)[1];
  EXPECT_GE(named, 10);
}

}  // namespace
