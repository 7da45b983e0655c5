// libFuzzer entry on the sweep spec parser, with its base scenario looked up as a real sweep does
// (next to the spec in the shipped sweeps folder, then the asset folder). Corpus:
// assets/sweeps/*.yaml and tests/sweeps/*.yaml.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/sweep/spec.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string asset_dir = FORCELAB_ASSET_DIR;
  static const std::string path = asset_dir + "/sweeps/fuzz_input.yaml";
  forcelab::app::ConfigError err;
  const auto spec = forcelab::app::sweep::parseSpecText(text, path, asset_dir, err);
  if (!spec) {
    forcelab::fuzz::checkMessage(err.str(), path);
    return 0;
  }
  // A spec that parses gives points whose overrides can be built (the first and the last).
  if (spec->points() > 0) {
    (void)spec->overrides(0);
    (void)spec->overrides(spec->points() - 1);
  }
  return 0;
}
