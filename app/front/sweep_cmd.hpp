// forcelab sweep SPEC.yaml ..., forcelab sweep --merge SHARD_DIR... --out DIR.
#pragma once

#include "app/front/args.hpp"

namespace forcelab::app {

/// `forcelab sweep SPEC.yaml --out DIR [...]` (and --points): its flags, usage and run function.
const cli::Command& sweepCommand();
/// `forcelab sweep --merge SHARD_DIR... --out DIR`.
const cli::Command& sweepMergeCommand();

}  // namespace forcelab::app
