// The metrics of a run: one module of pure functions over a run's signals, used wherever a run is
// judged (forcelab compare, the desktop app's live and reference metrics, sweeps and their
// classes). The signals come from a log.csv file (readLogCsv, app/analysis/log_reader.hpp) or from
// the in-memory log ring (signalsOf); both give the same numbers for the same run.
//
// Definitions (written once, here and in README.md "Metrics"). Forces are TrueForc, the
// simulator's noise-free contact force, against RefForc, the commanded force, per task axis.
// A force-controlled axis is one whose SHybrid was 1 in at least one row; its *span* runs from
// its first to its last force-controlled row.
// - final reference r_end: RefForc at the span's last row. The *step* starts at t_step, the first
//   row of the span after which RefForc stays within kRefTolerance of r_end to the span's end;
//   step = r_end - RefForc of the row before t_step (0 before the run).
// - final window: the last kFinalWindow s of the span, or its part after t_step's halfway point
//   when that is shorter. final = mean TrueForc over it.
// - peak_force (N): the largest TrueForc on the axis over the whole run (pressing is positive).
// - overshoot (%): how far TrueForc goes past `final` in the step's direction after t_step, as a
//   percentage of |step| (0 when it never goes past; none when |step| < kMinStep N).
// - settle band: final +- max(kBandFraction |step|, kBandFloor N).
// - settle_time (s): from t_step to the first row after which TrueForc stays inside the band to
//   the span's end; none when that row lies inside the final window (the force still leaves the
//   band there: not settled).
// - steady_error (N): mean of TrueForc - RefForc over the final window (negative: too little).
// - ringing_rms (N): RMS of TrueForc - final over the final window.
// - contact_losses: times the simulator's contact went from 1 to 0; first_contact (s): the first
//   row with contact 1 (none: never). Both are the run's contact, the same for every axis.
// - safety_stop: the reason in the first row whose `safety` column is set (none: no stop).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/config/expectations.hpp"
#include "app/runtime/run_log.hpp"

namespace forcelab::app::analysis {

inline constexpr double kBandFraction = 0.05;  // settle band: 5 % of the step...
inline constexpr double kBandFloor = 0.25;     // ... but at least 0.25 N
inline constexpr double kFinalWindow = 0.5;    // s
inline constexpr double kMinStep = 0.5;        // N: smaller steps have no overshoot
/// RefForc within 1 % of r_end plus 0.01 N counts as the final reference.
inline constexpr double kRefRelTolerance = 0.01, kRefAbsTolerance = 0.01;

/// A run's signals, column by column (what the metrics and the compare plot need).
struct RunSignals {
  std::vector<double> t;
  std::array<std::vector<float>, 6> ref, mez, tru;  // RefForc, MezForc, TrueForc per task axis
  /// Filter_Forc, Fdot, MezXVel, MezP per task axis: kept only with `all_signals` (the desktop
  /// app's reference run draws every plot; the metrics need none of them).
  std::array<std::vector<float>, 6> filt, fdot, xvel, pos;
  /// Tau per joint and RefP per task axis, also only with `all_signals` (expectations on them).
  std::array<std::vector<float>, control::kMaxJoints> tau;
  std::array<std::vector<float>, 6> refp;
  bool all_signals = false;
  /// The log's `event` column (control::act::Event) per row: empty when the source has none (a log.csv read
  /// back), so only what the other columns say is known of the events.
  std::vector<std::uint8_t> event;
  /// Every safety stop's first row and reason, in order (the safety column became set).
  struct Stop {
    std::size_t row = 0;
    std::string reason;
  };
  std::vector<Stop> stops;
  std::vector<std::uint8_t> shybrid;  // SHybrid bits (bit i: axis i in force)
  std::vector<std::uint8_t> contact;
  std::optional<std::string> safety;     // the first row's `safety` reason, if any
  double safety_t = 0;                   // s, its time
  std::vector<std::string> controllers;  // every controller type in the log, in order of use

  [[nodiscard]] std::size_t size() const { return t.size(); }
  void reserve(std::size_t n);
  /// Appends one row (controller and safety by name; empty: none).
  void push(const LogRow& r, std::string_view controller, std::string_view safety);

 private:
  bool prev_stopped_ = false;
};

/// The rows a log ring holds now (any thread; rows overwritten while copying are skipped), at most
/// the newest `max_rows`, none after `t_end` (s; the desktop app measures a live run over its
/// reference's duration).
RunSignals signalsOf(const RunLog& log, std::size_t max_rows = SIZE_MAX, bool all_signals = false,
                     double t_end = std::numeric_limits<double>::infinity());

/// The rows of absolute indices [from, to) the ring still holds (any thread), their times shifted
/// by -t_shift (a played script judged from its own start).
RunSignals signalsBetween(const RunLog& log, std::uint64_t from, std::uint64_t to, bool all_signals,
                          double t_shift);

struct AxisMetrics {
  int axis = 2;  // task axis index (x y z rx ry rz)
  double peak_force = 0;
  std::optional<double> overshoot;    // %
  std::optional<double> settle_time;  // s
  double steady_error = 0;            // N
  double ringing_rms = 0;             // N
  int contact_losses = 0;
  std::optional<double> first_contact;  // s
  // How they were measured (for plots and reports).
  double t_step = 0, step = 0, final_ref = 0, final_force = 0, band = 0;
};

struct RunMetrics {
  double duration = 0;  // s, time of the last row
  std::size_t rows = 0;
  std::optional<std::string> safety_stop;
  double safety_t = 0;
  int contact_losses = 0;
  std::optional<double> first_contact;
  bool contact_at_end = false;
  std::vector<std::string> controllers;  // every controller type that ran, in order of use
  std::vector<AxisMetrics> axes;         // force-controlled axes, in axis order

  [[nodiscard]] const AxisMetrics* axis(int i) const;
};

RunMetrics computeMetrics(const RunSignals& s);

/// Outcome classes of a run (sweeps), each defined once from the metrics, checked in this order:
/// - safety_stop: the run has a safety_stop.
/// - contact_lost: contact_losses > 0, or no contact at the end, or no axis was ever force
///   controlled (the tool never held a force contact).
/// - oscillating: some force axis has no settle_time (outside its settle band at the end).
/// - settled: everything else.
/// - failed_expectation: the base scenario's expectations failed (a sweep that classifies by
///   them: set by the sweep before the classes above, never by classify).
/// - invalid: the scenario rules reject the point (no run; set by the sweep, never by classify).
enum class Outcome : std::uint8_t {
  kSettled,
  kOscillating,
  kContactLost,
  kSafetyStop,
  kFailedExpectation,
  kInvalid
};
inline constexpr std::size_t kOutcomeCount = 6;
inline constexpr std::array<Outcome, kOutcomeCount> kOutcomes = {
    Outcome::kSettled,    Outcome::kOscillating,       Outcome::kContactLost,
    Outcome::kSafetyStop, Outcome::kFailedExpectation, Outcome::kInvalid};
Outcome classify(const RunMetrics& m);
std::string_view outcomeName(Outcome o);
std::optional<Outcome> outcomeByName(std::string_view name);

/// The metric names of an axis, in the order results.csv and compare.json give them (the list is
/// the scenario parser's too, for expect: entries).
inline constexpr const auto& kAxisMetricNames = kMetricNames;
/// One axis metric by name (kAxisMetricNames); none when the metric has no value.
std::optional<double> axisMetric(const AxisMetrics& a, std::string_view name);
/// Task axis index of a name (x y z rx ry rz), -1 if none.
int axisIndex(std::string_view name);

/// compare.json's text: one object per run keyed by its name, each with `safety_stop`,
/// `controllers`, `duration` and one object per force-controlled axis (named x .. rz) holding
/// kAxisMetricNames (null where a metric has no value).
std::string compareJson(const std::vector<std::pair<std::string, RunMetrics>>& runs);

}  // namespace forcelab::app::analysis
