#include "app/analysis/expect_eval.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include "control/model/paper_signals.hpp"
#include "control/stack/commands.hpp"

namespace forcelab::app::analysis {

namespace {

std::string num(double v, const std::string& unit) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", v == 0 ? 0.0 : v);
  return std::string(buf) + (unit.empty() ? "" : " " + unit);
}

std::string secs(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", t);
  return buf;
}

bool within(const Expectation& e, double v) {
  if (e.near) return std::abs(v - *e.near) <= *e.tol;
  if (e.min && !(v >= *e.min)) return false;
  if (e.max && !(v <= *e.max)) return false;
  return true;
}

/// One column's value in row j.
double value(const RunSignals& s, const Expectation& e, std::size_t j) {
  const auto a = static_cast<std::size_t>(std::max(e.axis, 0));
  const std::string_view c = kExpectColumns[static_cast<std::size_t>(e.column)].name;
  auto at = [&](const std::vector<float>& v) {
    return j < v.size() ? static_cast<double>(v[j]) : std::nan("");
  };
  if (c == "RefForc") return at(s.ref[a]);
  if (c == "MezForc") return at(s.mez[a]);
  if (c == "TrueForc") return at(s.tru[a]);
  if (c == "Filter_Forc") return at(s.filt[a]);
  if (c == "Fdot") return at(s.fdot[a]);
  if (c == "MezXVel") return at(s.xvel[a]);
  if (c == "MezP") return at(s.pos[a]);
  if (c == "RefP") return at(s.refp[a]);
  if (c == "Tau") return at(s.tau[a]);
  if (c == "SHybrid") return (s.shybrid[j] >> a) & 1u;
  if (c == "contact") return s.contact[j];
  return std::nan("");
}

/// The window of `e` on this run: [a, b] in s, or why there is none yet (pending) or at all.
struct Window {
  double a = 0, b = 0;
  bool open = false;  // still going on (the run has not reached b, or b is the run's end)
  std::string problem;
  bool final_problem = false;  // the problem cannot go away (the run ended)
};

Window windowOf(const Expectation& e, const RunSignals& s, bool complete) {
  Window w;
  const double t0 = s.t.front(), t_end = s.t.back();
  std::optional<double> base;
  if (e.after) {
    const std::vector<std::size_t> rows = eventRows(s, *e.after);
    if (static_cast<std::size_t>(e.index) >= rows.size()) {
      w.problem = "the " + ordinal(e.index) + " " + std::string(eventName(*e.after)) +
                  (complete ? " never happened (the run had " + std::to_string(rows.size()) + ")"
                            : " has not happened yet");
      w.final_problem = complete;
      return w;
    }
    base = s.t[rows[static_cast<std::size_t>(e.index)]];
  }
  auto at = [&](const std::optional<ExpectTime>& t, double dflt) {
    if (!t) return dflt;
    if (t->from_end) return t_end + t->value;
    return (base ? *base : 0.0) + t->value;
  };
  w.a = at(e.from, base ? *base : t0);
  w.b = at(e.to, t_end);
  const bool ends_at_end = !e.to || e.to->from_end;
  // A row period, to accept an absolute end at the duration (the last row is one period before).
  const double dt = s.size() > 1 ? s.t[1] - s.t[0] : 0.0;
  if (!complete) {
    w.open = ends_at_end || w.b > t_end + 1e-9;
    if (w.open) return w;
  }
  if (w.a < t0 - 1e-9 || w.b > t_end + dt + 1e-9) {
    w.problem = "the window [" + secs(w.a) + ", " + secs(w.b) + "] lies outside the run (" +
                secs(t0) + " to " + secs(t_end) + ")";
    w.final_problem = true;
  }
  return w;
}

/// The result of a check whose window is not there (yet, or at all).
ExpectResult unjudged(const Window& w) {
  ExpectResult r;
  r.state = w.final_problem ? ExpectState::kFail : ExpectState::kPending;
  r.measured_text = "none";
  r.why = w.problem;
  return r;
}

ExpectResult judgeSignal(const Expectation& e, const RunSignals& s, bool complete) {
  ExpectResult r;
  const Window w = windowOf(e, s, complete);
  if (!w.problem.empty()) return unjudged(w);
  double sum = 0, sq = 0, lo = INFINITY, hi = -INFINITY, last = 0;
  std::size_t n = 0;
  const auto first = std::lower_bound(s.t.begin(), s.t.end(), w.a - 1e-9) - s.t.begin();
  for (auto j = static_cast<std::size_t>(first); j < s.size() && s.t[j] <= w.b + 1e-9; ++j) {
    const double v = value(s, e, j);
    sum += v;
    sq += v * v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    last = v;
    ++n;
  }
  if (n == 0) {
    r.state = w.open ? ExpectState::kPending : ExpectState::kFail;
    r.measured_text = "none";
    r.why = "no row in the window [" + secs(w.a) + ", " + secs(w.b) + "]";
    return r;
  }
  const double mean = sum / static_cast<double>(n);
  double v = mean;
  switch (e.stat) {
    case ExpectStat::kMean:
      v = mean;
      break;
    case ExpectStat::kMin:
      v = lo;
      break;
    case ExpectStat::kMax:
      v = hi;
      break;
    case ExpectStat::kRms:
      v = std::sqrt(sq / static_cast<double>(n));
      break;
    case ExpectStat::kStd: {
      // A second pass over the window (the one-pass form cancels badly on a large mean).
      double d2 = 0;
      for (std::size_t j = static_cast<std::size_t>(first), k = 0; k < n; ++j, ++k)
        d2 += (value(s, e, j) - mean) * (value(s, e, j) - mean);
      v = std::sqrt(d2 / static_cast<double>(n));
      break;
    }
    case ExpectStat::kFinal:
      v = last;
      break;
  }
  r.measured = v;
  r.measured_text = num(v, e.unit);
  if (!std::isfinite(v)) {
    r.state = ExpectState::kFail;
    r.why = "the column was not recorded";
    return r;
  }
  const bool ok = within(e, v);
  // An open window's min can only fall and max only rise: past a bound they fail at once.
  const bool settled_fail = (e.stat == ExpectStat::kMin && e.min && v < *e.min) ||
                            (e.stat == ExpectStat::kMax && e.max && v > *e.max);
  r.state = !w.open ? (ok ? ExpectState::kPass : ExpectState::kFail)
                    : (settled_fail ? ExpectState::kFail : ExpectState::kPending);
  return r;
}

ExpectResult judgeMetric(const Expectation& e, const RunMetrics& m, bool complete) {
  ExpectResult r;
  std::optional<double> v;
  const std::string axis(control::kTaskAxisNames[static_cast<std::size_t>(e.axis)]);
  if (e.metric == "contact_losses") {
    v = m.contact_losses;
  } else if (e.metric == "first_contact") {
    v = m.first_contact;
    if (!v) r.why = "the tool never touched the surface";
  } else if (const AxisMetrics* a = m.axis(e.axis)) {
    v = axisMetric(*a, e.metric);
    if (!v)
      r.why = e.metric == "overshoot"     ? "the step is below 0.5 N (no overshoot measured)"
              : e.metric == "settle_time" ? "the force never settled in its band"
                                          : "no value";
  } else {
    r.why = axis + " was never force controlled";
  }
  r.measured = v;
  r.measured_text = v ? num(*v, e.unit) : "none";
  const bool ok = v && within(e, *v);
  if (complete) {
    r.state = ok ? ExpectState::kPass : ExpectState::kFail;
  } else {
    // Contact losses only grow: past the maximum they fail now.
    const bool past = e.metric == "contact_losses" && e.max && v && *v > *e.max;
    r.state = past ? ExpectState::kFail : ExpectState::kPending;
  }
  return r;
}

ExpectResult judgeCount(const Expectation& e, const RunSignals& s, bool complete) {
  ExpectResult r;
  const auto n = static_cast<double>(eventRows(s, e.counted).size());
  r.measured = n;
  r.measured_text = num(n, "");
  const bool ok = within(e, n);
  if (complete)
    r.state = ok ? ExpectState::kPass : ExpectState::kFail;
  else
    r.state = (e.max && n > *e.max) ? ExpectState::kFail : ExpectState::kPending;
  return r;
}

ExpectResult judgeStop(const Expectation& e, const RunSignals& s, bool complete) {
  ExpectResult r;
  const Window w = windowOf(e, s, complete);
  if (!w.problem.empty()) return unjudged(w);
  const RunSignals::Stop* in = nullptr;
  const RunSignals::Stop* match = nullptr;
  for (const auto& st : s.stops) {
    const double t = s.t[st.row];
    if (t < w.a - 1e-9 || t > w.b + 1e-9) continue;
    if (!in) in = &st;
    if (!match && (e.reason == "any" || st.reason == e.reason)) match = &st;
  }
  auto said = [&](const RunSignals::Stop& st) {
    r.measured = s.t[st.row];
    r.measured_text = st.reason + " at " + secs(s.t[st.row]);
  };
  if (e.stop_none) {
    if (in) {
      said(*in);
      r.state = ExpectState::kFail;
    } else {
      r.measured_text = "none";
      r.state = w.open ? ExpectState::kPending : ExpectState::kPass;
    }
    return r;
  }
  if (match) {
    said(*match);
    r.state = ExpectState::kPass;
    return r;
  }
  if (in) {
    said(*in);
    r.why = "another reason";
  } else {
    r.measured_text = "none";
    r.why = "no safety stop in the window";
  }
  r.state = w.open ? ExpectState::kPending : ExpectState::kFail;
  return r;
}

}  // namespace

bool expectNeedsAllSignals(const std::vector<Expectation>& ex) {
  for (const Expectation& e : ex) {
    if (e.kind != ExpectKind::kSignal) continue;
    const std::string_view c = kExpectColumns[static_cast<std::size_t>(e.column)].name;
    if (c != "RefForc" && c != "MezForc" && c != "TrueForc" && c != "SHybrid" && c != "contact")
      return true;
  }
  return false;
}

std::vector<std::size_t> eventRows(const RunSignals& s, ExpectEvent e) {
  std::vector<std::size_t> rows;
  const std::size_t n = s.size();
  switch (e) {
    case ExpectEvent::kSwitch:
    case ExpectEvent::kGains: {
      const auto want = static_cast<std::uint8_t>(
          e == ExpectEvent::kSwitch ? control::act::Event::kSwitch : control::act::Event::kGains);
      for (std::size_t j = 0; j < s.event.size() && j < n; ++j)
        if (s.event[j] == want) rows.push_back(j);
      break;
    }
    case ExpectEvent::kModeSwitch:
      for (std::size_t j = 0; j < n; ++j) {
        const std::uint8_t prev = j > 0 ? s.shybrid[j - 1] : 0;
        for (int k = std::popcount(static_cast<unsigned>(prev ^ s.shybrid[j])); k > 0; --k)
          rows.push_back(j);
      }
      break;
    case ExpectEvent::kSafetyStop:
      for (const auto& st : s.stops) rows.push_back(st.row);
      break;
    case ExpectEvent::kContact:
      for (std::size_t j = 0; j < n; ++j)
        if (s.contact[j] && (j == 0 || !s.contact[j - 1])) rows.push_back(j);
      break;
    case ExpectEvent::kContactLoss:
      for (std::size_t j = 1; j < n; ++j)
        if (s.contact[j - 1] && !s.contact[j]) rows.push_back(j);
      break;
  }
  return rows;
}

std::vector<ExpectResult> evaluateExpectations(const std::vector<Expectation>& ex,
                                               const RunSignals& s, const RunMetrics& m,
                                               bool complete) {
  std::vector<ExpectResult> out;
  out.reserve(ex.size());
  for (const Expectation& e : ex) {
    ExpectResult r;
    if (s.size() == 0) {
      r.state = complete ? ExpectState::kFail : ExpectState::kPending;
      r.measured_text = "none";
      r.why = "the run has no rows";
    } else {
      switch (e.kind) {
        case ExpectKind::kMetric:
          r = judgeMetric(e, m, complete);
          break;
        case ExpectKind::kSignal:
          r = judgeSignal(e, s, complete);
          break;
        case ExpectKind::kCount:
          r = judgeCount(e, s, complete);
          break;
        case ExpectKind::kSafetyStop:
          r = judgeStop(e, s, complete);
          break;
      }
    }
    r.line = e.line;
    r.text = e.text;
    out.push_back(std::move(r));
  }
  return out;
}

ExpectTally tally(const std::vector<ExpectResult>& r) {
  ExpectTally t;
  for (const ExpectResult& x : r) {
    if (x.state == ExpectState::kPass) ++t.met;
    if (x.state == ExpectState::kPending) ++t.pending;
    if (x.state == ExpectState::kFail) {
      ++t.failed;
      if (!t.first_failed) t.first_failed = &x;
    }
  }
  return t;
}

std::string expectSummary(const std::vector<ExpectResult>& r) {
  if (r.empty()) return {};
  const ExpectTally t = tally(r);
  if (t.first_failed) {
    const ExpectResult& f = *t.first_failed;
    std::string s = "expectation failed (line " + std::to_string(f.line) + "): " + f.text +
                    "; measured " + f.measured_text;
    if (!f.why.empty()) s += " (" + f.why + ")";
    if (t.failed > 1) s += "; " + std::to_string(t.failed - 1) + " more failed";
    return s;
  }
  std::string s = std::to_string(t.met) + "/" + std::to_string(r.size()) + " expectations met";
  if (t.pending > 0) s += ", " + std::to_string(t.pending) + " not judged (the run did not end)";
  return s;
}

bool stopExpected(const std::vector<Expectation>& ex, const std::vector<ExpectResult>& r) {
  for (std::size_t i = 0; i < ex.size() && i < r.size(); ++i)
    if (ex[i].kind == ExpectKind::kSafetyStop && !ex[i].stop_none &&
        r[i].state == ExpectState::kPass)
      return true;
  return false;
}

}  // namespace forcelab::app::analysis
