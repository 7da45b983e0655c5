#include "app/runtime/rt.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string_view>

#include "app/config/yaml_load.hpp"

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
#define FORCELAB_RT_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
#define FORCELAB_RT_SANITIZED 1
#endif
#endif

namespace forcelab::app {

namespace {
constexpr auto kRelaxed = std::memory_order_relaxed;

timespec toTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

void sleepUntil(std::int64_t deadline_ns) noexcept {
  const timespec ts = toTimespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

template <typename A>
void bump(A& a) noexcept {  // single writer: no read-modify-write needed
  a.store(a.load(kRelaxed) + 1, kRelaxed);
}
}  // namespace

std::int64_t monotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// ---------------------------------------------------------------- Histogram
Histogram::Histogram(double bin_us, double max_us)
    : bin_us_(bin_us > 0 ? bin_us : 0.25),
      max_us_(max_us > bin_us_ ? max_us : bin_us_),
      nbins_(static_cast<std::size_t>(std::ceil(max_us_ / bin_us_))),
      bins_(new std::atomic<std::uint32_t>[nbins_ + 1]) {
  clear();
}

Histogram::Histogram(const Histogram& o) : Histogram(o.bin_us_, o.max_us_) { *this = o; }

Histogram& Histogram::operator=(const Histogram& o) {
  if (this == &o) return *this;
  if (nbins_ != o.nbins_ || bin_us_ != o.bin_us_) {
    bin_us_ = o.bin_us_;
    max_us_ = o.max_us_;
    nbins_ = o.nbins_;
    bins_.reset(new std::atomic<std::uint32_t>[nbins_ + 1]);
  }
  for (std::size_t i = 0; i <= nbins_; ++i) bins_[i].store(o.bins_[i].load(kRelaxed), kRelaxed);
  count_.store(o.count_.load(kRelaxed), kRelaxed);
  sum_.store(o.sum_.load(kRelaxed), kRelaxed);
  min_.store(o.min_.load(kRelaxed), kRelaxed);
  max_.store(o.max_.load(kRelaxed), kRelaxed);
  return *this;
}

void Histogram::clear() noexcept {
  for (std::size_t i = 0; i <= nbins_; ++i) bins_[i].store(0, kRelaxed);
  count_.store(0, kRelaxed);
  sum_.store(0, kRelaxed);
  min_.store(0, kRelaxed);
  max_.store(0, kRelaxed);
}

void Histogram::record(double us) noexcept {
  if (!(us > 0)) us = 0;  // also maps NaN to 0
  const double b = us / bin_us_;
  const std::size_t i = b >= static_cast<double>(nbins_) ? nbins_ : static_cast<std::size_t>(b);
  bump(bins_[i]);
  const std::uint64_t n = count_.load(kRelaxed);
  if (n == 0 || us < min_.load(kRelaxed)) min_.store(us, kRelaxed);
  if (n == 0 || us > max_.load(kRelaxed)) max_.store(us, kRelaxed);
  sum_.store(sum_.load(kRelaxed) + us, kRelaxed);
  count_.store(n + 1, kRelaxed);
}

std::uint64_t Histogram::count() const noexcept { return count_.load(kRelaxed); }
double Histogram::mean() const noexcept {
  const std::uint64_t n = count();
  return n ? sum_.load(kRelaxed) / static_cast<double>(n) : 0.0;
}
double Histogram::min() const noexcept { return min_.load(kRelaxed); }
double Histogram::max() const noexcept { return max_.load(kRelaxed); }

double Histogram::percentile(double p) const noexcept {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i <= nbins_; ++i) total += bins_[i].load(kRelaxed);
  if (total == 0) return 0.0;
  p = std::clamp(p, 0.0, 1.0);
  const auto need = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(total)));
  std::uint64_t acc = 0;
  for (std::size_t i = 0; i <= nbins_; ++i) {
    acc += bins_[i].load(kRelaxed);
    if (acc >= std::max<std::uint64_t>(need, 1)) {
      if (i == nbins_) return max();
      return std::min(static_cast<double>(i + 1) * bin_us_, max());
    }
  }
  return max();
}

// ---------------------------------------------------------------- TimingStats
TimingStats::TimingStats(const TimingStats& o) { *this = o; }

TimingStats& TimingStats::operator=(const TimingStats& o) {
  if (this == &o) return *this;
  jitter_us = o.jitter_us;
  cycle_us = o.cycle_us;
  cycles.store(o.cycles.load(kRelaxed), kRelaxed);
  overruns.store(o.overruns.load(kRelaxed), kRelaxed);
  missed.store(o.missed.load(kRelaxed), kRelaxed);
  max_consecutive_overruns.store(o.max_consecutive_overruns.load(kRelaxed), kRelaxed);
  return *this;
}

std::string TimingStats::summary() const {
  const auto n = cycles.load(kRelaxed);
  const auto o = overruns.load(kRelaxed);
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "cycles %llu, overruns %llu (%.3f%%), missed %llu, jitter p50/p99/p99.9/max "
                "%.2f/%.2f/%.2f/%.2f us, cycle mean %.2f p99 %.2f max %.2f us",
                static_cast<unsigned long long>(n), static_cast<unsigned long long>(o),
                n ? 100.0 * static_cast<double>(o) / static_cast<double>(n) : 0.0,
                static_cast<unsigned long long>(missed.load(kRelaxed)), jitter_us.percentile(0.5),
                jitter_us.percentile(0.99), jitter_us.percentile(0.999), jitter_us.max(),
                cycle_us.mean(), cycle_us.percentile(0.99), cycle_us.max());
  return buf;
}

// ---------------------------------------------------------------- real-time scheduling
RtStatus makeCurrentThreadRealtime(bool fifo, int priority, bool lock_memory) {
  RtStatus st;
  std::string refused;
  if (fifo) {
    sched_param sp{};
    sp.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO),
                                   sched_get_priority_max(SCHED_FIFO));
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) {
      st.fifo = true;
    } else {
      refused += std::string("SCHED_FIFO priority ") + std::to_string(sp.sched_priority) + " (" +
                 std::strerror(rc) + ")";
    }
  }
  if (lock_memory) {
#ifdef FORCELAB_RT_SANITIZED
    // A sanitizer maps terabytes of shadow memory: locking it all would exhaust the machine.
    if (!refused.empty()) refused += ", ";
    refused += "mlockall (skipped in a sanitizer build)";
#else
    // mlockall is process-wide: ask once per process, remember the answer.
    static std::once_flag once;
    static int lock_errno = 0;
    std::call_once(once, [] {
      if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) lock_errno = errno;
    });
    if (lock_errno == 0) {
      st.locked = true;
    } else {
      if (!refused.empty()) refused += ", ";
      refused += std::string("mlockall (") + std::strerror(lock_errno) + ")";
    }
#endif
  }
  if (!refused.empty())
    st.warning = "forcelab: warning: real-time setup refused: " + refused +
                 "; running anyway, expect more timing jitter";
  return st;
}

// ---------------------------------------------------------------- PeriodicThread
PeriodicThread::PeriodicThread(PeriodicConfig cfg) : cfg_(std::move(cfg)) {}

PeriodicThread::~PeriodicThread() {
  requestStop();
  join();
}

bool PeriodicThread::start(Work work, Watchdog watchdog, std::string& error) {
  if (thread_.joinable() || running()) {
    error = "periodic thread '" + cfg_.name + "': already started";
    return false;
  }
  if (!std::isfinite(cfg_.rate_hz) || cfg_.rate_hz <= 0 || cfg_.rate_hz > 100000) {
    std::ostringstream s;
    s << "periodic thread '" << cfg_.name << "': rate found " << cfg_.rate_hz
      << " Hz; allowed 0 < rate <= 100000 Hz";
    error = s.str();
    return false;
  }
  if (!work) {
    error = "periodic thread '" + cfg_.name + "': no work function";
    return false;
  }
  if (!std::isfinite(cfg_.spin_us) || cfg_.spin_us < 0 ||
      cfg_.spin_us * 1e-6 * cfg_.rate_hz > 0.5) {
    std::ostringstream s;
    s << "periodic thread '" << cfg_.name << "': spin_us found " << cfg_.spin_us
      << "; allowed 0 to half the period (" << 0.5e6 / cfg_.rate_hz << " us)";
    error = s.str();
    return false;
  }
  if (cfg_.watchdog_overruns < 0) {
    error = "periodic thread '" + cfg_.name + "': watchdog_overruns found " +
            std::to_string(cfg_.watchdog_overruns) + "; allowed >= 0 (0: never)";
    return false;
  }
  work_ = std::move(work);
  watchdog_ = std::move(watchdog);
  stop_.store(false, std::memory_order_release);
  watchdog_fired_.store(false, std::memory_order_release);
  rt_ready_.store(false, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { loop(); });
  return true;
}

void PeriodicThread::join() {
  if (thread_.joinable()) thread_.join();
}

RtStatus PeriodicThread::rtStatus() const {
  if (!rt_ready_.load(std::memory_order_acquire)) return {};
  return rt_status_;
}

void PeriodicThread::loop() {
  {
    const std::string nm = cfg_.name.substr(0, 15);
    pthread_setname_np(pthread_self(), nm.c_str());
  }
  // Linux delays a normal thread's timer wake-ups by up to 50 us to batch them ("timer slack");
  // a periodic thread wants its deadline, so ask for 1 ns.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  rt_status_ = makeCurrentThreadRealtime(cfg_.realtime, cfg_.priority, cfg_.lock_memory);
  rt_ready_.store(true, std::memory_order_release);
  if (!rt_status_.warning.empty() && !cfg_.quiet) {
    // One warning line per process, however many threads are started.
    static std::atomic<bool> warned{false};
    if (!warned.exchange(true)) std::fprintf(stderr, "%s\n", rt_status_.warning.c_str());
  }

  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / cfg_.rate_hz));
  const double period_s = static_cast<double>(period_ns) * 1e-9;
  const auto wd_n = static_cast<std::uint64_t>(cfg_.watchdog_overruns);
  CycleInfo info;
  info.period_s = period_s;
  std::int64_t deadline = monotonicNs();
  std::uint64_t period_index = 0, consecutive = 0;

  const auto spin_ns = static_cast<std::int64_t>(std::max(0.0, cfg_.spin_us) * 1e3);
  while (!stop_.load(std::memory_order_acquire)) {
    if (spin_ns > 0) {
      sleepUntil(deadline - spin_ns);
      while (monotonicNs() < deadline) {
      }
    } else {
      sleepUntil(deadline);
    }
    const std::int64_t start = monotonicNs();
    info.index = stats_.cycles.load(kRelaxed);
    info.period_index = period_index;
    info.deadline_ns = deadline;
    info.start_ns = start;
    const bool keep_going = work_(info);
    const std::int64_t end = monotonicNs();

    stats_.jitter_us.record(static_cast<double>(start - deadline) * 1e-3);
    stats_.cycle_us.record(static_cast<double>(end - start) * 1e-3);
    bump(stats_.cycles);

    std::int64_t next = deadline + period_ns;
    ++period_index;
    if (end > next) {
      bump(stats_.overruns);
      ++consecutive;
      if (consecutive > stats_.max_consecutive_overruns.load(kRelaxed))
        stats_.max_consecutive_overruns.store(consecutive, kRelaxed);
      if (wd_n > 0 && consecutive == wd_n) {
        watchdog_fired_.store(true, std::memory_order_release);
        if (watchdog_) watchdog_(consecutive);
      }
      // Skip the deadlines already past: the next cycle starts on the first future one.
      const std::int64_t behind = (end - next) / period_ns + 1;
      next += behind * period_ns;
      period_index += static_cast<std::uint64_t>(behind);
      stats_.missed.store(stats_.missed.load(kRelaxed) + static_cast<std::uint64_t>(behind),
                          kRelaxed);
    } else {
      consecutive = 0;
    }
    deadline = next;
    if (!keep_going) break;
  }
  running_.store(false, std::memory_order_release);
}

// ---------------------------------------------------------------- signals
namespace stop_signals {
namespace {
std::atomic<int> g_signal{0}, g_count{0};
static_assert(std::atomic<int>::is_always_lock_free, "signal flag must be lock-free");
struct sigaction g_old_int {
}, g_old_term{}, g_old_hup{};
bool g_installed = false, g_hup = false;

extern "C" void onStopSignal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

void install() {
  if (g_installed) return;
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: blocking calls in the main loop return EINTR and re-check
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
  setYamlStopCheck(&requested);  // a parse of a long or hostile file ends at once too
  // SIGHUP (a closed terminal or SSH session) ends a run as SIGTERM does, unless the program was
  // started to ignore it (nohup): then it keeps ignoring it, as the user asked.
  sigaction(SIGHUP, nullptr, &g_old_hup);
  g_hup = g_old_hup.sa_handler != SIG_IGN;
  if (g_hup) sigaction(SIGHUP, &sa, nullptr);
  g_installed = true;
}

void restore() {
  if (!g_installed) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  setYamlStopCheck(nullptr);
  if (g_hup) sigaction(SIGHUP, &g_old_hup, nullptr);
  g_installed = false;
}

bool requested() noexcept { return g_signal.load(std::memory_order_relaxed) != 0; }
int signal() noexcept { return g_signal.load(std::memory_order_relaxed); }
int count() noexcept { return g_count.load(std::memory_order_relaxed); }
void clear() noexcept {
  g_signal.store(0, std::memory_order_relaxed);
  g_count.store(0, std::memory_order_relaxed);
}

const char* name(int sig) noexcept {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

void testPause(const char* point) noexcept {
  const char* v = std::getenv("FORCELAB_TEST_PAUSE");
  if (v == nullptr) return;
  const std::string_view want(v);
  const std::string_view p(point);
  int n = 1;
  if (want.size() > p.size() && want.substr(0, p.size()) == p && want[p.size()] == ':') {
    n = std::atoi(v + p.size() + 1);
  } else if (want != p) {
    return;
  }
  std::fprintf(stderr, "forcelab: test pause at %s\n", point);
  std::fflush(stderr);
  const std::int64_t until = monotonicNs() + 30'000'000'000LL;
  while (count() < n && monotonicNs() < until) sleepUntil(monotonicNs() + 5'000'000);
}
}  // namespace stop_signals

}  // namespace forcelab::app
