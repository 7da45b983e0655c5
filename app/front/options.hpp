// What the command line asks of a run of a scenario: headless (app/front/headless.hpp) or the
// desktop app (app/front/desktop_app.hpp).
#pragma once

#include <memory>
#include <string>

#include "app/config/scenario.hpp"
#include "app/input/mapping.hpp"

namespace forcelab::app {

class VirtualPad;

struct Options {
  bool headless = false, realtime = false, quiet = false;
  bool play_script = false;  // desktop app: play the scenario's input script from the start
  double log_memory_mb = 0;  // desktop app: the log ring's size (0: the scenario's log.memory_mb)
  std::string scenario, out, screenshot;
  std::string record_session;  // desktop app: write the session as a scenario when it closes
  std::string reference;       // desktop app: a log.csv drawn as the reference run
  std::string sweep_results;   // desktop app: a sweep's results.csv to show as a map
  Mapping mapping = defaultMapping();  // gamepad and keyboard (desktop app)
  std::string controller_db;           // SDL gamecontrollerdb.txt to load (desktop app)
  std::shared_ptr<VirtualPad> pad;     // scripted SDL virtual gamepad, parsed (desktop app)
  ParseOptions parse;                  // --set KEY=VALUE overrides, --keep-events, --no-expect
};

}  // namespace forcelab::app
