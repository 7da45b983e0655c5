// The mapping file parser, on the shared validation toolkit.
#include "app/input/mapping.hpp"

#include <SDL.h>

#include <algorithm>
#include <set>

#include "control/strategies/strategy.hpp"

namespace forcelab::app {

namespace {

using namespace cfg;

std::string buttonList() {
  std::string s;
  for (int b = 0; b < SDL_CONTROLLER_BUTTON_MAX; ++b)
    s +=
        (s.empty() ? "" : ", ") +
        std::string(SDL_GameControllerGetStringForButton(static_cast<SDL_GameControllerButton>(b)));
  return s;
}

std::string strategyList() {
  std::string s;
  for (const auto& i : control::strategies()) s += (s.empty() ? "" : ", ") + std::string(i.type);
  return s;
}

int button(const Val& v, const std::string& name) {
  const SDL_GameControllerButton b = SDL_GameControllerGetButtonFromString(name.c_str());
  if (b == SDL_CONTROLLER_BUTTON_INVALID || name.empty() || name[0] == '+' || name[0] == '-')
    v.fail("'" + name + "'", "an SDL game controller button: " + buttonList());
  return static_cast<int>(b);
}

int scancode(const Val& v, const std::string& name) {
  const SDL_Scancode sc = SDL_GetScancodeFromName(name.c_str());
  if (sc == SDL_SCANCODE_UNKNOWN)
    v.fail("'" + name + "'",
           "an SDL key name (W, A, Q, 1, Up, Down, Left, Right, PageUp, PageDown, Space, Escape, "
           "Tab, Return, ...)");
  return static_cast<int>(sc);
}

/// A scalar or a list of scalars, each with its own Val.
std::vector<std::pair<std::string, Val>> names(const Val& v) {
  std::vector<std::pair<std::string, Val>> out;
  if (v.node.IsSequence()) {
    for (std::size_t i = 0; i < v.node.size(); ++i) {
      const Val e = v.at(i);
      out.emplace_back(text(e, "a name"), e);
    }
  } else {
    out.emplace_back(text(v, "a name or a list of names"), v);
  }
  return out;
}

int axisIndex(const Val& key_val, const std::string& k) {
  for (int i = 0; i < control::kAxes; ++i)
    if (k == control::kTaskAxisNames[static_cast<std::size_t>(i)]) return i;
  key_val.fail("task axis '" + k + "'", "x, y, z, rx, ry, rz");
}

int actionIndex(const Val& key_val, const std::string& k) {
  for (int i = 0; i < kPadActionCount; ++i)
    if (k == kPadActionNames[static_cast<std::size_t>(i)]) return i;
  key_val.fail("action '" + k + "'",
               "next_strategy, previous_strategy, toggle_switching, zero_sensor, stop");
}

std::string strategyName(const Val& v) {
  const std::string s = text(v, "a strategy: " + strategyList());
  if (control::findStrategy(s) == nullptr) v.fail("'" + s + "'", "a strategy: " + strategyList());
  return s;
}

int strategyIndex(Mapping& m, const std::string& name) {
  auto it = std::find(m.strategies.begin(), m.strategies.end(), name);
  if (it != m.strategies.end()) return static_cast<int>(it - m.strategies.begin());
  m.strategies.push_back(name);
  return static_cast<int>(m.strategies.size()) - 1;
}

AxisTerm term(const Val& v) {
  AxisTerm t;
  Val src = v;
  if (v.node.IsMap()) {
    bool have = false;
    forEach(v, {"source", "scale"}, [&](const std::string& k, const Val& e) {
      if (k == "source") {
        src = e;
        have = true;
      } else {
        t.scale = number(e, closed(-100, 100));
      }
    });
    if (!have) v.fail("no 'source'", "a map {source: NAME, scale: number}");
  }
  const std::string name = text(src, "a stick, trigger or button name");
  std::string bare = name;
  if (bare[0] == '-' || bare[0] == '+') {
    if (bare[0] == '-') t.scale = -t.scale;
    bare = bare.substr(1);
  }
  if (!bare.empty() && bare[0] != '+' && bare[0] != '-') {
    const SDL_GameControllerAxis a = SDL_GameControllerGetAxisFromString(bare.c_str());
    if (a != SDL_CONTROLLER_AXIS_INVALID) {
      t.source = static_cast<int>(a);
      return t;
    }
    const SDL_GameControllerButton b = SDL_GameControllerGetButtonFromString(bare.c_str());
    if (b != SDL_CONTROLLER_BUTTON_INVALID) {
      t.is_button = true;
      t.source = static_cast<int>(b);
      return t;
    }
  }
  src.fail("'" + name + "'",
           "leftx, lefty, rightx, righty, lefttrigger, righttrigger (optionally with a leading "
           "'-') or a button: " +
               buttonList());
}

/// `map` of keys given by name (task axes, actions, buttons): the Val of the key itself.
template <class F>
void eachEntry(const Val& m, const std::string& allowed, F&& fn) {
  if (m.node.IsNull()) return;
  if (!m.node.IsMap()) m.fail(found(m.node), allowed);
  std::set<std::string> seen;
  for (auto it = m.node.begin(); it != m.node.end(); ++it) {
    const int kl = lineOf(it->first, m.line());
    if (!it->first.IsScalar()) throw Fail{m.key, kl, "found a key that is " + found(it->first)};
    const std::string k = it->first.Scalar();
    const Val key_val{it->first, m.key + "." + shorten(k), kl};
    if (!seen.insert(k).second) key_val.fail("the key a second time", "once");
    fn(k, key_val, Val{it->second, m.key + "." + shorten(k), kl});
  }
}

void parse(const Val& root, Mapping& m) {
  if (root.node.IsNull()) return;  // empty file: all defaults
  forEach(root,
          {"deadzone", "trigger_deadzone", "axes", "buttons", "strategies", "select_strategy",
           "keyboard"},
          [&](const std::string& k, const Val& v) {
            if (k == "deadzone") {
              m.deadzone = number(v, closed(0, 0.95));
            } else if (k == "trigger_deadzone") {
              m.trigger_deadzone = number(v, closed(0, 0.95));
            } else if (k == "axes") {
              for (auto& a : m.axes) a.clear();
              eachEntry(v, "a map of task axes",
                        [&](const std::string& name, const Val& kv, const Val& e) {
                          auto& terms = m.axes[static_cast<std::size_t>(axisIndex(kv, name))];
                          if (e.node.IsSequence()) {
                            for (std::size_t j = 0; j < e.node.size(); ++j)
                              terms.push_back(term(e.at(j)));
                          } else if (!e.node.IsNull()) {
                            terms.push_back(term(e));
                          }
                        });
            } else if (k == "strategies") {
              if (!v.node.IsSequence()) v.fail(found(v.node), "a list of strategy names");
              m.strategies.clear();
              for (std::size_t i = 0; i < v.node.size(); ++i) {
                const Val e = v.at(i);
                const std::string s = strategyName(e);
                if (std::find(m.strategies.begin(), m.strategies.end(), s) != m.strategies.end())
                  e.fail("'" + s + "' a second time", "each strategy once");
                m.strategies.push_back(s);
              }
            } else if (k == "buttons") {
              for (auto& b : m.buttons) b.clear();
              eachEntry(v, "a map of actions",
                        [&](const std::string& name, const Val& kv, const Val& e) {
                          const auto a = static_cast<std::size_t>(actionIndex(kv, name));
                          for (const auto& [nm, nv] : names(e))
                            m.buttons[a].push_back(button(nv, nm));
                        });
            } else if (k == "select_strategy") {
              m.select_buttons.clear();
              eachEntry(v, "a map of buttons to strategies",
                        [&](const std::string& name, const Val& kv, const Val& e) {
                          const int b = button(kv, name);
                          m.select_buttons.emplace_back(b, strategyIndex(m, strategyName(e)));
                        });
            } else if (k == "keyboard") {
              forEach(
                  v, {"deflection", "axes", "buttons", "select_strategy"},
                  [&](const std::string& kk, const Val& kvv) {
                    if (kk == "deflection") {
                      m.key_deflection = number(kvv, closed(0, 1));
                    } else if (kk == "axes") {
                      for (auto& a : m.key_plus) a.clear();
                      for (auto& a : m.key_minus) a.clear();
                      eachEntry(kvv, "a map of task axes",
                                [&](const std::string& name, const Val& kv, const Val& e) {
                                  const auto i = static_cast<std::size_t>(axisIndex(kv, name));
                                  forEach(e, {"plus", "minus"},
                                          [&](const std::string& pm, const Val& pv) {
                                            auto& dst =
                                                pm == "plus" ? m.key_plus[i] : m.key_minus[i];
                                            for (const auto& [nm, nv] : names(pv))
                                              dst.push_back(scancode(nv, nm));
                                          });
                                });
                    } else if (kk == "buttons") {
                      for (auto& b : m.keys) b.clear();
                      eachEntry(kvv, "a map of actions",
                                [&](const std::string& name, const Val& kv, const Val& e) {
                                  const auto a = static_cast<std::size_t>(actionIndex(kv, name));
                                  for (const auto& [nm, nv] : names(e))
                                    m.keys[a].push_back(scancode(nv, nm));
                                });
                    } else if (kk == "select_strategy") {
                      m.select_keys.clear();
                      eachEntry(kvv, "a map of keys to strategies",
                                [&](const std::string& name, const Val& kv, const Val& e) {
                                  const int sc = scancode(kv, name);
                                  m.select_keys.emplace_back(sc, strategyIndex(m, strategyName(e)));
                                });
                    }
                  });
            }
          });
}

std::string axisName(const AxisTerm& t) {
  if (t.is_button)
    return SDL_GameControllerGetStringForButton(static_cast<SDL_GameControllerButton>(t.source));
  return SDL_GameControllerGetStringForAxis(static_cast<SDL_GameControllerAxis>(t.source));
}
std::string keyNames(const std::vector<int>& keys) {
  std::string s;
  for (int k : keys)
    s += (s.empty() ? "" : ", ") + std::string(SDL_GetScancodeName(static_cast<SDL_Scancode>(k)));
  return s;
}

}  // namespace

Mapping defaultMapping() {
  // Keep in step with assets/mappings/default.yaml (tests/input checks they agree).
  Mapping m;
  auto axis = [](SDL_GameControllerAxis a, double s) {
    return AxisTerm{false, static_cast<int>(a), s};
  };
  auto btn = [](SDL_GameControllerButton b, double s) {
    return AxisTerm{true, static_cast<int>(b), s};
  };
  m.axes[0] = {axis(SDL_CONTROLLER_AXIS_LEFTY, -1)};  // left stick up: +x
  m.axes[1] = {axis(SDL_CONTROLLER_AXIS_LEFTX, 1)};   // left stick right: +y
  m.axes[2] = {axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, 1),
               axis(SDL_CONTROLLER_AXIS_TRIGGERLEFT, -1)};
  m.axes[3] = {axis(SDL_CONTROLLER_AXIS_RIGHTY, -1)};
  m.axes[4] = {axis(SDL_CONTROLLER_AXIS_RIGHTX, 1)};
  m.axes[5] = {btn(SDL_CONTROLLER_BUTTON_DPAD_RIGHT, 1), btn(SDL_CONTROLLER_BUTTON_DPAD_LEFT, -1)};
  auto B = [](SDL_GameControllerButton b) { return static_cast<int>(b); };
  m.buttons[static_cast<int>(PadAction::kNextStrategy)] = {B(SDL_CONTROLLER_BUTTON_RIGHTSHOULDER)};
  m.buttons[static_cast<int>(PadAction::kPreviousStrategy)] = {
      B(SDL_CONTROLLER_BUTTON_LEFTSHOULDER)};
  m.buttons[static_cast<int>(PadAction::kToggleSwitching)] = {B(SDL_CONTROLLER_BUTTON_Y)};
  m.buttons[static_cast<int>(PadAction::kZeroSensor)] = {B(SDL_CONTROLLER_BUTTON_BACK)};
  m.buttons[static_cast<int>(PadAction::kStop)] = {B(SDL_CONTROLLER_BUTTON_B),
                                                   B(SDL_CONTROLLER_BUTTON_START)};
  m.strategies = {"integral", "impact", "impedance", "pd_filtered"};
  m.select_buttons = {{B(SDL_CONTROLLER_BUTTON_A), 0}, {B(SDL_CONTROLLER_BUTTON_X), 1}};
  auto K = [](SDL_Scancode s) { return static_cast<int>(s); };
  m.key_plus = {{{K(SDL_SCANCODE_W)},
                 {K(SDL_SCANCODE_D)},
                 {K(SDL_SCANCODE_E)},
                 {K(SDL_SCANCODE_UP)},
                 {K(SDL_SCANCODE_RIGHT)},
                 {K(SDL_SCANCODE_PAGEUP)}}};
  m.key_minus = {{{K(SDL_SCANCODE_S)},
                  {K(SDL_SCANCODE_A)},
                  {K(SDL_SCANCODE_Q)},
                  {K(SDL_SCANCODE_DOWN)},
                  {K(SDL_SCANCODE_LEFT)},
                  {K(SDL_SCANCODE_PAGEDOWN)}}};
  m.keys[static_cast<int>(PadAction::kNextStrategy)] = {K(SDL_SCANCODE_N)};
  m.keys[static_cast<int>(PadAction::kPreviousStrategy)] = {K(SDL_SCANCODE_P)};
  m.keys[static_cast<int>(PadAction::kToggleSwitching)] = {K(SDL_SCANCODE_B)};
  m.keys[static_cast<int>(PadAction::kZeroSensor)] = {K(SDL_SCANCODE_Z)};
  m.keys[static_cast<int>(PadAction::kStop)] = {K(SDL_SCANCODE_ESCAPE), K(SDL_SCANCODE_SPACE)};
  m.select_keys = {{K(SDL_SCANCODE_1), 0},
                   {K(SDL_SCANCODE_2), 1},
                   {K(SDL_SCANCODE_3), 2},
                   {K(SDL_SCANCODE_4), 3}};
  return m;
}

std::optional<Mapping> parseMapping(const std::string& yaml_text, const std::string& path,
                                    MappingError& err) {
  Mapping m = defaultMapping();
  m.file = path;
  try {
    std::optional<YAML::Node> root = loadYamlText(yaml_text, path, kMaxMappingNesting, err);
    if (!root) return std::nullopt;
    parse(Val{*root, "", 1}, m);
  } catch (const Fail& f) {
    err = MappingError{path, f.key, f.line, f.message, f.whole};
    return std::nullopt;
  } catch (const YAML::Exception& e) {
    err = MappingError{path, "", e.mark.is_null() ? 0 : e.mark.line + 1,
                       "found YAML that cannot be read (" + e.msg + "); allowed a YAML map"};
    return std::nullopt;
  }
  return m;
}

std::optional<Mapping> loadMapping(const std::string& path, MappingError& err) {
  std::optional<std::string> text = readConfigFile(path, kMaxMappingBytes, "gamepad mapping", err);
  if (!text) return std::nullopt;
  return parseMapping(*text, path, err);
}

std::vector<MappingRow> describeAxes(const Mapping& m) {
  std::vector<MappingRow> rows;
  for (int i = 0; i < control::kAxes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (const AxisTerm& t : m.axes[k])
      rows.push_back({control::kTaskAxisNames[k], axisName(t), t.scale});
    if (!m.key_plus[k].empty() || !m.key_minus[k].empty())
      rows.push_back({control::kTaskAxisNames[k],
                      "key " + keyNames(m.key_plus[k]) + " / " + keyNames(m.key_minus[k]),
                      m.key_deflection});
  }
  return rows;
}

std::vector<MappingRow> describeActions(const Mapping& m) {
  std::vector<MappingRow> rows;
  for (int a = 0; a < kPadActionCount; ++a) {
    const auto k = static_cast<std::size_t>(a);
    std::string src;
    for (int b : m.buttons[k])
      src += (src.empty() ? "" : ", ") + std::string(SDL_GameControllerGetStringForButton(
                                             static_cast<SDL_GameControllerButton>(b)));
    if (!m.keys[k].empty()) src += (src.empty() ? "key " : "; key ") + keyNames(m.keys[k]);
    rows.push_back({kPadActionNames[k], src, 1});
  }
  for (const auto& [b, idx] : m.select_buttons) {
    rows.push_back({"select " + m.strategies[static_cast<std::size_t>(idx)],
                    SDL_GameControllerGetStringForButton(static_cast<SDL_GameControllerButton>(b)),
                    1});
  }
  for (const auto& [sc, idx] : m.select_keys) {
    rows.push_back({"select " + m.strategies[static_cast<std::size_t>(idx)],
                    "key " + std::string(SDL_GetScancodeName(static_cast<SDL_Scancode>(sc))), 1});
  }
  return rows;
}

}  // namespace forcelab::app
