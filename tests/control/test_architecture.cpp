// The dependency direction, as the design card fixes it: control/ includes only Eigen, the
// standard library and control/ itself (the build's include roots already keep physics/, ui/ and
// app/ headers out of reach; this also catches a system header such as <SDL2/SDL.h> or
// <bullet/...> that a plain include path would let through). And inside control/ the rooms point
// one way: model <- sensing <- strategies <- stack.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace {

#ifndef FORCELAB_TEST_SOURCE
#define FORCELAB_TEST_SOURCE "."
#endif

/// The standard library's headers (C++20 and the C headers forcelab uses).
bool isStd(const std::string& h) {
  static const std::set<std::string> k = {
      "algorithm", "array",       "atomic",           "cassert",
      "cerrno",    "charconv",    "chrono",           "cmath",
      "cstddef",   "cstdint",     "cstdio",           "cstdlib",
      "cstring",   "functional",  "limits",           "map",
      "memory",    "numbers",     "numeric",          "optional",
      "span",      "sstream",     "string",           "string_view",
      "tuple",     "type_traits", "utility",          "variant",
      "vector",    "concepts",    "initializer_list", "bit",
      "iterator",  "ranges"};
  return k.count(h) > 0;
}

TEST(Architecture, ControlIncludesOnlyEigenTheStandardLibraryAndItself) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(FORCELAB_TEST_SOURCE) / "control";
  ASSERT_TRUE(fs::is_directory(root)) << root;
  const std::regex inc(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  const std::map<std::string, int> rank = {
      {"model", 0}, {"sensing", 1}, {"strategies", 1}, {"stack", 2}};
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const auto ext = e.path().extension();
    if (ext != ".hpp" && ext != ".cpp") continue;
    ++files;
    const std::string room = e.path().parent_path().filename().string();
    std::ifstream f(e.path());
    std::string line;
    while (std::getline(f, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, inc)) continue;
      const std::string h = m[2];
      if (m[1] == "\"") {
        ASSERT_EQ(h.rfind("control/", 0), 0u) << e.path() << ": " << h;
        // control/ROOM/file.hpp: a room may include its own and the rooms below it.
        const std::string to = h.substr(8, h.find('/', 8) - 8);
        ASSERT_TRUE(rank.count(to)) << e.path() << ": " << h;
        ASSERT_TRUE(rank.count(room)) << e.path();
        EXPECT_TRUE(to == room || rank.at(to) < rank.at(room) || (room == "stack" && to != "stack"))
            << e.path() << " (room " << room << ") includes " << h;
      } else {
        EXPECT_TRUE(h.rfind("Eigen/", 0) == 0 || isStd(h)) << e.path() << " includes <" << h << ">";
      }
    }
  }
  EXPECT_GT(files, 30);
}

// Issue 19: app/'s rooms ranked as control's are, config < input < runtime < output, analysis <
// sweep < front (app/CMakeLists.txt gives each room an include root of the rooms below it; this
// reads every #include, so it also holds for a build that would find the headers another way).
// A room includes its own headers and those of rooms of lower rank, never a sibling of its rank
// or a room above; physics/ from runtime up; ui/ and ImGui in front only (a sweep worker links
// no UI); SDL in input and front only (config links no SDL); urdfdom in config only; Bullet
// nowhere (physics/ wraps it).
TEST(Architecture, AppRoomsIncludeOnlyRoomsBelowThem) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(FORCELAB_TEST_SOURCE) / "app";
  ASSERT_TRUE(fs::is_directory(root)) << root;
  const std::regex inc(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  const std::map<std::string, int> rank = {{"config", 0}, {"input", 1},    {"runtime", 2},
                                           {"output", 3}, {"analysis", 3}, {"sweep", 4},
                                           {"front", 5}};
  auto starts = [](const std::string& h, const char* p) { return h.rfind(p, 0) == 0; };
  int files = 0, app_includes = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const auto ext = e.path().extension();
    if (ext != ".hpp" && ext != ".cpp") continue;
    const std::string room = e.path().parent_path().filename().string();
    if (e.path().parent_path() == root) continue;  // app/main.cpp: the program, above every room
    ASSERT_TRUE(rank.count(room)) << e.path() << ": a folder of app/ without a rank";
    ++files;
    std::ifstream f(e.path());
    std::string line;
    while (std::getline(f, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, inc)) continue;
      const std::string h = m[2];
      if (m[1] == "\"") {
        if (starts(h, "app/")) {
          ++app_includes;
          const std::string to = h.substr(4, h.find('/', 4) - 4);
          ASSERT_TRUE(rank.count(to)) << e.path() << ": " << h;
          EXPECT_TRUE(to == room || rank.at(to) < rank.at(room))
              << e.path() << " (room " << room << ", rank " << rank.at(room) << ") includes " << h
              << " (rank " << rank.at(to) << ")";
        } else if (starts(h, "physics/")) {
          EXPECT_GE(rank.at(room), rank.at("runtime")) << e.path() << " includes " << h;
        } else if (starts(h, "ui/")) {
          EXPECT_EQ(room, "front") << e.path() << " includes " << h;
        } else {
          EXPECT_TRUE(starts(h, "control/")) << e.path() << " includes \"" << h << "\"";
        }
      } else {
        if (starts(h, "SDL") || starts(h, "SDL2/")) {
          EXPECT_TRUE(room == "input" || room == "front") << e.path() << " includes <" << h << ">";
        }
        if (starts(h, "imgui") || starts(h, "GL/")) {
          EXPECT_EQ(room, "front") << e.path() << " includes <" << h << ">";
        }
        if (starts(h, "urdf") || starts(h, "console_bridge")) {
          EXPECT_EQ(room, "config") << e.path() << " includes <" << h << ">";
        }
        EXPECT_FALSE(starts(h, "bullet/") || starts(h, "btBullet") || starts(h, "Bullet"))
            << e.path() << " includes <" << h << ">";
      }
    }
  }
  EXPECT_GT(files, 60);
  EXPECT_GT(app_includes, 100);
}

}  // namespace
