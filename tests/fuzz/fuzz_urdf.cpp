// libFuzzer entry on the URDF loader (urdfdom under it, and forcelab's own checks): any bytes give
// an arm description or one line naming the file, never a crash, a hang or a sanitizer report.
// Corpus: the shipped arms (assets/arms/*.urdf).
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/config/urdf_loader.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  static const std::string source = std::string(FORCELAB_ASSET_DIR) + "/arms/fuzz_input.urdf";
  std::string err;
  // Both ways a scenario asks: frames chosen by the loader, and named (the shipped arms' names).
  if (!forcelab::app::loadArmText(xml, source, forcelab::app::ArmRequest{}, err))
    forcelab::fuzz::checkMessage(err, source);
  err.clear();
  if (!forcelab::app::loadArmText(xml, source, "ft_sensor", "tool_tip", err))
    forcelab::fuzz::checkMessage(err, source);
  return 0;
}
