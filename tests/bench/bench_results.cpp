// A sweep's outputs at 1e6 points (issue 20 item 4, issue 21 item 6): results.csv's rows read back
// with the map's cells (a search per row made 2e5 points take 46 s and 1e6 never finish), the
// merge of two shards of 5e5 points each from their files, and map.png drawn through OSMesa. The
// spec is 1000 x 1000 values, one seed; every row has metrics, a class and a reason-free tail as a
// real sweep writes them. CPU is the process's (every thread: OSMesa rasterizes on threads of
// its own), so the figure says what the work costs on a machine that others load too.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/analysis/metrics.hpp"
#include "app/front/figures.hpp"
#include "app/sweep/results.hpp"
#include "app/sweep/shard.hpp"
#include "app/sweep/spec.hpp"

namespace {

namespace app = forcelab::app;
namespace an = forcelab::app::analysis;

const std::string kAssets = FORCELAB_ASSET_DIR;

/// The 1e6-point spec.
const app::sweep::Spec& bigSpec() {
  static const app::sweep::Spec spec = [] {
    app::ConfigError e;
    auto s = app::sweep::parseSpecText(
        "scenario: default.yaml\nseeds: 1\naxes:\n"
        "  controller.gains.Kfi: {from: 1, to: 40, steps: 1000}\n"
        "  controller.gains.Kv[2]: {from: 10, to: 1000, steps: 1000, scale: log}\n"
        "map:\n  x: controller.gains.Kfi\n  y: controller.gains.Kv[2]\n  color: steady_error\n",
        kAssets + "/sweeps/bench.yaml", kAssets, e);
    return s ? *s : app::sweep::Spec{};
  }();
  return spec;
}

/// Point i's row: metrics that vary over the map, every fifth point of another class.
std::string row(std::size_t i) {
  an::RunMetrics m;
  an::AxisMetrics a;
  a.axis = 2;
  a.peak_force = 10 + static_cast<double>(i % 997) * 0.01;
  a.steady_error = std::sin(static_cast<double>(i)) * 0.3;
  a.settle_time = 0.4 + static_cast<double>(i % 13) * 0.01;
  a.overshoot = 5.0;
  a.first_contact = 0.5;
  m.axes.push_back(a);
  const auto cls = static_cast<an::Outcome>(i % 5 == 4 ? 1 : 0);
  return app::sweep::resultsRow(bigSpec(), i, {2}, &m, cls, "");
}

/// results.csv's text of the 1e6 points (built once).
const std::string& resultsText() {
  static const std::string text = [] {
    std::string t = app::sweep::resultsHeader(bigSpec(), {2});
    for (std::size_t i = 0; i < bigSpec().points(); ++i) t += row(i);
    return t;
  }();
  return text;
}

/// results.csv read back and the map's cells: what a sweep's end and a merge do with the rows.
void BM_results_1e6_points(benchmark::State& state) {
  if (bigSpec().points() != 1'000'000) {
    state.SkipWithError("spec");
    return;
  }
  const std::string& text = resultsText();
  for (auto _ : state) {
    app::sweep::Results r;
    std::string err;
    if (!app::sweep::parseResults(text, "results.csv", r, err)) state.SkipWithError(err.c_str());
    const app::sweep::MapData map = app::sweep::mapData(bigSpec(), r);
    benchmark::DoNotOptimize(map.cells.data());
  }
  state.SetItemsProcessed(state.iterations() * 1'000'000);
}
BENCHMARK(BM_results_1e6_points)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->MeasureProcessCPUTime();

/// sweep --merge of two shard folders of 5e5 points each: read, checked row by row, joined.
void BM_merge_1e6_points(benchmark::State& state) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("forcelab-bench-merge-" + std::to_string(::getpid()));
  const std::string header = app::sweep::resultsHeader(bigSpec(), {2});
  const std::string sweep_json = app::sweep::sweepJson(bigSpec());
  std::vector<std::string> dirs;
  for (std::size_t k = 0; k < 2; ++k) {
    const fs::path d = dir / std::to_string(k);
    fs::create_directories(d);
    std::ofstream csv(d / "shard.csv", std::ios::binary);
    csv << "index," << header;
    for (std::size_t i = k; i < bigSpec().points(); i += 2) csv << i << ',' << row(i);
    std::ofstream(d / "shard.json", std::ios::binary) << app::sweep::shardJson(k, 2, sweep_json);
    dirs.push_back(d.string());
  }
  for (auto _ : state) {
    app::sweep::Merged m;
    app::ConfigError err;
    if (!app::sweep::mergeShards(dirs, m, err)) state.SkipWithError(err.str().c_str());
    benchmark::DoNotOptimize(m.results.rows.data());
  }
  state.SetItemsProcessed(state.iterations() * 1'000'000);
  std::error_code ec;
  fs::remove_all(dir, ec);
}
BENCHMARK(BM_merge_1e6_points)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->MeasureProcessCPUTime();

/// map.png of the 1e6 points (1e6 cells), drawn through OSMesa and encoded.
void BM_map_png_1e6_points(benchmark::State& state) {
  app::sweep::Results r;
  std::string err;
  if (!app::sweep::parseResults(resultsText(), "results.csv", r, err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  for (auto _ : state) {
    std::vector<std::uint8_t> png;
    app::FigureError fe;
    if (!app::renderMapPng(bigSpec(), r, png, fe)) {
      state.SkipWithError(fe.message.c_str());
      break;
    }
    benchmark::DoNotOptimize(png.data());
  }
}
BENCHMARK(BM_map_png_1e6_points)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->MeasureProcessCPUTime();

}  // namespace
