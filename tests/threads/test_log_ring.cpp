// The log ring a live session appends to (app/runtime/run_log.hpp) under a reader on another
// thread: once the ring has wrapped, an export must never return a row the writer was writing
// (issue 8's note, issue 18). A writer appends at 10 kHz (33 times the shipped control rate) into
// a small ring that wraps every 25 ms, each row's every field derived from its index; readers copy
// the oldest rows (the ones being overwritten) in a tight loop and export the whole ring to CSV in
// a loop, and every row they get must be one row, whole. Run under ThreadSanitizer in CI (the
// LogRing suite in scripts/test.sh's filter).
#include <gtest/gtest.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "app/output/log_csv.hpp"
#include "app/runtime/run_log.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;
using namespace forcelab;

namespace {

/// Row k: t = k, every float field k (exact below 2^24), every byte field k mod 256.
app::LogRow rowOf(std::uint64_t k) {
  app::LogRow r;
  const auto v = static_cast<float>(k);
  r.t = static_cast<double>(k);
  for (const auto& fld : control::kPaperSignalFields<control::Float6>) (r.sig.*fld.member).fill(v);
  r.sig.shybrid.bits = static_cast<std::uint8_t>(k & 0x3f);
  r.true_forc.fill(v);
  r.ref_p.fill(v);
  r.tau.fill(v);
  r.contact = (k & 1) != 0;
  r.controller = r.safety = r.event = r.event_arg = static_cast<std::uint8_t>(k & 0xff);
  return r;
}

/// The row is one row: every field from the same index as its t.
bool whole(const app::LogRow& r) {
  const auto k = static_cast<std::uint64_t>(r.t);
  if (static_cast<double>(k) != r.t) return false;
  const auto v = static_cast<float>(k);
  const auto b = static_cast<std::uint8_t>(k & 0xff);
  for (const auto& fld : control::kPaperSignalFields<control::Float6>)
    for (float x : r.sig.*fld.member)
      if (x != v) return false;
  for (const auto* a : {&r.true_forc, &r.ref_p})
    for (float x : *a)
      if (x != v) return false;
  for (float x : r.tau)
    if (x != v) return false;
  return r.sig.shybrid.bits == (k & 0x3f) && r.contact == ((k & 1) != 0) && r.controller == b &&
         r.safety == b && r.event == b && r.event_arg == b;
}

/// Appends at `hz` on its own thread until stopped.
struct Writer {
  app::RunLog& log;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> rows{0};
  std::thread th;
  Writer(app::RunLog& l, double hz) : log(l) {
    th = std::thread([this, hz] {
      using Clock = std::chrono::steady_clock;
      const auto period =
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
      auto next = Clock::now();
      for (std::uint64_t k = 0; !stop.load(std::memory_order_relaxed); ++k) {
        log.append(rowOf(k));
        rows.store(k + 1, std::memory_order_relaxed);
        next += period;
        std::this_thread::sleep_until(next);
      }
    });
  }
  ~Writer() {
    stop = true;
    th.join();
  }
};

}  // namespace

// The oldest row is the one the writer overwrites next: copied in a tight loop while the writer
// laps the ring 80 times, every copy read() returns is one whole row and the row asked for.
TEST(LogRing, TheOldestRowIsNeverReadTorn) {
  app::RunLog log;
  log.reserve(256);
  std::uint64_t reads = 0, refused = 0, torn = 0, wrong = 0;
  {
    Writer w(log, 10000);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    app::LogRow r;
    while (std::chrono::steady_clock::now() < until) {
      const std::uint64_t i = log.first();
      if (!log.read(i, r)) {
        ++refused;
        continue;
      }
      ++reads;
      if (!whole(r)) ++torn;
      if (static_cast<std::uint64_t>(r.t) != i) ++wrong;
    }
    EXPECT_GT(w.rows.load(), 256u * 20) << "the writer must have lapped the ring";
  }
  std::printf("[log ring] %llu reads of the oldest row, %llu refused, %llu torn, %llu wrong row\n",
              static_cast<unsigned long long>(reads), static_cast<unsigned long long>(refused),
              static_cast<unsigned long long>(torn), static_cast<unsigned long long>(wrong));
  EXPECT_GT(reads, 1000u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(wrong, 0u);
}

// Export CSV in a loop while the writer runs: every row of every export parses back to one whole
// row (its columns all from the index its t names), and rows are consecutive except where the
// export counts what it could not read as lost (on a loaded machine an export can be lapped by the
// writer: those rows are refused, never torn, and each gap is at most the export's lost count).
TEST(LogRing, ExportsInALoopHoldOnlyWholeRows) {
  app::RunLog log;
  log.reserve(512);
  log.controller_names.assign(256, "integral");
  ft::TempDir dir("forcelab-ring");
  int exports = 0;
  std::uint64_t rows = 0, bad = 0, gaps = 0;
  {
    Writer w(log, 10000);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // wrapped
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < until) {
      std::string err;
      app::CsvResult res;
      const std::string path = dir.file("export.csv");
      ASSERT_TRUE(app::writeLogCsv(log, 6, path, err, true, &res)) << err;
      ++exports;
      std::ifstream f(path);
      std::string line;
      std::getline(f, line);  // header
      double prev_t = -1;
      while (std::getline(f, line)) {
        ++rows;
        // Every numeric column of row k is k (the text columns are the controller's name and the
        // safety reason's, from byte fields, checked by whole() above).
        std::stringstream ss(line);
        std::string cell;
        double t = -1;
        bool first = true, ok = true;
        while (std::getline(ss, cell, ',')) {
          if (cell.empty() ||
              !(std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-'))
            continue;
          const double v = std::strtod(cell.c_str(), nullptr);
          if (first) {
            t = v;
            first = false;
          } else if (v != t && v != 0 && v != 1) {
            ok = false;  // the SHybrid and contact columns hold bits of k: 0 or 1
          }
        }
        if (!ok) ++bad;
        if (prev_t >= 0 && t != prev_t + 1) {
          // A gap: rows refused while the writer lapped them, all counted as lost.
          if (!(t > prev_t) || t - prev_t - 1 > static_cast<double>(res.lost)) ++bad;
          ++gaps;
        }
        prev_t = t;
      }
    }
  }
  std::printf("[log ring] %d exports, %llu rows, %llu gaps (counted lost), %llu bad\n", exports,
              static_cast<unsigned long long>(rows), static_cast<unsigned long long>(gaps),
              static_cast<unsigned long long>(bad));
  EXPECT_GT(exports, 10);
  EXPECT_EQ(bad, 0u);
}
