// A sweep's shards: the --shard K/N argument, shard.json, and the merge of shards into the whole
// sweep's results (forcelab sweep --merge). A shard folder is input like any file: shard.json is
// validated key by key ("FILE: key 'shards': found 0; allowed an integer >= 1"), every row of
// shard.csv is checked where it was read ("FILE:LINE: ..."), and a merge that is interrupted
// (SIGINT, SIGTERM) stops within a few thousand rows.
//
// shard.json: {"shard": K, "shards": N, "sweep_json": TEXT}, TEXT being the whole sweep's
// sweep.json (results.hpp, sweepJson): the spec's path and text, the base scenario, the --set
// overrides and the point count.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/config/validate.hpp"
#include "app/sweep/results.hpp"
#include "app/sweep/spec.hpp"

namespace forcelab::app::sweep {

/// "K/N" with 0 <= K < N <= kMaxPoints: (K, N); nullopt otherwise.
std::optional<std::pair<std::size_t, std::size_t>> parseShardArg(const std::string& s);

/// shard.json's text.
std::string shardJson(std::size_t shard, std::size_t shards, const std::string& sweep_json);

/// What a shard.json holds, validated.
struct ShardInfo {
  std::size_t shard = 0, shards = 1;
  std::string sweep_json;
};
/// Parses shard.json text (`file` names it in messages). nullopt with `err`.
std::optional<ShardInfo> parseShardJson(const std::string& text, const std::string& file,
                                        ConfigError& err);

/// The whole sweep joined from its shards.
struct Merged {
  Spec spec;                 // from the shards' sweep.json (scenario_path as recorded)
  std::string sweep_json;    // the whole sweep's sweep.json text
  std::string results_text;  // results.csv's text, rows in index order
  Results results;           // the same rows, parsed
};
/// Reads every shard folder (shard.json and shard.csv), checks they are one sweep's shards, each
/// once and all of them, with every point once, and joins their rows in index order. False with
/// `err` naming the file (and line) at fault, or on SIGINT/SIGTERM (stop_signals::requested()).
bool mergeShards(const std::vector<std::string>& dirs, Merged& out, ConfigError& err);

}  // namespace forcelab::app::sweep
