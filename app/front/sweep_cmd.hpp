// forcelab sweep SPEC.yaml ..., forcelab sweep --merge SHARD_DIR... --out DIR.
#pragma once

namespace forcelab::app {

/// Runs `forcelab sweep ...` (argv after "sweep"); returns the exit status.
int runSweep(int argc, char** argv);

}  // namespace forcelab::app
