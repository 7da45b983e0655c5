// libFuzzer entry on the log reader (compare's input, the desktop app's --reference), then the
// metrics of what it read: any bytes give signals and metrics or one line naming the file.
// Corpus: log.csv of a short run of the shipped default scenario (made by scripts/test.sh).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "app/analysis/log_reader.hpp"
#include "app/analysis/metrics.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "fuzz_run/log.csv";
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  forcelab::app::analysis::RunSignals s;
  std::string err;
  if (!forcelab::app::analysis::readLogCsv(in, path, s, err, /*all_signals=*/true)) {
    forcelab::fuzz::checkMessage(err, path);
    return 0;
  }
  (void)forcelab::app::analysis::computeMetrics(s);
  return 0;
}
