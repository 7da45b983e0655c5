// The `expect:` list's parser: every field checked at load, one message per problem.
#include "app/config/expectations.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "app/config/scenario.hpp"
#include "control/model/paper_signals.hpp"
#include "control/stack/safety_filter.hpp"

namespace forcelab::app {

Override dropExpectations() { return Override{"--no-expect", "expect", ""}; }

std::string ordinal(int i) {
  const int n = i + 1;
  const char* suffix = (n % 100 >= 11 && n % 100 <= 13) ? "th"
                       : n % 10 == 1                    ? "st"
                       : n % 10 == 2                    ? "nd"
                       : n % 10 == 3                    ? "rd"
                                                        : "th";
  return std::to_string(n) + suffix;
}

std::string_view statName(ExpectStat s) { return kExpectStatNames[static_cast<std::size_t>(s)]; }

std::string_view eventName(ExpectEvent e) {
  for (const auto& n : kExpectEvents)
    if (n.event == e) return n.name;
  return "?";
}

std::string_view stateName(ExpectState s) {
  switch (s) {
    case ExpectState::kPending:
      return "pending";
    case ExpectState::kPass:
      return "pass";
    case ExpectState::kFail:
      return "fail";
  }
  return "pending";
}

namespace {

using namespace cfg;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v == 0 ? 0.0 : v);
  return buf;
}

std::string join(auto first, auto last) {
  std::string s;
  for (auto it = first; it != last; ++it) s += (s.empty() ? "" : ", ") + std::string(*it);
  return s;
}

std::string reasonList() {
  std::string s = "none, any";
  for (int r = 1; r < control::kSafetyReasons; ++r)
    s += ", " + std::string(control::safetyReasonName(static_cast<control::SafetyReason>(r)));
  return s;
}

/// A window bound: a number, `end` or `end-X` (X >= 0).
ExpectTime timeOf(const Val& v) {
  const std::string allowed = "a number of s, end or end-X (X s before the run's last row)";
  if (!v.node.IsScalar()) v.fail(found(v.node), allowed);
  std::string t = v.node.Scalar();
  std::string compact;
  for (char c : t)
    if (c != ' ') compact += c;
  ExpectTime out;
  if (compact.rfind("end", 0) == 0) {
    out.from_end = true;
    if (compact.size() == 3) return out;
    double x = 0;
    if (compact[3] != '-' || !parseDouble(compact.substr(4), x) || !std::isfinite(x) || x < 0)
      v.fail(found(v.node), allowed);
    out.value = -x;
    return out;
  }
  double x = 0;
  if (!parseDouble(t, x) || !std::isfinite(x)) v.fail(found(v.node), allowed);
  out.value = x;
  return out;
}

std::string timeText(const ExpectTime& t, bool offset) {
  if (t.from_end) return t.value == 0 ? "end" : "end-" + num(-t.value);
  return offset && t.value > 0 ? "+" + num(t.value) : num(t.value);
}

/// A copy of `n` without the reader's line tags (yaml_load.hpp): the source a writer copies.
YAML::Node untagged(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  if (n.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const YAML::Node& x : n) out.push_back(untagged(x));
    return out;
  }
  if (n.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (auto it = n.begin(); it != n.end(); ++it) out[it->first.Scalar()] = untagged(it->second);
    return out;
  }
  return YAML::Node(YAML::NodeType::Null);
}

struct EntryParser {
  explicit EntryParser(const Scenario& sc) : s(sc) {}
  const Scenario& s;
  Expectation e;
  std::optional<Val> min_v, max_v, near_v, tol_v, equal_v, from_v, to_v, last_v, index_v, axis_v,
      joint_v, after_v, stat_v;

  [[nodiscard]] double lastRowT() const {
    // The run's last row: cycles at k / rate, k < floor(duration x rate) + 1 (Simulation).
    return std::floor(s.duration * s.rates.control + 1e-9) / s.rates.control;
  }

  void kindOf(const Val& entry) {
    int kinds = 0;
    for (auto it = entry.node.begin(); it != entry.node.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string k = it->first.Scalar();
      if (k == "metric" || k == "signal" || k == "count" || k == "safety_stop") {
        ++kinds;
        e.kind = k == "metric"   ? ExpectKind::kMetric
                 : k == "signal" ? ExpectKind::kSignal
                 : k == "count"  ? ExpectKind::kCount
                                 : ExpectKind::kSafetyStop;
      }
    }
    if (kinds != 1)
      entry.fail(kinds == 0 ? "an entry without metric, signal, count or safety_stop"
                            : "an entry with more than one of metric, signal, count, safety_stop",
                 "a map with one of metric, signal, count or safety_stop (README \"Scenarios as "
                 "tests\")");
  }

  std::vector<std::string_view> allowed() const {
    std::vector<std::string_view> out;
    for (const auto& f : kExpectFields) {
      const bool takes = (e.kind == ExpectKind::kMetric && f.metric) ||
                         (e.kind == ExpectKind::kSignal && f.signal) ||
                         (e.kind == ExpectKind::kCount && f.count) ||
                         (e.kind == ExpectKind::kSafetyStop && f.safety_stop);
      if (takes) out.push_back(f.name);
    }
    return out;
  }

  int forceAxisOf(const Val* v) {
    std::string list;
    int first = -1;
    for (int a = 0; a < control::kAxes; ++a) {
      if (!s.hybrid.force_axes[static_cast<std::size_t>(a)]) continue;
      if (first < 0) first = a;
      list += (list.empty() ? "" : ", ") + std::string(control::kTaskAxisNames[a]);
    }
    if (!v) {
      if (first < 0)
        throw Fail{key, line,
                   "found no force axis, so a metric has no axis to be measured on; allowed a "
                   "metric with at least one of hybrid.force_axes"};
      return first;
    }
    const std::string name = text(*v, "one of x, y, z, rx, ry, rz");
    int axis = -1;
    for (int a = 0; a < control::kAxes; ++a)
      if (control::kTaskAxisNames[a] == name) axis = a;
    if (axis < 0) v->fail(found(v->node), "one of x, y, z, rx, ry, rz");
    if (!s.hybrid.force_axes[static_cast<std::size_t>(axis)])
      v->fail("'" + name +
                  "', which hybrid.force_axes does not hold (it is never force "
                  "controlled, so it has no metrics)",
              list.empty() ? std::string("a force axis (hybrid.force_axes is empty)")
                           : "one of " + list);
    return axis;
  }

  void metric(const Val& v) {
    const std::string name = text(v, join(kMetricNames.begin(), kMetricNames.end()));
    for (std::size_t i = 0; i < kMetricNames.size(); ++i)
      if (kMetricNames[i] == name) {
        e.metric = name;
        e.unit = std::string(kMetricUnits[i]);
      }
    if (e.metric.empty())
      v.fail(found(v.node), "one of " + join(kMetricNames.begin(), kMetricNames.end()));
  }

  void signal(const Val& v) {
    std::string names;
    for (const auto& c : kExpectColumns) names += (names.empty() ? "" : ", ") + std::string(c.name);
    const std::string name = text(v, "one of " + names);
    for (std::size_t i = 0; i < kExpectColumns.size(); ++i)
      if (kExpectColumns[i].name == name) e.column = static_cast<int>(i);
    if (e.column < 0) v.fail(found(v.node), "a log column, one of " + names);
  }

  void count(const Val& v) {
    std::string names;
    for (const auto& n : kExpectEvents) names += (names.empty() ? "" : ", ") + std::string(n.count);
    const std::string name = text(v, "one of " + names);
    bool ok = false;
    for (const auto& n : kExpectEvents)
      if (n.count == name) {
        e.counted = n.event;
        e.metric = name;
        ok = true;
      }
    if (!ok) v.fail(found(v.node), "one of " + names);
  }

  void safetyStop(const Val& v) {
    const std::string w = text(v, reasonList());
    if (w == "none") {
      e.stop_none = true;
      return;
    }
    if (w == "any") {
      e.reason = w;
      return;
    }
    for (int r = 1; r < control::kSafetyReasons; ++r)
      if (control::safetyReasonName(static_cast<control::SafetyReason>(r)) == w) e.reason = w;
    if (e.reason.empty()) v.fail(found(v.node), "one of " + reasonList());
  }

  ExpectEvent eventOf(const Val& v) const {
    std::string names;
    for (const auto& n : kExpectEvents) names += (names.empty() ? "" : ", ") + std::string(n.name);
    const std::string w = text(v, "one of " + names);
    for (const auto& n : kExpectEvents)
      if (n.name == w) return n.event;
    v.fail(found(v.node), "one of " + names);
  }

  /// The scenario's own events of a kind known at load (switch, gain change): their times.
  std::vector<double> scenarioEvents(ExpectEvent ev) const {
    std::vector<double> out;
    for (const Event& x : s.events) {
      if (ev == ExpectEvent::kSwitch && x.controller) out.push_back(x.t);
      // An event that switches and sets gains logs the switch (one event a log row).
      if (ev == ExpectEvent::kGains && !x.controller && !x.gains.empty()) out.push_back(x.t);
    }
    return out;
  }

  void bounds() {
    if (e.kind == ExpectKind::kSafetyStop) return;
    const std::string shape = e.kind == ExpectKind::kCount
                                  ? "min and/or max, near with tol, or equal"
                                  : "min and/or max, or near with tol";
    if (min_v) e.min = number(*min_v, expectRange("min"));
    if (max_v) e.max = number(*max_v, expectRange("max"));
    if (near_v) e.near = number(*near_v, expectRange("near"));
    if (tol_v) e.tol = number(*tol_v, expectRange("tol"));
    if (equal_v) {
      const double n = static_cast<double>(integer(*equal_v, expectRange("equal")));
      if (min_v || max_v || near_v || tol_v)
        equal_v->fail("equal with other bounds", "equal alone, or " + shape);
      e.min = n;
      e.max = n;
    }
    if (near_v && !tol_v) near_v->fail("near without tol", "near with tol (the tolerance)");
    if (tol_v && !near_v) tol_v->fail("tol without near", "tol with near (the value expected)");
    if (near_v && (min_v || max_v))
      near_v->fail("near with min or max", "either min and/or max, or near with tol");
    if (!min_v && !max_v && !near_v && !equal_v)
      throw Fail{key, line, "found an entry without a bound; allowed " + shape};
    if (e.min && e.max && *e.min > *e.max)
      max_v->fail("max " + num(*e.max) + " below min " + num(*e.min), "max >= min");
  }

  void window() {
    if (e.kind != ExpectKind::kSignal && e.kind != ExpectKind::kSafetyStop) return;
    if (last_v) {
      if (from_v || to_v) last_v->fail("last with from or to", "last alone, or from and/or to");
      if (after_v) last_v->fail("last with after", "from and/or to with after");
      const double x = number(*last_v, expectRange("last"));
      if (x > s.duration)
        last_v->fail(num(x) + " s, longer than the run (duration " + num(s.duration) + " s)",
                     "at most the duration");
      e.from = ExpectTime{-x, true};
      e.to = ExpectTime{0, true};
    }
    if (from_v) e.from = timeOf(*from_v);
    if (to_v) e.to = timeOf(*to_v);
    if (index_v && !after_v) index_v->fail("index without after", "index with after: EVENT");
    if (after_v) {
      e.after = eventOf(*after_v);
      if (index_v) e.index = static_cast<int>(integer(*index_v, expectRange("index")));
    }
    // What can be checked now: the times of absolute bounds (and of offsets from a switch or gain
    // change, whose times the scenario's events give) against [0, duration].
    std::optional<double> base = 0.0;
    if (e.after) {
      base.reset();
      if (*e.after == ExpectEvent::kSwitch || *e.after == ExpectEvent::kGains) {
        const std::vector<double> ts = scenarioEvents(*e.after);
        if (static_cast<std::size_t>(e.index) >= ts.size()) {
          const Val& at = index_v ? *index_v : *after_v;
          at.fail("the " + ordinal(e.index) + " " + std::string(eventName(*e.after)) +
                      " event, which the run cannot reach (the scenario's events hold " +
                      std::to_string(ts.size()) + ")",
                  ts.empty() ? std::string("an event the scenario's events: make happen")
                             : "an index in 0.." + std::to_string(ts.size() - 1));
        }
        base = ts[static_cast<std::size_t>(e.index)];
      }
    }
    const double t_last = lastRowT();
    auto at = [&](const std::optional<ExpectTime>& t, double dflt) -> std::optional<double> {
      if (!t) return dflt;
      if (t->from_end) return t_last + t->value;
      if (!base) return std::nullopt;
      return *base + t->value;
    };
    const std::optional<double> a = at(e.from, base ? *base : 0.0), b = at(e.to, t_last);
    const Val& wv = from_v ? *from_v : to_v ? *to_v : last_v ? *last_v : *after_v;
    auto outside = [&](const Val& v, double t) {
      v.fail("a window bound at " + num(t) + " s, outside the run",
             "a time in [0, " + num(s.duration) + "] s (the duration)" +
                 (e.after ? std::string(" once added to the event's time") : std::string()));
    };
    if (from_v && a && (*a < -1e-9 || *a > s.duration + 1e-9)) outside(*from_v, *a);
    if (to_v && b && (*b < -1e-9 || *b > s.duration + 1e-9)) outside(*to_v, *b);
    if (from_v || to_v || last_v) {
      if (a && b && !(*a < *b)) {
        wv.fail("a window from " + num(*a) + " s to " + num(*b) + " s", "from before to");
      }
      // It must hold a control cycle (rows at k / rate).
      if (a && b) {
        const double rate = s.rates.control;
        const double k0 = std::ceil(std::max(*a, 0.0) * rate - 1e-6);
        const double k1 = std::floor(std::min(*b, t_last) * rate + 1e-6);
        if (k0 > k1)
          wv.fail("a window [" + num(*a) + ", " + num(*b) + "] s that holds no control cycle (" +
                      num(rate) + " Hz)",
                  "a window at least one control period long");
      }
    }
  }

  void describe() {
    std::string axis_name =
        e.axis >= 0 && e.kind != ExpectKind::kSignal
            ? std::string(control::kTaskAxisNames[static_cast<std::size_t>(e.axis)])
            : "";
    std::string what;
    switch (e.kind) {
      case ExpectKind::kMetric:
        what = e.metric == "contact_losses" || e.metric == "first_contact"
                   ? e.metric
                   : e.metric + " " + axis_name;
        break;
      case ExpectKind::kSignal: {
        const ExpectColumn& c = kExpectColumns[static_cast<std::size_t>(e.column)];
        what = std::string(statName(e.stat)) + " " + std::string(c.name);
        if (c.shape == ColumnShape::kAxis)
          what += " " + std::string(control::kTaskAxisNames[static_cast<std::size_t>(e.axis)]);
        else if (c.shape == ColumnShape::kJoint)
          what += "[" + std::to_string(e.axis) + "]";
        break;
      }
      case ExpectKind::kCount:
        what = e.metric;
        break;
      case ExpectKind::kSafetyStop:
        what = e.stop_none         ? "no safety stop"
               : e.reason == "any" ? "a safety stop"
                                   : "safety stop '" + e.reason + "'";
        break;
    }
    // The window.
    std::string win;
    if (e.kind == ExpectKind::kSignal || e.kind == ExpectKind::kSafetyStop) {
      const bool offset = e.after.has_value();
      if (last_v) {
        win = " over the last " + num(-e.from->value) + " s";
      } else if (e.from || e.to || e.after) {
        const std::string a = e.from ? timeText(*e.from, offset) : offset ? "0" : "0";
        const std::string b = e.to ? timeText(*e.to, offset) : "end";
        win = std::string(e.kind == ExpectKind::kSafetyStop ? " in" : " over") + " [" + a + ", " +
              b + "] s";
        if (e.after)
          win += " from the " + ordinal(e.index) + " " + std::string(eventName(*e.after));
      }
    }
    std::string bound;
    const std::string u = e.unit.empty() ? "" : " " + e.unit;
    if (e.near) {
      bound = " = " + num(*e.near) + " +- " + num(*e.tol) + u;
    } else if (e.min && e.max) {
      bound = *e.min == *e.max ? " = " + num(*e.min) + u
                               : " in [" + num(*e.min) + ", " + num(*e.max) + "]" + u;
    } else if (e.min) {
      bound = " >= " + num(*e.min) + u;
    } else if (e.max) {
      bound = " <= " + num(*e.max) + u;
    }
    e.text = what + win + bound;
  }

  std::string key;
  int line = 0;

  Expectation parse(const Val& entry) {
    key = entry.key;
    line = entry.line();
    e.line = line;
    if (!entry.node.IsMap())
      entry.fail(found(entry.node),
                 "a map with one of metric, signal, count or safety_stop (README \"Scenarios as "
                 "tests\")");
    kindOf(entry);
    {
      YAML::Emitter out;
      out << YAML::Flow << untagged(entry.node);
      e.source = out.c_str();
    }
    forEach(entry, allowed(), [&](const std::string& k, const Val& v) {
      if (k == "metric")
        metric(v);
      else if (k == "signal")
        signal(v);
      else if (k == "count")
        count(v);
      else if (k == "safety_stop")
        safetyStop(v);
      else if (k == "axis")
        axis_v = v;
      else if (k == "joint")
        joint_v = v;
      else if (k == "stat")
        stat_v = v;
      else if (k == "from")
        from_v = v;
      else if (k == "to")
        to_v = v;
      else if (k == "last")
        last_v = v;
      else if (k == "after")
        after_v = v;
      else if (k == "index")
        index_v = v;
      else if (k == "min")
        min_v = v;
      else if (k == "max")
        max_v = v;
      else if (k == "near")
        near_v = v;
      else if (k == "tol")
        tol_v = v;
      else if (k == "equal")
        equal_v = v;
    });
    if (e.kind == ExpectKind::kMetric) {
      // contact_losses and first_contact are the run's (the same on every axis): no axis needed.
      const bool run_level = e.metric == "contact_losses" || e.metric == "first_contact";
      if (run_level && !axis_v) {
        e.axis = 2;
        for (int a = control::kAxes - 1; a >= 0; --a)
          if (s.hybrid.force_axes[static_cast<std::size_t>(a)]) e.axis = a;
      } else {
        e.axis = forceAxisOf(axis_v ? &*axis_v : nullptr);
      }
      if (e.axis >= 3 && (e.unit == "N")) e.unit = "N m";
    } else if (e.kind == ExpectKind::kSignal) {
      const ExpectColumn& c = kExpectColumns[static_cast<std::size_t>(e.column)];
      const std::string col(c.name);
      if (c.shape == ColumnShape::kAxis) {
        if (joint_v) joint_v->fail("joint on " + col + ", a column per task axis", "axis: NAME");
        if (!axis_v)
          throw Fail{key, line,
                     "found " + col + " without axis; allowed axis: x, y, z, rx, ry or rz"};
        const std::string name = text(*axis_v, "one of x, y, z, rx, ry, rz");
        for (int a = 0; a < control::kAxes; ++a)
          if (control::kTaskAxisNames[a] == name) e.axis = a;
        if (e.axis < 0) axis_v->fail(found(axis_v->node), "one of x, y, z, rx, ry, rz");
        e.unit = std::string(e.axis < 3 ? c.unit : c.rot_unit);
      } else if (c.shape == ColumnShape::kJoint) {
        if (axis_v) axis_v->fail("axis on " + col + ", a column per joint", "joint: INDEX");
        if (!joint_v)
          throw Fail{key, line,
                     "found " + col + " without joint; allowed joint: 0.." +
                         std::to_string(s.arm.joints() - 1)};
        e.axis = static_cast<int>(integer(*joint_v, expectRange("joint")));
        if (e.axis >= s.arm.joints())
          joint_v->fail("joint " + std::to_string(e.axis) + " on an arm of " +
                            std::to_string(s.arm.joints()) + " joints",
                        "a joint in 0.." + std::to_string(s.arm.joints() - 1));
        e.unit = std::string(c.unit);
      } else {
        if (axis_v) axis_v->fail("axis on " + col + ", a single column", "no axis or joint");
        if (joint_v) joint_v->fail("joint on " + col + ", a single column", "no axis or joint");
        e.unit = std::string(c.unit);
      }
      if (!stat_v)
        throw Fail{key, line,
                   "found a signal without stat; allowed stat: " +
                       join(kExpectStatNames.begin(), kExpectStatNames.end())};
      const std::string st = text(*stat_v, "one of mean, min, max, rms, std, final");
      bool ok = false;
      for (std::size_t i = 0; i < kExpectStatNames.size(); ++i)
        if (kExpectStatNames[i] == st) {
          e.stat = static_cast<ExpectStat>(i);
          ok = true;
        }
      if (!ok)
        stat_v->fail(found(stat_v->node),
                     "one of " + join(kExpectStatNames.begin(), kExpectStatNames.end()));
    }
    bounds();
    window();
    describe();
    return e;
  }
};

}  // namespace

std::vector<Expectation> parseExpectations(const Val& list, const Scenario& s) {
  std::vector<Expectation> out;
  if (list.node.IsNull()) return out;
  if (!list.node.IsSequence())
    list.fail(found(list.node),
              "a list of checks, each a map with one of metric, signal, count or safety_stop");
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    EntryParser p(s);
    out.push_back(p.parse(list.at(i)));
  }
  return out;
}

}  // namespace forcelab::app
