// forcelab: the program. The command line is fixed by the contract (README, "Command line").
#include <exception>
#include <string>

#include "app/front/cli.hpp"
#include "app/front/report.hpp"
#include "app/runtime/rt.hpp"

namespace {

/// SIGINT, SIGTERM and SIGHUP caught before any library initialises: the program's own
/// .preinit_array runs right after the dynamic loader has mapped and relocated the libraries and
/// before their constructors (LLVM's, under OSMesa, take tens of ms on a loaded machine), so a
/// signal during that time sets the stop flag, which start-up reads, instead of killing the
/// program. Only the loader's own few milliseconds before it are a signal's default.
void earlySignals(int, char**, char**) { forcelab::app::stop_signals::install(); }

}  // namespace

__attribute__((section(".preinit_array"),
               used)) static void (*const kEarlySignals)(int, char**, char**) = earlySignals;

int main(int argc, char** argv) {
  try {
    return forcelab::app::runCli(argc, argv);
  } catch (const std::exception& e) {
    forcelab::app::sayError(std::string("internal error: ") + e.what());
  } catch (...) {
    forcelab::app::sayError("internal error");
  }
  return 1;
}
