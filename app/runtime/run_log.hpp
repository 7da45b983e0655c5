// The in-memory log of a run (the paper logs to memory and uploads after the experiment): a ring
// of rows preallocated before the first cycle and appended without allocation or lock by the
// control thread. A headless run sizes it for every cycle of the run, so nothing is overwritten;
// an open-ended desktop session sizes it in memory (log.memory_mb) and keeps the newest rows.
//
// Another thread may read the rows while the control thread appends (Export CSV while the arm
// runs): rows are stored as 64-bit words through std::atomic_ref, seqlock fashion with two
// counters. The writer bumps `started` before it writes a row's words (a release fence between)
// and publishes `written` after them; a reader copies a row's words, then (an acquire fence
// between) reads `started`: if the writer had begun overwriting that row's slot, the copy may mix
// two rows and is refused. (Checking `written` alone, as before issue 18, missed the write under
// way: once the ring had wrapped, the oldest row could be read while it was being overwritten.)
// The writer never waits.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "control/model/paper_signals.hpp"

namespace forcelab::app {

/// One control cycle, as the log's columns need it: the time in double precision, the signals in
/// single precision (the record's 7 significant digits are far below the sensor's noise).
struct LogRow {
  double t = 0;
  control::PaperSignalsF sig;
  control::Float6 true_forc{};                   // TrueForc
  control::Float6 ref_p{};                       // RefP
  std::array<float, control::kMaxJoints> tau{};  // Tau, N m (after the safety filter)
  bool contact = false;
  std::uint8_t controller = 0;  // index into the run's controller-name table
  std::uint8_t safety = 0;      // control::SafetyReason
  std::uint8_t event = 0;       // control::act::Event applied at the start of this cycle
  std::uint8_t event_arg = 0;   // its argument (a strategy or a gain's index)
};

static_assert(std::is_trivially_copyable_v<LogRow>);

class RunLog {
 public:
  static constexpr std::size_t kWords = (sizeof(LogRow) + 7) / 8;
  /// Bytes one row takes in the ring.
  static constexpr std::size_t kRowBytes = kWords * 8;

  RunLog() = default;
  /// Takes over a log no thread appends to any more (a finished run's: Simulation::takeLog).
  RunLog(RunLog&& o) noexcept
      : controller_names(std::move(o.controller_names)),
        words_(std::move(o.words_)),
        cap_(std::exchange(o.cap_, 0)),
        written_(o.written_.exchange(0, std::memory_order_relaxed)),
        recording_(o.recording_.load(std::memory_order_relaxed)) {}
  RunLog& operator=(RunLog&&) = delete;

  /// Allocates the ring for `rows` rows (before the run; not concurrently with append).
  /// The ring is an anonymous mapping populated up front (MAP_POPULATE): zeroed, resident before
  /// the first cycle so the control thread takes no page fault, and about ten times faster to
  /// obtain than touching value-initialised heap memory page by page (256 MiB: 0.06 s instead of
  /// 0.77 s on the CI machine), which is what a session's reset or replay waits for.
  void reserve(std::size_t rows) {
    cap_ = rows > 0 ? rows : 1;
    words_ = Words(cap_ * kWords);
    written_.store(0, std::memory_order_relaxed);
    started_.store(0, std::memory_order_relaxed);
  }
  /// Control thread: appends one row (overwriting the oldest once the ring is full) while
  /// recording; no allocation, no lock.
  void append(const LogRow& r) noexcept {
    if (!recording_.load(std::memory_order_relaxed)) return;
    const std::uint64_t w = written_.load(std::memory_order_relaxed);
    std::uint64_t buf[kWords];
    std::memcpy(buf, &r, sizeof(LogRow));
    // Row w overwrites row w - cap_: say so before touching its words. Each word's store is a
    // release, so a reader that loads (acquire) any word of this row also sees `started` = w + 1:
    // the seqlock's order without a fence (which ThreadSanitizer does not model; on x86 a release
    // store is the same plain store).
    started_.store(w + 1, std::memory_order_relaxed);
    std::uint64_t* slot = words_.data() + (w % cap_) * kWords;
    for (std::size_t i = 0; i < kWords; ++i)
      std::atomic_ref<std::uint64_t>(slot[i]).store(buf[i], std::memory_order_release);
    written_.store(w + 1, std::memory_order_release);
  }
  /// "record": whether append keeps rows (any thread).
  void setRecording(bool on) noexcept { recording_.store(on, std::memory_order_relaxed); }
  [[nodiscard]] bool recording() const noexcept {
    return recording_.load(std::memory_order_relaxed);
  }

  /// Rows appended since reserve() (any thread).
  [[nodiscard]] std::uint64_t written() const noexcept {
    return written_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::size_t capacity() const noexcept { return cap_; }
  /// Rows the ring holds now.
  [[nodiscard]] std::size_t size() const noexcept {
    const std::uint64_t w = written();
    return static_cast<std::size_t>(w < cap_ ? w : cap_);
  }
  /// Absolute index of the oldest row held now.
  [[nodiscard]] std::uint64_t first() const noexcept {
    const std::uint64_t w = written();
    return w > cap_ ? w - cap_ : 0;
  }

  /// Any thread: copies row `index` (absolute) into `out`. False when the ring no longer holds it
  /// (overwritten, or being overwritten, before or during the copy) or it was not written yet: a
  /// row it returns is whole, never one the writer was writing.
  bool read(std::uint64_t index, LogRow& out) const noexcept {
    if (index >= written()) return false;
    std::uint64_t buf[kWords];
    const std::uint64_t* slot = words_.data() + (index % cap_) * kWords;
    for (std::size_t i = 0; i < kWords; ++i)
      buf[i] = std::atomic_ref<std::uint64_t>(const_cast<std::uint64_t&>(slot[i]))
                   .load(std::memory_order_acquire);
    // Any word of a newer row in the copy was a release store after the writer's `started` for
    // it, which the acquire load makes visible now.
    const std::uint64_t s = started_.load(std::memory_order_relaxed);
    if (s > cap_ && index < s - cap_) return false;  // overwritten, or being overwritten
    std::memcpy(&out, buf, sizeof(LogRow));
    return true;
  }

  /// The ring's storage, for readers of a log no thread appends to any more (a finished run: the
  /// Python module hands its columns to numpy as views): slot k (row k until the ring wraps, i.e.
  /// while written() <= capacity()) starts at data() + k * kRowBytes and holds a LogRow.
  [[nodiscard]] const std::byte* data() const noexcept {
    return reinterpret_cast<const std::byte*>(words_.data());
  }

  /// Controller names by index (filled before the run).
  std::vector<std::string> controller_names;

 private:
  /// Zeroed words in an anonymous mapping (heap memory if the mapping fails).
  class Words {
   public:
    Words() = default;
    explicit Words(std::size_t n);
    Words(Words&& o) noexcept { *this = std::move(o); }
    Words& operator=(Words&& o) noexcept;
    Words(const Words&) = delete;
    Words& operator=(const Words&) = delete;
    ~Words();
    [[nodiscard]] std::uint64_t* data() const noexcept { return p_; }

   private:
    void release() noexcept;
    std::uint64_t* p_ = nullptr;
    std::size_t bytes_ = 0;
    bool mapped_ = false;
  };
  Words words_;
  std::size_t cap_ = 0;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> started_{0};  // rows whose write has begun (>= written_)
  std::atomic<bool> recording_{true};
};

}  // namespace forcelab::app
