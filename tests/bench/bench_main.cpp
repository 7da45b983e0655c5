// forcelab_bench: Google Benchmark, then the paper's Figure 3 table beside our times.
// Usage: forcelab_bench [google-benchmark flags]   e.g. --benchmark_filter=BM_strategy
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

/// The MC3200 times of the paper's Figure 3 (us) and the benchmark that measures our counterpart.
struct Fig3Row {
  const char* routine;
  double paper_us;
  const char* bench;
  const char* what;
};
const Fig3Row kFig3[] = {
    {"sgtoft()", 60, "BM_sgtoft", "8 strain gauges -> 6 forces/torques"},
    {"invdynamics", 714, "BM_invdynamics", "Newton-Euler inverse dynamics (eq. 13)"},
    {"gravcomp()", 130, "BM_gravcomp", "gravity compensation (eq. 9)"},
    {"fkj()", 43, "BM_fkj", "forward kinematics and Jacobian"},
    {"fkjij()", 151, "BM_fkjij", "... and inverse Jacobian"},
    {"pid()", 35, "BM_strategy_joint_pid", "joint PID (eq. 23), whole cycle"},
    {"xg()", 382, "BM_strategy_cartesian_pd", "Cartesian PD + gravcomp (eq. 25, 9), whole cycle"},
    {"xfg()", 578, "BM_strategy_proportional", "hybrid force + sgtoft (eq. 1), whole cycle"},
    {"xfg()", 578, "BM_strategy_integral", "hybrid force + sgtoft (eq. 2), whole cycle"},
    {"xfct()", 1261, "BM_strategy_resolved_accel", "computed torque (eq. 26, 13-15), whole cycle"},
    {"imp()", 550, "BM_strategy_impedance_ss", "steady-state impedance (eq. 22), whole cycle"},
    {"impct()", 1200, "BM_strategy_impedance", "impedance with dynamics (eq. 20), whole cycle"},
    {"to320s()", 48, "BM_to320s", "torque limits and send (safety filter)"},
};

/// Collects every run's CPU time for the Figure 3 table and forwards everything to the display
/// reporter Google Benchmark's own --benchmark_format flag asks for (console, json or csv), so
/// every flag keeps working.
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit CollectingReporter(std::unique_ptr<benchmark::BenchmarkReporter> inner)
      : inner_(std::move(inner)) {}
  bool ReportContext(const Context& c) override {
    inner_->SetOutputStream(&GetOutputStream());
    inner_->SetErrorStream(&GetErrorStream());
    return inner_->ReportContext(c);
  }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const std::string name = r.run_name.function_name;
      const double us = r.GetAdjustedCPUTime() * 1e-3;  // ns -> us (Unit is ns by default)
      // With repetitions the median aggregate wins over single runs.
      if (r.run_type == Run::RT_Aggregate || !cpu_us.count(name)) cpu_us[name] = us;
    }
    inner_->ReportRuns(runs);
  }
  void Finalize() override { inner_->Finalize(); }
  std::map<std::string, double> cpu_us;

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
};

/// The display format asked for with --benchmark_format=console|json|csv (default console).
std::string formatFlag(int argc, char** argv) {
  std::string f = "console";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string key = "--benchmark_format=";
    if (a.rfind(key, 0) == 0) f = a.substr(key.size());
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string format = formatFlag(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::unique_ptr<benchmark::BenchmarkReporter> display;
  if (format == "json") {
    display = std::make_unique<benchmark::JSONReporter>();
  } else if (format == "csv") {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
    display = std::make_unique<benchmark::CSVReporter>();  // deprecated upstream, still a flag
#pragma GCC diagnostic pop
  } else {
    display = std::make_unique<benchmark::ConsoleReporter>();
  }
  CollectingReporter rep(std::move(display));
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  // The table goes to stdout after a console report, to stderr after json or csv (their output
  // stays machine-readable).
  std::FILE* out = format == "console" ? stdout : stderr;

  // forcelab against its peers (bench_peers.cpp): its time over each peer's, one line per routine
  // and arm whose three benchmarks ran.
  bool header = false;
  for (const char* arm : {"dd", "panda"}) {
    for (const char* routine : {"fkjij", "rnea", "gravity", "mass"}) {
      const std::string base = std::string("BM_peer_") + routine + "_" + arm + "_";
      const auto f = rep.cpu_us.find(base + "forcelab"), k = rep.cpu_us.find(base + "kdl"),
                 m = rep.cpu_us.find(base + "mujoco");
      if (f == rep.cpu_us.end() || k == rep.cpu_us.end() || m == rep.cpu_us.end()) continue;
      if (!header) {
        std::fprintf(out, "\nforcelab against its peers, same arm and inputs (CPU time, ns)\n");
        std::fprintf(out, "%-8s %-6s %10s %10s %10s %10s %10s\n", "routine", "arm", "forcelab",
                     "KDL", "MuJoCo", "x KDL", "x MuJoCo");
        header = true;
      }
      std::fprintf(out, "%-8s %-6s %10.0f %10.0f %10.0f %10.2f %10.2f\n", routine, arm,
                   f->second * 1e3, k->second * 1e3, m->second * 1e3, f->second / k->second,
                   f->second / m->second);
    }
  }

  bool any = false;
  for (const auto& row : kFig3) any = any || rep.cpu_us.count(row.bench);
  if (!any) return 0;
  std::fprintf(
      out, "\nThe paper's Figure 3 (Mercury MC3200) beside forcelab (CPU time, this machine)\n");
  std::fprintf(out, "%-10s %10s %12s %9s  %-28s %s\n", "routine", "MC3200 us", "forcelab us",
               "ratio", "benchmark", "what");
  for (const auto& row : kFig3) {
    auto it = rep.cpu_us.find(row.bench);
    if (it == rep.cpu_us.end()) continue;
    std::fprintf(out, "%-10s %10.0f %12.3f %8.0fx  %-28s %s\n", row.routine, row.paper_us,
                 it->second, row.paper_us / it->second, row.bench, row.what);
  }
  return 0;
}
