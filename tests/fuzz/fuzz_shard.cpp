// libFuzzer entry on a shard folder's two files as sweep --merge reads them: shard.json (its keys
// validated as a scenario's are) and, on the same bytes, the results rows of a shard.csv. Corpus:
// the shard.json and shard.csv of a small sharded sweep (made by scripts/test.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/sweep/results.hpp"
#include "app/sweep/shard.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string json_path = "fuzz_shard/shard.json", csv_path = "fuzz_shard/shard.csv";
  forcelab::app::ConfigError err;
  if (!forcelab::app::sweep::parseShardJson(text, json_path, err))
    forcelab::fuzz::checkMessage(err.str(), json_path);
  forcelab::app::sweep::Results r;
  std::string e;
  // shard.csv's rows after their index column: the results parser sees them as results.csv.
  const std::size_t nl = text.find('\n');
  const bool indexed = text.rfind("index,", 0) == 0 && nl != std::string::npos;
  if (!forcelab::app::sweep::parseResults(indexed ? text.substr(6) : text, csv_path, r, e))
    forcelab::fuzz::checkMessage(e, csv_path);
  return 0;
}
