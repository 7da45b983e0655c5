// forcelab compare RUN... --out DIR.
#pragma once

namespace forcelab::app {

/// Runs `forcelab compare RUN... --out DIR` (argv after "compare"); returns the exit status.
int runCompare(int argc, char** argv);

}  // namespace forcelab::app
