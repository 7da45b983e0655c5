// The one YAML reader (app/config/yaml_load.hpp): yaml-cpp 0.7.0's LoadAll loops forever on input
// its parser cannot consume; forcelab parses one document itself, stops at the second or where
// the parser stops making progress, counts nodes with aliases expanded, and ends at once on a stop
// signal. Each hostile input of issue 21 is here, through the function and through the program.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/config/scenario.hpp"
#include "app/config/yaml_load.hpp"
#include "common/run_forcelab.hpp"

namespace {

namespace app = forcelab::app;
namespace ft = forcelab::testing;

/// The reproducers of issue 21 item 1: "\n,\n" (3 bytes), it and four spaces (7 bytes), and a
/// 96-byte file in the shape of falcosecurity/falco#3281's (a list entry whose multi-line plain
/// scalar runs into a quoted string at column 0). Under yaml-cpp's LoadAll each allocates until
/// memory runs out.
struct Hostile {
  const char* name;
  std::string text;
  int line;  // where the parser stops
};
std::vector<Hostile> hostile() {
  std::string falco =
      "- macro: m\n  condition:\n    (a in (-1, 1) and b in (\n\"/usr/local/bin/x.sh\",\n"
      "    \"-c r\"\n    )  )  \n";
  falco.resize(96, ' ');
  return {{"comma", "\n,\n", 2}, {"comma-and-spaces", "\n,\n    ", 2}, {"falco-3281", falco, 4}};
}

/// Nine nested levels of ten aliases over a list of ten `leaf`s: 1e9 nodes when expanded, from a
/// few hundred bytes.
std::string aliasBomb(const std::string& leaf) {
  std::string s = "[&a0 [" + leaf;
  for (int k = 1; k < 10; ++k) s += "," + leaf;
  s += "]";
  for (int i = 1; i < 9; ++i) {
    s += ",&a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) s += (k ? ",*a" : "*a") + std::to_string(i - 1);
    s += "]";
  }
  return s + "]";
}

TEST(YamlLoad, InputTheParserCannotConsumeIsOneErrorAtItsLine) {
  for (const Hostile& h : hostile()) {
    app::ConfigError err;
    EXPECT_FALSE(app::loadYamlText(h.text, "s.yaml", 16, err)) << h.name;
    EXPECT_EQ(err.line, h.line) << h.name << ": " << err.str();
    EXPECT_EQ(err.message.rfind("found malformed YAML (the parser stopped at line", 0), 0u)
        << err.str();
    EXPECT_EQ(err.str().find('\n'), std::string::npos) << err.str();
  }
  EXPECT_EQ(hostile()[1].text.size(), 7u);
  EXPECT_EQ(hostile()[2].text.size(), 96u);
}

TEST(YamlLoad, TheProgramExitsTwoWithOneLineOnEach) {
  ft::TempDir d;
  for (const Hostile& h : hostile()) {
    ft::writeText(d.file(std::string(h.name) + ".yaml"), h.text);
    const auto r =
        ft::runForcelab("--headless --scenario '" + d.file(std::string(h.name) + ".yaml") +
                        "' --out '" + d.file("out") + "'");
    EXPECT_EQ(r.status, 2) << h.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("forcelab: " + d.file(std::string(h.name) + ".yaml") + ":" +
                              std::to_string(h.line) + ": found malformed YAML",
                          0),
              0u)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("out"))) << h.name;
  }
}

TEST(YamlLoad, ASecondDocumentIsNamedAndNotRead) {
  app::ConfigError err;
  EXPECT_FALSE(app::loadYamlText("a: 1\n---\nb: [\n", "s.yaml", 16, err));
  EXPECT_NE(err.message.find("2 YAML documents"), std::string::npos) << err.str();
  EXPECT_EQ(err.line, 3);
  // After "...", a bare second document is one too; "..." alone ends the first.
  EXPECT_FALSE(app::loadYamlText("a: 1\n...\nb: 2\n", "s.yaml", 16, err));
  EXPECT_NE(err.message.find("2 YAML documents"), std::string::npos) << err.str();
  EXPECT_TRUE(app::loadYamlText("a: 1\n...\n", "s.yaml", 16, err)) << err.str();
  const auto empty = app::loadYamlText("# nothing\n", "s.yaml", 16, err);
  ASSERT_TRUE(empty) << err.str();
  EXPECT_TRUE(empty->IsNull());
}

TEST(YamlLoad, EveryNodeKeepsItsLine) {
  app::ConfigError err;
  const auto n = app::loadYamlText("a: 1\nb:\n  - x\n  - {c: [1, 2]}\n", "s.yaml", 16, err);
  ASSERT_TRUE(n) << err.str();
  EXPECT_EQ(app::cfg::lineOf((*n)["a"], 0), 1);
  EXPECT_EQ(app::cfg::lineOf((*n)["b"], 0), 3);  // the list starts at its first dash
  EXPECT_EQ(app::cfg::lineOf((*n)["b"][1]["c"][1], 0), 4);
  // A map keeps a repeated key (the readers report it), in the file's order.
  const auto twice = app::loadYamlText("a: 1\na: 2\n", "s.yaml", 16, err);
  ASSERT_TRUE(twice) << err.str();
  EXPECT_EQ(twice->size(), 2u);
  // Built in code: no line.
  EXPECT_EQ(app::cfg::lineOf(YAML::Node(3), 7), 7);
}

TEST(YamlLoad, AliasesWorkAndWeighWhatTheyExpandTo) {
  app::ConfigError err;
  const auto n = app::loadYamlText("g: &k [60, 60, 200]\nh: *k\n", "s.yaml", 16, err);
  ASSERT_TRUE(n) << err.str();
  EXPECT_EQ((*n)["h"][2].Scalar(), "200");
  const std::string bomb = "seed: " + aliasBomb("x") + "\n";
  EXPECT_FALSE(app::loadYamlText(bomb, "s.yaml", 16, err));
  const std::size_t limit = 2 * bomb.size() + 64;  // the default bound: two nodes a byte
  EXPECT_EQ(err.message, "found more than " + std::to_string(limit) +
                             " YAML nodes (values, lists and maps, every alias expanded); allowed "
                             "at most " +
                             std::to_string(limit));
  // An alias to the collection it is in would make a cycle.
  EXPECT_FALSE(app::loadYamlText("a: &x [1, *x]\n", "s.yaml", 16, err));
  EXPECT_NE(err.message.find("contains it"), std::string::npos) << err.str();
  // Without aliases allowed (a --set value), an anchor alone is refused.
  app::YamlLimits no;
  no.aliases = false;
  EXPECT_FALSE(app::loadYamlText("&a 1", "v", no, err));
  EXPECT_NE(err.message.find("no anchors or aliases"), std::string::npos) << err.str();
}

// The --set value of issue 21 item 2: seed= and nine nested levels of ten aliases (403 bytes)
// made the old override code expand 1e9 nodes (4 GB, then bad_alloc naming no key).
TEST(YamlLoad, AnAliasInASetValueIsRefusedNamingTheKey) {
  const std::string value = aliasBomb("1");
  EXPECT_EQ(value.size() + 5, 400u);  // with "seed=": the was 403 bytes
  app::Override ov;
  app::ConfigError e;
  ASSERT_TRUE(app::parseOverride("seed=" + value, ov, e)) << e.str();
  app::ParseOptions opt;
  opt.overrides.push_back(ov);
  app::ScenarioError err;
  EXPECT_FALSE(
      app::parseScenarioText("", ft::assetDir() + "/scenarios/s.yaml", ft::assetDir(), err, opt));
  EXPECT_EQ(err.key, "seed") << err.str();
  EXPECT_NE(err.message.find("found an anchor or alias"), std::string::npos) << err.str();
  EXPECT_EQ(err.str().find('\n'), std::string::npos);
}

std::atomic<int> g_checks{0}, g_after{0};
int g_flip_at = 0;
bool stopAfterSome() noexcept {
  if (++g_checks < g_flip_at) return false;
  ++g_after;
  return true;
}

// The stop check is asked every 2 KiB of input and at every node: once it says stop, the parse
// ends at that look (the check is not asked again), inside a long comment, a long scalar or a
// long list alike.
TEST(YamlLoad, TheStopCheckEndsTheParseAtTheNextLook) {
  const std::string long_comment = "# " + std::string(1 << 20, 'c') + "\nseed: 1\n";
  const std::string long_scalar = "seed: " + std::string(1 << 20, 's') + "\n";
  std::string list = "input:\n";
  for (int i = 0; i < 20000; ++i) list += "  - {t: 0, axes: [0, 0, 0, 0, 0, 0]}\n";
  const std::string long_list = list;
  for (const std::string* text : {&long_comment, &long_scalar, &long_list}) {
    g_checks = 0;
    g_after = 0;
    g_flip_at = 100;  // well inside each text (512 blocks of 2 KiB in the first two)
    app::setYamlStopCheck(&stopAfterSome);
    app::YamlLimits lim;
    lim.max_nodes = 1 << 22;
    app::ConfigError err;
    EXPECT_FALSE(app::loadYamlText(*text, "s.yaml", lim, err));
    app::setYamlStopCheck(nullptr);
    EXPECT_EQ(err.message, "interrupted by a stop signal while reading the YAML");
    EXPECT_EQ(g_after.load(), 1);
    EXPECT_EQ(g_checks.load(), g_flip_at);
  }
}

// SIGTERM one second into a parse that takes far longer (a 60 MB plain scalar: yaml-cpp's scanner
// takes tens of seconds over it, here, and gives no event until its end): the program exits 1
// with the start-up line, as for a signal while the URDF loads. The shell allows it 10 s after
// the signal before it kills it (status 137), ten times what the README promises.
TEST(YamlLoad, SigtermDuringASlowParseEndsTheProgram) {
  ft::TempDir d;
  {
    std::ofstream f(d.file("slow.yaml"));
    f << "seed: " << std::string(std::size_t{60} << 20, 's') << "\n";
  }
  const auto r =
      ft::runShell(ft::shellQuote(ft::forcelabBin()) + " --headless --scenario " +
                   ft::shellQuote(d.file("slow.yaml")) + " --out " + ft::shellQuote(d.file("out")) +
                   " 2>" + ft::shellQuote(d.file("err")) + " & p=$!\nsleep 1; kill -TERM $p\n" +
                   "i=0; while kill -0 $p 2>/dev/null; do sleep 0.1; i=$((i+1)); " +
                   "[ $i -gt 100 ] && kill -KILL $p; done\nwait $p; echo $?");
  EXPECT_EQ(r.out, "1\n");
  EXPECT_EQ(ft::readText(d.file("err")),
            "forcelab: interrupted by SIGTERM during start-up; nothing written\n");
  EXPECT_FALSE(std::filesystem::exists(d.file("out")));
}

}  // namespace
