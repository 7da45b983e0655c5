// libFuzzer entry on the virtual gamepad script parser (--virtual-gamepad FILE). Parsing only:
// attaching the pad needs SDL's joystick subsystem. Corpus: assets/sessions/*.pad.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/input/virtual_pad.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string path = "fuzz.pad";
  std::string err;
  if (!forcelab::app::VirtualPad::parse(text, path, err)) forcelab::fuzz::checkMessage(err, path);
  return 0;
}
