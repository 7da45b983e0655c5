// The key table's helpers that need no template (see key_table.hpp).
#include "app/config/key_table.hpp"

#include <cstdio>
#include <set>

#include "app/config/scenario_keys.hpp"

namespace forcelab::app::keys {

int Ctx::lineOf(std::string_view key, int fallback) const {
  if (lines == nullptr) return fallback;
  if (const auto it = lines->find(key); it != lines->end()) return it->second;
  const std::size_t dot = key.rfind('.');
  if (dot != std::string_view::npos) {
    if (const auto it = lines->find(key.substr(0, dot)); it != lines->end()) return it->second;
  }
  return fallback;
}

void Out::number(double v) {
  e << yamlNumber(v);
  ++nodes;
}
void Out::text(const std::string& s) {
  e << s;
  ++nodes;
}
void Out::flag(bool b) {
  e << b;
  ++nodes;
}
void Out::key(std::string_view k) {
  e << YAML::Key << std::string(k) << YAML::Value;
  ++nodes;
}

std::string numberText(double v) { return yamlNumber(v); }

std::string joinNames(std::span<const std::string_view> names, std::string_view sep) {
  std::string s;
  for (const std::string_view n : names) {
    if (!s.empty()) s += sep;
    s += n;
  }
  return s;
}

void checkStop() {
  if (yamlStopRequested()) throw cfg::Fail{"", 0, "interrupted by a stop signal while reading"};
}

std::string strategyNames() {
  std::string s;
  for (const auto& info : control::strategies())
    s += (s.empty() ? "" : ", ") + std::string(info.type);
  return s;
}

namespace {

std::string gainNames(const control::StrategyInfo& info, int joints) {
  std::string list;
  for (const auto& p : info.params)
    if (p.appliesTo(joints)) list += (list.empty() ? "" : ", ") + std::string(p.name);
  return list.empty() ? std::string("none") : list;
}

/// One gain's value: a number, or a list of its size (control::scalarFill's rule for a number).
control::GainValue gainValue(const cfg::Val& v, const control::ParamSpec& spec, int joints) {
  const int n = spec.size(joints);
  std::string msg;
  const std::string unit_suffix = spec.unit.empty() ? "" : " " + std::string(spec.unit);
  char range[96];
  std::snprintf(range, sizeof range, "a number in [%g, %g]%s", spec.min, spec.max,
                unit_suffix.c_str());
  auto one = [&](const cfg::Val& e) {
    double x = 0;
    if (!e.node.IsScalar() || !cfg::parseDouble(e.node.Scalar(), x))
      e.fail(cfg::found(e.node), range);
    control::GainValue single(1);
    single[0] = x;
    control::ParamSpec scalar_spec = spec;
    scalar_spec.shape = control::GainShape::kScalar;
    if (!control::validateParam(scalar_spec, single, joints, msg)) e.fail(msg);
    return x;
  };
  control::GainValue value(n);
  const bool list_ok = spec.shape != control::GainShape::kScalar;
  if (list_ok && v.node.IsSequence() && v.node.size() == static_cast<std::size_t>(n)) {
    for (int i = 0; i < n; ++i) value[i] = one(v.at(static_cast<std::size_t>(i)));
  } else if (v.node.IsScalar() && spec.shape != control::GainShape::kVector) {
    // One number: control::scalarFill's rule ("Kv: 10" sets x, y, z to 10 N s/m and leaves
    // the rotational axes at their defaults).
    value = control::scalarFill(spec, control::defaultValue(spec, joints), one(v));
  } else {
    std::string allowed = spec.shape == control::GainShape::kVector
                              ? "a list of " + std::to_string(n) + " numbers, each " + range
                              : std::string(range);
    if (spec.shape == control::GainShape::kTask)
      allowed += " or a list of 6 of them (x y z rx ry rz)";
    else if (spec.shape == control::GainShape::kJoint)
      allowed += " or a list of " + std::to_string(n) + " of them (one per joint)";
    v.fail(cfg::found(v.node), allowed);
  }
  if (!control::validateParam(spec, value, joints, msg)) v.fail(msg);
  return value;
}

}  // namespace

void readGains(const cfg::Val& m, const control::StrategyInfo& info, int joints,
               std::map<std::string, control::GainValue>& out, std::map<std::string, int>* lines) {
  const std::string list = gainNames(info, joints);
  if (m.node.IsNull()) return;
  if (!m.node.IsMap())
    m.fail(cfg::found(m.node), "a map of gains of '" + std::string(info.type) + "': " + list);
  std::set<std::string> seen;
  for (auto it = m.node.begin(); it != m.node.end(); ++it) {
    const YAML::Node k = it->first;
    const int kl = cfg::lineOf(k, m.line());
    if (!k.IsScalar())
      throw cfg::Fail{m.key, kl,
                      "found a key that is " + cfg::found(k) + "; allowed one of " + list};
    const std::string name = k.Scalar();
    const cfg::Val v{it->second, m.key + "." + cfg::shorten(name), kl};
    const int idx = control::paramIndex(info, name);
    if (idx < 0)
      throw cfg::Fail{v.key, kl,
                      "found a gain that '" + std::string(info.type) +
                          "' does not have; allowed one of " + list};
    if (!seen.insert(name).second)
      throw cfg::Fail{v.key, kl, "found the gain a second time; allowed once"};
    const auto& spec = info.params[static_cast<std::size_t>(idx)];
    if (!spec.appliesTo(joints))
      throw cfg::Fail{v.key, kl,
                      "found a gain of arms of " + std::to_string(spec.min_joints) +
                          " joints or more (the null-space posture task) on a " +
                          std::to_string(joints) + "-joint arm, which has no null space; " +
                          "allowed one of " + list};
    out[name] = gainValue(v, spec, joints);
    if (lines) (*lines)[name] = v.line();
  }
}

void emitGains(Out& out, const control::StrategyInfo& info,
               const std::map<std::string, control::GainValue>& g, int joints) {
  out.e << YAML::Flow << YAML::BeginMap;
  ++out.nodes;
  for (const control::ParamSpec& spec : info.params) {
    const auto it = g.find(std::string(spec.name));
    if (it == g.end() || !spec.appliesTo(joints)) continue;
    out.key(spec.name);
    // A scalar gain as a number, every other as its whole list: read back exactly.
    if (spec.shape == control::GainShape::kScalar) {
      out.number(it->second.size() > 0 ? it->second[0] : 0.0);
    } else {
      emitNumbers(out, it->second, static_cast<int>(it->second.size()));
    }
  }
  out.e << YAML::EndMap;
}

std::optional<YAML::Node> gainList(const control::StrategyInfo& info,
                                   const std::map<std::string, control::GainValue>& g,
                                   const std::string& name, const Ctx& c, const std::string& key,
                                   std::string& why) {
  const int idx = control::paramIndex(info, name);
  if (idx < 0) {
    why = "found a gain that '" + std::string(info.type) + "' does not have; allowed one of " +
          gainNames(info, c.joints());
    return std::nullopt;
  }
  const auto& spec = info.params[static_cast<std::size_t>(idx)];
  if (spec.shape == control::GainShape::kScalar) {
    why = "found an index into '" + name + "', one number; allowed " + key + "=VALUE";
    return std::nullopt;
  }
  control::GainValue v = control::defaultValue(spec, c.joints());
  if (!spec.default_from.empty())
    if (const std::optional<double> d = scenarioNumber(c.s, spec.default_from)) v.setConstant(*d);
  if (const auto it = g.find(name); it != g.end()) v = it->second;
  return numberList(v, static_cast<int>(v.size()));
}

void readAxes(const cfg::Val& v, std::array<bool, control::kAxes>& axes) {
  const std::string allowed = "a list of axis names from x, y, z, rx, ry, rz";
  if (!v.node.IsSequence()) v.fail(cfg::found(v.node), allowed);
  axes.fill(false);
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const cfg::Val e = v.at(i);
    const std::string name = cfg::text(e, "one of x, y, z, rx, ry, rz");
    int axis = -1;
    for (int a = 0; a < control::kAxes; ++a)
      if (control::kTaskAxisNames[static_cast<std::size_t>(a)] == name) axis = a;
    if (axis < 0) e.fail(cfg::found(e.node), "one of x, y, z, rx, ry, rz");
    if (axes[static_cast<std::size_t>(axis)])
      e.fail("'" + name + "' a second time", "each axis once");
    axes[static_cast<std::size_t>(axis)] = true;
  }
}

void readJointInts(const cfg::Val& v, int n, const cfg::Range& r, bool fills,
                   std::array<int, control::kMaxJoints>& out) {
  const auto count = static_cast<std::size_t>(n);
  const std::string allowed = std::string(fills ? "an integer or " : "") + "a list of " +
                              std::to_string(n) + " integers (one per joint of the arm), each " +
                              r.str(true);
  if (fills && v.node.IsScalar()) {
    out.fill(static_cast<int>(cfg::integer(v, r)));
    return;
  }
  if (!v.node.IsSequence() || v.node.size() != count) v.fail(cfg::found(v.node), allowed);
  for (std::size_t i = 0; i < count; ++i) out[i] = static_cast<int>(cfg::integer(v.at(i), r));
}

}  // namespace forcelab::app::keys
