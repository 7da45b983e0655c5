// The README's two commands, as a newcomer runs them: the README's first command (CMake's default
// generator into build/) and its second (scripts/test.sh, which prefers Ninja) must work in either
// order in one checkout. Both orders are replayed here, configure-only, in scratch folders (a few
// seconds each): test.sh configures every folder through scripts/configure.sh, which keeps a
// folder's generator.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

namespace {

std::string src() { return ft::shellQuote(ft::sourceDir()); }

/// The README's build command, configure step only, into `dir`.
ft::RunResult readmeConfigure(const std::string& dir) {
  return ft::runShell("cd " + src() + " && cmake -S . -B " + ft::shellQuote(dir) +
                      " -DCMAKE_BUILD_TYPE=Release");
}
/// scripts/test.sh's configure step of its Release build, into `dir`.
ft::RunResult testShConfigure(const std::string& dir) {
  return ft::runShell("cd " + src() + " && ./scripts/configure.sh " + ft::shellQuote(dir) +
                      " -DCMAKE_BUILD_TYPE=Release");
}
std::string generatorOf(const std::string& dir) {
  const std::string cache = ft::readText(dir + "/CMakeCache.txt");
  std::smatch m;
  std::regex_search(cache, m, std::regex("CMAKE_GENERATOR:INTERNAL=([^\n]*)"));
  return m.size() > 1 ? m[1].str() : "";
}

TEST(ReadmeCommands, TestScriptConfiguresEveryFolderThroughConfigureSh) {
  const std::string sh = ft::readText(ft::sourceDir() + "/scripts/test.sh");
  EXPECT_EQ(sh.find("cmake -S"), std::string::npos) << "a folder configured around configure.sh";
  for (const char* dir : {"build ", "build-asan ", "build-tsan "})
    EXPECT_NE(sh.find(std::string("./scripts/configure.sh ") + dir), std::string::npos) << dir;
  // The README's command 1 is the one replayed below.
  const std::string readme = ft::readText(ft::sourceDir() + "/README.md");
  EXPECT_NE(readme.find("cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build"),
            std::string::npos);
}

TEST(ReadmeCommands, ReadmeBuildThenTestScript) {
  ft::TempDir d("forcelab-newcomer");
  const std::string b = d.file("build");
  const auto first = readmeConfigure(b);
  ASSERT_EQ(first.status, 0) << first.err;
  const std::string gen = generatorOf(b);
  ASSERT_FALSE(gen.empty());
  // What test.sh used to run, when its generator differs from the README's: CMake refuses.
  if (gen != "Ninja" && ft::runShell("command -v ninja").status == 0) {
    const auto old = ft::runShell("cd " + src() + " && cmake -S . -B " + ft::shellQuote(b) +
                                  " -G Ninja -DCMAKE_BUILD_TYPE=Release");
    EXPECT_NE(old.status, 0);
    EXPECT_NE(old.err.find("generator used previously"), std::string::npos) << old.err;
  }
  const auto second = testShConfigure(b);
  EXPECT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(generatorOf(b), gen);
}

// Issue 19: the README's first command built every test program too (999 s on this machine
// before the first run). It builds the program and forcelab_bench (CONTRACT.md: both exist after
// it) and nothing of the tests: the commands Ninja would run for the named targets (-t commands,
// which builds nothing) link both programs and compile no test; `all` (scripts/test.sh) links
// the test programs.
TEST(ReadmeCommands, ReadmeCommandOneBuildsTheProgramsNotTheTests) {
  const std::string readme = ft::readText(ft::sourceDir() + "/README.md");
  const std::string build = "cmake --build build -j2 --target forcelab forcelab_bench && ";
  ASSERT_NE(readme.find(build + "build/bin/forcelab --headless"), std::string::npos)
      << "command 1 builds the two programs, then runs";
  if (ft::runShell("command -v ninja").status != 0) GTEST_SKIP() << "no ninja";
  ft::TempDir d("forcelab-newcomer");
  const std::string b = d.file("build");
  const auto conf = ft::runShell("cd " + src() + " && cmake -S . -B " + ft::shellQuote(b) +
                                 " -G Ninja -DCMAKE_BUILD_TYPE=Release");
  ASSERT_EQ(conf.status, 0) << conf.err;
  const auto named =
      ft::runShell("ninja -C " + ft::shellQuote(b) + " -t commands forcelab forcelab_bench");
  ASSERT_EQ(named.status, 0) << named.err;
  EXPECT_NE(named.out.find("-o bin/forcelab "), std::string::npos);
  EXPECT_NE(named.out.find("-o bin/forcelab_bench "), std::string::npos);
  EXPECT_EQ(named.out.find("forcelab_tests_"), std::string::npos);
  EXPECT_EQ(named.out.find("/tests/app/test_"), std::string::npos);
  const auto all = ft::runShell("ninja -C " + ft::shellQuote(b) + " -t commands");
  EXPECT_NE(all.out.find("-o bin/forcelab_tests_app "), std::string::npos);
}

TEST(ReadmeCommands, TestScriptThenReadmeBuild) {
  ft::TempDir d("forcelab-newcomer");
  const std::string b = d.file("build");
  const auto first = testShConfigure(b);
  ASSERT_EQ(first.status, 0) << first.err;
  if (ft::runShell("command -v ninja").status == 0) {
    EXPECT_EQ(generatorOf(b), "Ninja");
  }
  const auto second = readmeConfigure(b);
  EXPECT_EQ(second.status, 0) << second.err;
}

}  // namespace
