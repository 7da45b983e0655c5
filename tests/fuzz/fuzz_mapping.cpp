// libFuzzer entry on the gamepad mapping parser. Corpus: assets/mappings/*.yaml.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/input/mapping.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string path = "fuzz_mapping.yaml";
  forcelab::app::MappingError err;
  if (!forcelab::app::parseMapping(text, path, err)) forcelab::fuzz::checkMessage(err.str(), path);
  return 0;
}
