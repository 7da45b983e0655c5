// The desktop app holding 10 kHz control and physics while its window draws (issue 20, item 3):
// the real program (bin/forcelab, no --headless) on the X display in $DISPLAY (CI and the README's
// command use Xvfb), its SDL window drawing the panels and the 3-D view through Mesa at the app's
// own pace, the control thread running the default 10 N press at 10 kHz with physics at 10 kHz
// (one Bullet step a cycle). The scripted virtual gamepad pulls the right trigger at 0.3 s (the
// arm descends onto the table and presses, as a user would) and quits after `seconds`. The figures
// come from the session's summary.json, which the app writes when it closes: the control loop's
// cycles, overruns, missed deadlines and period jitter percentiles over the whole session, and the
// window's frames per second. One iteration is one whole session (minutes of wall time): run it
// alone, e.g. with `Xvfb :108 -screen 0 1280x800x24 -nolisten tcp &` running:
//   DISPLAY=:108 build/bin/forcelab_bench --benchmark_filter=BM_desktop_loop
#include <benchmark/benchmark.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

void BM_desktop_loop(benchmark::State& state) {
  const double seconds = static_cast<double>(state.range(0));
  const double rate = static_cast<double>(state.range(1));
  if (std::getenv("DISPLAY") == nullptr) {
    state.SkipWithError("needs an X display: run under Xvfb with DISPLAY set");
    return;
  }
  char tmpl[] = "/tmp/forcelab-bench-desktop-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    state.SkipWithError("mkdtemp");
    return;
  }
  const fs::path dir = tmpl;
  {
    std::ofstream pad(dir / "pad.txt");
    pad << "0.3 axis righttrigger 0.5\n" << (seconds + 0.3) << " quit\n";
  }
  const std::string r = std::to_string(static_cast<long>(rate));
  const std::string cmd = std::string("'") + FORCELAB_BIN + "' --scenario '" + FORCELAB_ASSET_DIR +
                          "/scenarios/default.yaml' --set rates.control=" + r +
                          " --set rates.physics=" + r + " --virtual-gamepad '" +
                          (dir / "pad.txt").string() + "' --out '" + (dir / "out").string() +
                          "' > '" + (dir / "stderr.txt").string() + "' 2>&1";
  nlohmann::json s;
  for (auto _ : state) {
    const int status = std::system(cmd.c_str());
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::ifstream e(dir / "stderr.txt");
      const std::string text((std::istreambuf_iterator<char>(e)), {});
      state.SkipWithError(("forcelab failed: " + text).c_str());
      break;
    }
    std::ifstream f(dir / "out" / "summary.json");
    s = nlohmann::json::parse(f, nullptr, false);
    if (s.is_discarded() || !s.contains("session")) {
      state.SkipWithError("no session in summary.json");
      break;
    }
  }
  if (!s.is_discarded() && s.contains("session")) {
    const auto& l = s["session"]["loop"];
    const double cycles = l["cycles"].get<double>();
    state.counters["rate_hz"] = rate;
    state.counters["cycles"] = cycles;
    state.counters["overrun_pct"] =
        100.0 * l["overruns"].get<double>() / (cycles > 0 ? cycles : 1.0);
    state.counters["missed"] = l["missed"].get<double>();
    state.counters["jitter_p50_us"] = l["jitter_us"]["p50"].get<double>();
    state.counters["jitter_p99_us"] = l["jitter_us"]["p99"].get<double>();
    state.counters["jitter_p999_us"] = l["jitter_us"]["p999"].get<double>();
    state.counters["jitter_max_us"] = l["jitter_us"]["max"].get<double>();
    state.counters["ui_fps"] = s["session"]["ui_fps"].get<double>();
    state.counters["cycle_mean_us"] = s["cycle_us"]["mean"].get<double>();
    state.counters["max_force_N"] = s["max_force"].get<double>();
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}
// The bar: 10 kHz for 60 s under 0.1 % overruns with the GUI drawing.
BENCHMARK(BM_desktop_loop)
    ->Args({60, 10000})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
