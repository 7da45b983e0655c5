// forcelab compare RUN... --out DIR.
#pragma once

#include "app/front/args.hpp"

namespace forcelab::app {

/// `forcelab compare RUN... --out DIR`: its flags, its usage and what runs it.
const cli::Command& compareCommand();

}  // namespace forcelab::app
