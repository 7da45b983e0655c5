#include "app/analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "control/model/paper_signals.hpp"
#include "control/stack/safety_filter.hpp"

namespace forcelab::app::analysis {

void RunSignals::reserve(std::size_t n) {
  t.reserve(n);
  for (int i = 0; i < 6; ++i) {
    ref[static_cast<std::size_t>(i)].reserve(n);
    mez[static_cast<std::size_t>(i)].reserve(n);
    tru[static_cast<std::size_t>(i)].reserve(n);
  }
  shybrid.reserve(n);
  contact.reserve(n);
  event.reserve(n);
  if (all_signals) {
    for (auto* g : {&filt, &fdot, &xvel, &pos, &refp})
      for (auto& v : *g) v.reserve(n);
    for (auto& v : tau) v.reserve(n);
  }
}

void RunSignals::push(const LogRow& r, std::string_view controller, std::string_view safety_name) {
  t.push_back(r.t);
  for (std::size_t i = 0; i < 6; ++i) {
    ref[i].push_back(r.sig.ref_forc[i]);
    mez[i].push_back(r.sig.mez_forc[i]);
    tru[i].push_back(r.true_forc[i]);
    if (all_signals) {
      filt[i].push_back(r.sig.filter_forc[i]);
      fdot[i].push_back(r.sig.fdot[i]);
      xvel[i].push_back(r.sig.mez_xvel[i]);
      pos[i].push_back(r.sig.mez_p[i]);
      refp[i].push_back(r.ref_p[i]);
    }
  }
  if (all_signals)
    for (std::size_t j = 0; j < tau.size(); ++j) tau[j].push_back(r.tau[j]);
  shybrid.push_back(r.sig.shybrid.bits);
  contact.push_back(r.contact ? 1 : 0);
  event.push_back(r.event);
  if (!safety_name.empty() && !safety) {
    safety = std::string(safety_name);
    safety_t = r.t;
  }
  const bool stopped = !safety_name.empty();
  if (stopped && !prev_stopped_) stops.push_back({t.size() - 1, std::string(safety_name)});
  prev_stopped_ = stopped;
  if (!controller.empty() &&
      std::find(controllers.begin(), controllers.end(), controller) == controllers.end())
    controllers.emplace_back(controller);
}

namespace {

RunSignals copyRows(const RunLog& log, std::uint64_t first, std::uint64_t last, bool all_signals,
                    double t_end, double t_shift) {
  RunSignals s;
  s.all_signals = all_signals;
  s.reserve(static_cast<std::size_t>(last > first ? last - first : 0));
  LogRow r;
  for (std::uint64_t i = first; i < last; ++i) {
    if (!log.read(i, r)) continue;
    if (r.t > t_end) break;
    r.t -= t_shift;
    const std::string_view c = r.controller < log.controller_names.size()
                                   ? std::string_view(log.controller_names[r.controller])
                                   : std::string_view();
    const std::string_view safety =
        r.safety != 0 ? control::safetyReasonName(static_cast<control::SafetyReason>(r.safety))
                      : std::string_view();
    s.push(r, c, safety);
  }
  return s;
}

}  // namespace

RunSignals signalsOf(const RunLog& log, std::size_t max_rows, bool all_signals, double t_end) {
  const std::uint64_t w = log.written();
  std::uint64_t first = log.first();
  if (w - first > max_rows) first = w - max_rows;
  return copyRows(log, first, w, all_signals, t_end, 0.0);
}

RunSignals signalsBetween(const RunLog& log, std::uint64_t from, std::uint64_t to, bool all_signals,
                          double t_shift) {
  const std::uint64_t w = log.written();
  return copyRows(log, std::max(from, log.first()), std::min(to, w), all_signals,
                  std::numeric_limits<double>::infinity(), t_shift);
}

const AxisMetrics* RunMetrics::axis(int i) const {
  for (const auto& a : axes)
    if (a.axis == i) return &a;
  return nullptr;
}

namespace {

AxisMetrics axisMetrics(const RunSignals& s, int axis, std::size_t i0, std::size_t i1) {
  const auto& r = s.ref[static_cast<std::size_t>(axis)];
  const auto& f = s.tru[static_cast<std::size_t>(axis)];
  AxisMetrics m;
  m.axis = axis;
  m.peak_force = *std::max_element(f.begin(), f.end());
  // The step: from the first row after which the reference stays at its final value.
  const double r_end = r[i1];
  const double tol = kRefRelTolerance * std::abs(r_end) + kRefAbsTolerance;
  std::size_t k = i1;
  while (k > i0 && std::abs(r[k - 1] - r_end) <= tol) --k;
  const double r_before = k > 0 ? r[k - 1] : 0.0;
  m.t_step = s.t[k];
  m.step = r_end - r_before;
  m.final_ref = r_end;
  // The final window.
  const double t_end = s.t[i1];
  const double w0 = std::max(t_end - kFinalWindow, 0.5 * (m.t_step + t_end));
  double sum_f = 0, sum_e = 0;
  std::size_t n = 0;
  std::size_t j0 = i1;
  while (j0 > k && s.t[j0 - 1] >= w0) --j0;
  for (std::size_t j = j0; j <= i1; ++j) {
    sum_f += f[j];
    sum_e += static_cast<double>(f[j]) - r[j];
    ++n;
  }
  m.final_force = sum_f / static_cast<double>(n);
  m.steady_error = sum_e / static_cast<double>(n);
  double sq = 0;
  for (std::size_t j = j0; j <= i1; ++j) sq += (f[j] - m.final_force) * (f[j] - m.final_force);
  m.ringing_rms = std::sqrt(sq / static_cast<double>(n));
  // Settling into the band around the final force.
  m.band = std::max(kBandFraction * std::abs(m.step), kBandFloor);
  // Settled: inside the band from some row on, and through the whole final window.
  std::size_t in = i1 + 1;
  while (in > k && std::abs(f[in - 1] - m.final_force) <= m.band) --in;
  if (in <= j0) m.settle_time = s.t[in] - m.t_step;
  // Overshoot past the final force, in the step's direction.
  if (std::abs(m.step) >= kMinStep) {
    double past = 0;
    for (std::size_t j = k; j <= i1; ++j)
      past = std::max(past, m.step > 0 ? f[j] - m.final_force : m.final_force - f[j]);
    m.overshoot = 100.0 * past / std::abs(m.step);
  }
  return m;
}

}  // namespace

RunMetrics computeMetrics(const RunSignals& s) {
  RunMetrics m;
  m.rows = s.size();
  m.controllers = s.controllers;
  m.safety_stop = s.safety;
  m.safety_t = s.safety_t;
  if (s.size() == 0) return m;
  m.duration = s.t.back();
  for (std::size_t j = 0; j < s.size(); ++j) {
    if (s.contact[j] && !m.first_contact) m.first_contact = s.t[j];
    if (j > 0 && s.contact[j - 1] && !s.contact[j]) ++m.contact_losses;
  }
  m.contact_at_end = s.contact.back() != 0;
  for (int axis = 0; axis < 6; ++axis) {
    std::size_t i0 = s.size(), i1 = 0;
    for (std::size_t j = 0; j < s.size(); ++j) {
      if ((s.shybrid[j] >> axis) & 1u) {
        i0 = std::min(i0, j);
        i1 = j;
      }
    }
    if (i0 == s.size()) continue;
    AxisMetrics a = axisMetrics(s, axis, i0, i1);
    a.contact_losses = m.contact_losses;
    a.first_contact = m.first_contact;
    m.axes.push_back(a);
  }
  return m;
}

Outcome classify(const RunMetrics& m) {
  if (m.safety_stop) return Outcome::kSafetyStop;
  if (m.contact_losses > 0 || !m.contact_at_end || m.axes.empty()) return Outcome::kContactLost;
  for (const auto& a : m.axes)
    if (!a.settle_time) return Outcome::kOscillating;
  return Outcome::kSettled;
}

std::string_view outcomeName(Outcome o) {
  switch (o) {
    case Outcome::kSettled:
      return "settled";
    case Outcome::kOscillating:
      return "oscillating";
    case Outcome::kContactLost:
      return "contact_lost";
    case Outcome::kSafetyStop:
      return "safety_stop";
    case Outcome::kFailedExpectation:
      return "failed_expectation";
    case Outcome::kInvalid:
      return "invalid";
  }
  return "invalid";
}

std::optional<Outcome> outcomeByName(std::string_view name) {
  for (Outcome o : kOutcomes)
    if (outcomeName(o) == name) return o;
  return std::nullopt;
}

std::optional<double> axisMetric(const AxisMetrics& a, std::string_view name) {
  if (name == "peak_force") return a.peak_force;
  if (name == "overshoot") return a.overshoot;
  if (name == "settle_time") return a.settle_time;
  if (name == "steady_error") return a.steady_error;
  if (name == "ringing_rms") return a.ringing_rms;
  if (name == "contact_losses") return static_cast<double>(a.contact_losses);
  if (name == "first_contact") return a.first_contact;
  return std::nullopt;
}

int axisIndex(std::string_view name) {
  for (int i = 0; i < 6; ++i)
    if (control::kTaskAxisNames[static_cast<std::size_t>(i)] == name) return i;
  return -1;
}

std::string compareJson(const std::vector<std::pair<std::string, RunMetrics>>& runs) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [name, m] : runs) {
    nlohmann::ordered_json r;
    r["safety_stop"] = m.safety_stop ? nlohmann::ordered_json(*m.safety_stop) : nullptr;
    r["controllers"] = m.controllers;
    r["duration"] = m.duration;
    for (const auto& a : m.axes) {
      nlohmann::ordered_json j;
      for (std::string_view k : kAxisMetricNames) {
        const std::optional<double> v = axisMetric(a, k);
        if (k == "contact_losses")
          j[std::string(k)] = a.contact_losses;
        else
          j[std::string(k)] = v ? nlohmann::ordered_json(*v) : nullptr;
      }
      r[control::kTaskAxisNames[static_cast<std::size_t>(a.axis)]] = j;
    }
    out[name] = r;
  }
  return out.dump(2) + "\n";
}

}  // namespace forcelab::app::analysis
