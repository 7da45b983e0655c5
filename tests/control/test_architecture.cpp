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
#include <vector>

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

/// One #include of a source file under a folder.
struct Include {
  std::filesystem::path file;
  std::string room;    // the file's folder's name
  bool quoted = true;  // "..." (else <...>)
  std::string header;
};

/// Every #include of the .hpp and .cpp files under `root` (recursively), and how many files.
std::vector<Include> includesUnder(const std::filesystem::path& root, int& files) {
  static const std::regex inc(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    const auto ext = e.path().extension();
    if (ext != ".hpp" && ext != ".cpp") continue;
    ++files;
    std::ifstream f(e.path());
    std::string line;
    while (std::getline(f, line)) {
      std::smatch m;
      if (std::regex_search(line, m, inc))
        out.push_back(
            {e.path(), e.path().parent_path().filename().string(), m[1] == "\"", m[2].str()});
    }
  }
  return out;
}

TEST(Architecture, ControlIncludesOnlyEigenTheStandardLibraryAndItself) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(FORCELAB_TEST_SOURCE) / "control";
  ASSERT_TRUE(fs::is_directory(root)) << root;
  const std::map<std::string, int> rank = {
      {"model", 0}, {"sensing", 1}, {"strategies", 1}, {"stack", 2}};
  int files = 0;
  for (const Include& i : includesUnder(root, files)) {
    const std::string& h = i.header;
    if (i.quoted) {
      ASSERT_EQ(h.rfind("control/", 0), 0u) << i.file << ": " << h;
      // control/ROOM/file.hpp: a room may include its own and the rooms below it.
      const std::string to = h.substr(8, h.find('/', 8) - 8);
      ASSERT_TRUE(rank.count(to)) << i.file << ": " << h;
      ASSERT_TRUE(rank.count(i.room)) << i.file;
      EXPECT_TRUE(to == i.room || rank.at(to) < rank.at(i.room) ||
                  (i.room == "stack" && to != "stack"))
          << i.file << " (room " << i.room << ") includes " << h;
    } else {
      EXPECT_TRUE(h.rfind("Eigen/", 0) == 0 || isStd(h)) << i.file << " includes <" << h << ">";
    }
  }
  EXPECT_GT(files, 30);
}

// Issue 19: app/'s rooms ranked as control's are, config < input < runtime < output, analysis <
// sweep < front < python (the Python module, a front end over front's entry points;
// app/CMakeLists.txt gives each room an include root of the rooms below it; this reads every
// #include, so it also holds for a build that would find the headers another way). A room includes
// its own headers and those of rooms of lower rank, never a sibling of its rank or a room above;
// physics/'s headers from config up (a scenario holds the plant's own specs, physics::SurfaceSpec
// and the like, not mirrors of them); ui/ and ImGui in front only (a sweep worker links no UI); SDL
// in input and front only (config links no SDL); urdfdom in config only; Bullet nowhere (physics/
// wraps it).
TEST(Architecture, AppRoomsIncludeOnlyRoomsBelowThem) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(FORCELAB_TEST_SOURCE) / "app";
  ASSERT_TRUE(fs::is_directory(root)) << root;
  const std::map<std::string, int> rank = {{"config", 0}, {"input", 1},    {"runtime", 2},
                                           {"output", 3}, {"analysis", 3}, {"sweep", 4},
                                           {"front", 5},  {"python", 6}};
  auto starts = [](const std::string& h, const char* p) { return h.rfind(p, 0) == 0; };
  int files = 0, app_includes = 0;
  for (const Include& i : includesUnder(root, files)) {
    if (i.file.parent_path() == root) continue;  // app/main.cpp: the program, above every room
    ASSERT_TRUE(rank.count(i.room)) << i.file << ": a folder of app/ without a rank";
    const std::string& h = i.header;
    const int mine = rank.at(i.room);
    if (i.quoted) {
      if (starts(h, "app/")) {
        ++app_includes;
        const std::string to = h.substr(4, h.find('/', 4) - 4);
        ASSERT_TRUE(rank.count(to)) << i.file << ": " << h;
        EXPECT_TRUE(to == i.room || rank.at(to) < mine)
            << i.file << " (room " << i.room << ", rank " << mine << ") includes " << h << " (rank "
            << rank.at(to) << ")";
      } else if (starts(h, "physics/")) {
        // Only config's scenario takes the plant's specs; the rooms that step a world are above.
        EXPECT_TRUE(mine >= rank.at("runtime") || h == "physics/world.hpp")
            << i.file << " includes " << h;
      } else if (starts(h, "ui/")) {
        EXPECT_EQ(i.room, "front") << i.file << " includes " << h;
      } else {
        EXPECT_TRUE(starts(h, "control/")) << i.file << " includes \"" << h << "\"";
      }
      continue;
    }
    if (starts(h, "SDL") || starts(h, "SDL2/")) {
      EXPECT_TRUE(i.room == "input" || i.room == "front") << i.file << " includes <" << h << ">";
    }
    if (starts(h, "imgui") || starts(h, "GL/")) {
      EXPECT_EQ(i.room, "front") << i.file << " includes <" << h << ">";
    }
    if (starts(h, "urdf") || starts(h, "console_bridge")) {
      EXPECT_EQ(i.room, "config") << i.file << " includes <" << h << ">";
    }
    EXPECT_FALSE(starts(h, "bullet/") || starts(h, "btBullet") || starts(h, "Bullet"))
        << i.file << " includes <" << h << ">";
  }
  EXPECT_GT(files, 60);
  EXPECT_GT(app_includes, 100);
}

}  // namespace
