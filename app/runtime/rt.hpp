// The real-time machinery: a periodic thread on absolute deadlines, its timing statistics, the
// watchdog, and the SIGINT/SIGTERM helper.
//
// PeriodicThread runs `work` once per period. Deadlines are absolute (clock_nanosleep on
// CLOCK_MONOTONIC with TIMER_ABSTIME), so sleeping never accumulates drift. Where the system
// permits it the thread runs SCHED_FIFO and the process memory is locked (mlockall); where it does
// not, one line on stderr says so and the thread runs anyway.
//
// Per cycle (allocation-free, lock-free): period jitter = actual start - deadline, cycle time =
// work end - start, both into preallocated histograms; an overrun is a cycle whose work ends after
// the next deadline. After an overrun the schedule skips the deadlines already past (counted in
// `missed`) rather than running a burst of late catch-up cycles. A watchdog callback fires when
// `watchdog_overruns` consecutive cycles overrun.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace forcelab::app {

/// Monotonic clock, ns.
std::int64_t monotonicNs() noexcept;

/// A fixed-resolution histogram of durations in microseconds, sized once. record() is
/// allocation-free and wait-free; a single thread records, any thread may read (relaxed atomics:
/// a copy taken during a run is approximate but never torn or racy).
class Histogram {
 public:
  /// Bins of `bin_us` from 0 to `max_us`; longer values land in an overflow bin (max stays exact).
  explicit Histogram(double bin_us = 0.25, double max_us = 20000.0);
  Histogram(const Histogram& o);
  Histogram& operator=(const Histogram& o);

  void record(double us) noexcept;  // negative values count as 0
  void clear() noexcept;            // not concurrently with record()

  [[nodiscard]] std::uint64_t count() const noexcept;
  [[nodiscard]] double mean() const noexcept;
  [[nodiscard]] double min() const noexcept;  // 0 when empty
  [[nodiscard]] double max() const noexcept;
  /// Smallest value v (bin upper edge, or max() for the top bin) such that at least fraction
  /// `p` (0..1) of the samples are <= v. So p50/p99/p99.9 are conservative by at most one bin.
  [[nodiscard]] double percentile(double p) const noexcept;
  [[nodiscard]] double binWidth() const noexcept { return bin_us_; }

 private:
  double bin_us_, max_us_;
  std::size_t nbins_;  // + 1 overflow bin
  std::unique_ptr<std::atomic<std::uint32_t>[]> bins_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<double> sum_{0}, min_{0}, max_{0};
};

/// What a periodic thread measured. Counters are atomics so a UI may read them while running.
struct TimingStats {
  Histogram jitter_us;                     // actual start - deadline
  Histogram cycle_us;                      // work end - start
  std::atomic<std::uint64_t> cycles{0};    // cycles run
  std::atomic<std::uint64_t> overruns{0};  // cycles whose work ended after the next deadline
  std::atomic<std::uint64_t> missed{0};    // deadlines skipped after overruns
  std::atomic<std::uint64_t> max_consecutive_overruns{0};

  TimingStats() = default;
  TimingStats(const TimingStats& o);
  TimingStats& operator=(const TimingStats& o);
  /// "cycles 500, overruns 0 (0.000%), missed 0, jitter p50/p99/p99.9/max 3.2/12.0/40.5/52.1 us,
  /// cycle mean 4.0 p99 9.5 max 20.3 us"
  [[nodiscard]] std::string summary() const;
};

/// What the work function learns each cycle.
struct CycleInfo {
  std::uint64_t index = 0;         // 0, 1, 2... (cycles run)
  std::uint64_t period_index = 0;  // deadline number since start (index + missed)
  std::int64_t deadline_ns = 0;    // absolute, CLOCK_MONOTONIC
  std::int64_t start_ns = 0;       // when the work started
  double period_s = 0;
};

struct PeriodicConfig {
  double rate_hz = 1000;
  bool realtime = true;        // try SCHED_FIFO
  int priority = 80;           // SCHED_FIFO priority, 1..99
  bool lock_memory = true;     // try mlockall(MCL_CURRENT | MCL_FUTURE) (skipped under sanitizers)
  int watchdog_overruns = 10;  // consecutive overruns that fire the watchdog (0: never)
  std::string name = "forcelab-rt";  // thread name (first 15 characters)
  bool quiet = false;                // no stderr warning when SCHED_FIFO / mlockall is refused
  /// Sleep until this many microseconds before each deadline, then busy-wait to it: trades CPU
  /// (spin_us * rate of one core) for the kernel's wake-up latency. 0: sleep only.
  double spin_us = 0;
};

/// Result of asking for real-time scheduling.
struct RtStatus {
  bool fifo = false;    // SCHED_FIFO granted
  bool locked = false;  // mlockall granted
  std::string warning;  // empty when everything asked for was granted
};

/// Asks for SCHED_FIFO at `priority` for the calling thread and (if `lock_memory`) mlockall.
/// Never fails hard: what was refused is described in `warning`.
RtStatus makeCurrentThreadRealtime(bool fifo, int priority, bool lock_memory);

class PeriodicThread {
 public:
  /// The cycle's work. Return false to stop the thread after this cycle. Must be real-time safe.
  using Work = std::function<bool(const CycleInfo&)>;
  /// Called on the periodic thread when `watchdog_overruns` consecutive cycles overrun, with the
  /// count. Must be real-time safe (e.g. set a flag the cycle turns into a safety stop).
  using Watchdog = std::function<void(std::uint64_t consecutive)>;

  explicit PeriodicThread(PeriodicConfig cfg);
  ~PeriodicThread();  // requests stop and joins
  PeriodicThread(const PeriodicThread&) = delete;
  PeriodicThread& operator=(const PeriodicThread&) = delete;

  /// Validates the config and starts the thread; false with `error` filled if invalid or already
  /// started. The first deadline is "now" (the first cycle runs immediately).
  bool start(Work work, Watchdog watchdog, std::string& error);
  /// From any thread (or from a signal-driven loop): the thread finishes its cycle and exits.
  void requestStop() noexcept { stop_.store(true, std::memory_order_release); }
  /// Waits for the thread to end. Safe to call more than once.
  void join();
  [[nodiscard]] bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  [[nodiscard]] bool watchdogFired() const noexcept {
    return watchdog_fired_.load(std::memory_order_acquire);
  }
  /// Live counters and histograms (atomics: safe to read while running; copy for percentiles).
  [[nodiscard]] const TimingStats& stats() const noexcept { return stats_; }
  /// What the thread got when it asked for real-time scheduling (valid once running or joined).
  [[nodiscard]] RtStatus rtStatus() const;
  [[nodiscard]] const PeriodicConfig& config() const noexcept { return cfg_; }

 private:
  void loop();

  PeriodicConfig cfg_;
  Work work_;
  Watchdog watchdog_;
  TimingStats stats_;
  std::thread thread_;
  std::atomic<bool> stop_{false}, running_{false}, watchdog_fired_{false}, rt_ready_{false};
  RtStatus rt_status_;  // written by the thread before rt_ready_ is released
};

/// SIGINT / SIGTERM / SIGHUP: the handler only stores the signal number in an atomic; the program
/// polls. install() keeps the previous handlers and restore() puts them back; a SIGHUP ignored
/// when the program started (nohup) stays ignored. The program installs it before any library's
/// initialisation runs (app/main.cpp) and keeps it to the end (start-up, run and the write of the
/// outputs).
namespace stop_signals {
void install();
void restore();
/// True once SIGINT, SIGTERM or SIGHUP arrived since install() (or clear()).
bool requested() noexcept;
/// The signal that arrived (0 if none).
int signal() noexcept;
/// How many arrived since install() (or clear()).
int count() noexcept;
void clear() noexcept;
/// "SIGINT", "SIGTERM", "SIGHUP" (or "a signal").
const char* name(int sig) noexcept;

/// A test hook, for tests that send real signals at a known moment (harmless: without the
/// variable it does nothing). When the environment variable FORCELAB_TEST_PAUSE is "POINT" or
/// "POINT:N" and the program reaches POINT, it writes "forcelab: test pause at POINT" on stderr
/// and waits until N stop signals (default 1) have arrived since install(), at most 30 s, then
/// carries on as it would after those signals. Points: "start-up" (scenario and URDF loaded,
/// before the simulation is built), "power-up" (halfway through the power-up on brakes),
/// "write" (both outputs written to their temporaries, before the renames).
void testPause(const char* point) noexcept;
}  // namespace stop_signals

}  // namespace forcelab::app
