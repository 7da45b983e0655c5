#include "app/front/reference.hpp"

#ifdef FORCELAB_HAVE_UI

#include <cstdio>
#include <limits>
#include <optional>

#include "app/front/report.hpp"

namespace forcelab::app {

ui::ReferenceRun referenceOf(analysis::RunSignals&& s, std::string name) {
  ui::ReferenceRun r;
  r.name = std::move(name);
  r.t = std::move(s.t);
  r.ref = std::move(s.ref);
  r.mez = std::move(s.mez);
  r.tru = std::move(s.tru);
  r.shybrid = std::move(s.shybrid);
  if (s.all_signals) {
    r.filt = std::move(s.filt);
    r.fdot = std::move(s.fdot);
    r.xvel = std::move(s.xvel);
    r.pos = std::move(s.pos);
  }
  // A column not read (only the forces were) is NaN, which the plots skip: every column has the
  // length of t, as the plots index them by t's rows.
  for (std::size_t k = 0; k < 6; ++k)
    for (auto* v : {&r.filt[k], &r.fdot[k], &r.xvel[k], &r.pos[k]})
      if (v->size() != r.t.size()) v->assign(r.t.size(), std::numeric_limits<float>::quiet_NaN());
  return r;
}

namespace {

std::string opt(const std::optional<double>& v, const char* f, const std::string& none) {
  return v ? fmt(f, *v) : std::string(none);
}

}  // namespace

std::vector<ui::MetricRow> metricRows(const analysis::RunMetrics& live,
                                      const analysis::RunMetrics* ref) {
  std::vector<ui::MetricRow> rows;
  auto add = [&](std::string name, auto&& value) {
    rows.push_back({std::move(name), value(live), ref ? value(*ref) : std::string()});
  };
  using M = analysis::RunMetrics;
  add("up to t", [](const M& m) { return fmt("%.2f s", m.duration); });
  add("safety stop", [](const M& m) {
    return m.safety_stop ? *m.safety_stop + fmt(" at %.2f s", m.safety_t) : std::string("none");
  });
  add("first contact", [](const M& m) { return opt(m.first_contact, "%.3f s", "none"); });
  add("contact losses", [](const M& m) { return std::to_string(m.contact_losses); });
  for (int ax = 0; ax < 6; ++ax) {
    if (!live.axis(ax) && !(ref && ref->axis(ax))) continue;
    const std::string a(control::kTaskAxisNames[static_cast<std::size_t>(ax)]);
    const bool rot = ax >= 3;
    const char* fu = rot ? "%.3f N m" : "%.3f N";
    auto per = [&](const char* what, auto&& value) {
      add(a + " " + what, [&](const M& m) {
        const analysis::AxisMetrics* x = m.axis(ax);
        return x ? value(*x) : std::string("-");
      });
    };
    using A = analysis::AxisMetrics;
    per("peak force", [&](const A& x) { return fmt(fu, x.peak_force); });
    // A step without a measure says why instead of a number (analysis/metrics.hpp).
    auto none = [](const A& x, const char* otherwise) {
      return x.why.empty() ? std::string(otherwise) : "none (" + x.why + ")";
    };
    per("overshoot", [&](const A& x) { return opt(x.overshoot, "%.1f %%", none(x, "none")); });
    per("settle time",
        [&](const A& x) { return opt(x.settle_time, "%.3f s", none(x, "not settled")); });
    per("steady error", [&](const A& x) { return opt(x.steady_error, fu, none(x, "none")); });
    per("ringing rms", [&](const A& x) { return opt(x.ringing_rms, fu, none(x, "none")); });
  }
  return rows;
}

std::string runName(const analysis::RunSignals& s, const std::string& what) {
  std::string n;
  for (const auto& c : s.controllers) n += (n.empty() ? "" : " + ") + c;
  if (n.empty()) n = "no rows";
  n += ", " + what;
  if (!s.t.empty()) n += fmt(", %.1f s", s.t.back());
  return n;
}

}  // namespace forcelab::app

#endif
