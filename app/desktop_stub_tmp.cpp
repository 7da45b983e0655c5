// Temporary until the desktop app lands (ui/ in progress).
#include "app/headless.hpp"
#include "app/simulation.hpp"
#include <cstdio>
namespace forcelab::app {
int runDesktop(const Scenario&, const Options&) {
  std::fprintf(stderr, "forcelab: the desktop app is not built yet; use --headless\n");
  return 1;
}
bool renderScreenshot(const Simulation&, const std::string&, std::string& err) {
  err = "offscreen rendering is not built yet";
  return false;
}
}  // namespace forcelab::app
