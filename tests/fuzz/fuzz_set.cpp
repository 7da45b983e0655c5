// libFuzzer entry on --set KEY=VALUE: the argument's parser, then the override applied to the
// default scenario as a run applies it. Any bytes give a scenario or one line naming the key (or
// the scenario file), never a crash. Corpus: tests/fuzz/corpus-set (the README's examples).
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "app/config/overrides.hpp"
#include "app/config/scenario.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string asset_dir = FORCELAB_ASSET_DIR;
  static const std::string path = asset_dir + "/scenarios/default.yaml";
  static const std::string base = [] {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }();
  const std::string arg(reinterpret_cast<const char*>(data), size);
  forcelab::app::Override o;
  forcelab::app::ConfigError ce;
  if (!forcelab::app::parseOverride(arg, o, ce)) {
    const std::string m = ce.str();
    if (m.empty() || m.find('\n') != std::string::npos) __builtin_trap();
    return 0;
  }
  forcelab::app::ParseOptions po;
  po.overrides.push_back(o);
  forcelab::app::ScenarioError se;
  if (!forcelab::app::parseScenarioText(base, path, asset_dir, se, po)) {
    const std::string m = se.str();
    if (m.empty() || m.find('\n') != std::string::npos) __builtin_trap();
  }
  return 0;
}
