// The gamepad input path, driven through SDL's own virtual gamepad and event queue (no mock): a
// virtual game controller (6 axes, 21 buttons) gets SDL's automatic mapping, its axis and button
// changes travel through SDL_PumpEvents like a real pad's, and attach/detach produce the real
// SDL_CONTROLLERDEVICEADDED/REMOVED events.
#include <SDL.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include "app/input/gamepad.hpp"
#include "app/input/reader.hpp"
#include "app/input/rumble.hpp"
#include "app/input/virtual_pad.hpp"
#include "control/stack/interpolator.hpp"

using namespace forcelab::app;
using forcelab::control::Vec6;

namespace {

/// The app's input path, on one thread: the UI reads the device and publishes the deflections
/// (desktop.cpp), the control thread's 30 Hz reader samples them (Simulation) and the 150 Hz
/// interpolator ramps them (ControlStack). Here each tick is one interpolator period.
struct AppInputPath {
  InputDevice* dev = nullptr;  // null: `src` only
  InputSource* src = nullptr;
  LiveInput live;
  std::optional<JoystickReader> reader;
  forcelab::control::Interpolator ip;
  bool connected = false;
  AppInputPath(InputDevice* d, InputSource* s, const Rates& rates) : dev(d), src(s) {
    reader.emplace(src != nullptr ? *src : live, rates.joystick);
    EXPECT_EQ(ip.configure(rates.joystick, rates.interpolator), "");
  }
  const Vec6& tick(double t, ReaderSample* out = nullptr, bool* fresh = nullptr) {
    if (dev != nullptr) {
      dev->pump();  // the app's UI loop pumps SDL's events every frame
      const InputSample in = dev->read();
      live.publish(in.axes, in.connected);
    }
    ReaderSample rs;
    const bool got = reader->poll(t, rs);
    if (got) {
      ip.push(rs.axes);
      connected = rs.connected;
      if (out) *out = rs;
    }
    if (fresh) *fresh = got;
    return ip.step();
  }
  const Vec6& command() const { return ip.output(); }
};

// SDL's axis values are 16-bit: one count is 1/32767 of full deflection; after the dead-zone
// rescaling 1/0.85 that is 3.6e-5. Tolerances below are a few counts.
constexpr double kCount = 1.0 / 32767.0;
constexpr double kTol = 4 * kCount / 0.85;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("forcelab_h5_" + name)).string();
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

int virtualIndex() {
  for (int i = 0; i < SDL_NumJoysticks(); ++i)
    if (SDL_JoystickIsVirtual(i)) return i;
  return -1;
}

class Gamepad : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("SDL_VIDEODRIVER", "dummy", 0);
    ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER | SDL_INIT_EVENTS), 0)
        << SDL_GetError();
  }
  void TearDown() override {
    detach();
    SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER | SDL_INIT_EVENTS);
  }

  /// Plugs in a virtual game controller (what a USB pad looks like to SDL).
  void attach(SDL_JoystickType type = SDL_JOYSTICK_TYPE_GAMECONTROLLER,
              const char* name = "forcelab virtual pad", Uint16 vendor = 0, Uint16 product = 0) {
    SDL_VirtualJoystickDesc desc;
    SDL_zero(desc);
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    desc.type = static_cast<Uint16>(type);
    desc.naxes = 6;
    desc.nbuttons = 21;
    desc.name = name;
    desc.vendor_id = vendor;
    desc.product_id = product;
    const int idx = SDL_JoystickAttachVirtualEx(&desc);
    ASSERT_GE(idx, 0) << SDL_GetError();
    joy_ = SDL_JoystickOpen(idx);
    ASSERT_NE(joy_, nullptr) << SDL_GetError();
    // Triggers rest at raw -32768 (SDL maps -32768..32767 to 0..32767 for triggers).
    SDL_JoystickSetVirtualAxis(joy_, SDL_CONTROLLER_AXIS_TRIGGERLEFT, -32768);
    SDL_JoystickSetVirtualAxis(joy_, SDL_CONTROLLER_AXIS_TRIGGERRIGHT, -32768);
  }
  void detach() {
    if (!joy_) return;
    SDL_JoystickClose(joy_);
    joy_ = nullptr;
    const int idx = virtualIndex();
    if (idx >= 0) SDL_JoystickDetachVirtual(idx);
  }
  void axis(SDL_GameControllerAxis a, int raw) {
    SDL_JoystickSetVirtualAxis(joy_, a, static_cast<Sint16>(raw));
  }
  void button(SDL_GameControllerButton b, bool down) {
    SDL_JoystickSetVirtualButton(joy_, b, down ? 1 : 0);
  }
  static int raw(double fraction) { return static_cast<int>(std::lround(fraction * 32767.0)); }

  InputSample readAfterPump(InputDevice& dev) {
    dev.pump();
    return dev.read();
  }

  SDL_Joystick* joy_ = nullptr;
};

}  // namespace

TEST_F(Gamepad, ConnectsAndMapsSticksToTaskAxes) {
  InputDevice dev;
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  EXPECT_FALSE(dev.connected());
  attach();
  InputSample s = readAfterPump(dev);  // the ADDED event opens it
  ASSERT_TRUE(dev.connected());
  EXPECT_TRUE(s.connected);
  EXPECT_FALSE(s.keyboard);
  EXPECT_EQ(dev.name(), "gamepad forcelab virtual pad");
  EXPECT_TRUE(s.axes.isZero());

  // Default mapping: x <- -lefty (stick up), y <- leftx, rx <- -righty, ry <- rightx.
  axis(SDL_CONTROLLER_AXIS_LEFTY, -32768);  // full up
  axis(SDL_CONTROLLER_AXIS_LEFTX, 32767);   // full right
  axis(SDL_CONTROLLER_AXIS_RIGHTX, -32768);
  axis(SDL_CONTROLLER_AXIS_RIGHTY, raw(0.575));  // (0.575 - 0.15) / 0.85 = 0.5
  s = readAfterPump(dev);
  EXPECT_NEAR(s.axes[0], 1.0, kTol);
  EXPECT_NEAR(s.axes[1], 1.0, kTol);
  EXPECT_NEAR(s.axes[2], 0.0, 0.0);
  EXPECT_NEAR(s.axes[3], -0.5, kTol);
  EXPECT_NEAR(s.axes[4], -1.0, kTol);
  EXPECT_NEAR(s.axes[5], 0.0, 0.0);
  // Reads are clamped to [-1, 1] (raw -32768 is 1.00003 of full scale).
  EXPECT_LE(s.axes.cwiseAbs().maxCoeff(), 1.0);
  const auto msgs = dev.takeMessages();
  ASSERT_FALSE(msgs.empty());
  EXPECT_NE(msgs.front().find("gamepad connected: forcelab virtual pad"), std::string::npos);
}

// Dead zone 0.15: 0 inside, continuous at the edge, reaching exactly +-1 at full deflection.
TEST_F(Gamepad, DeadZoneIsContinuousAndReachesFullScale) {
  InputDevice dev;
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  attach();
  dev.pump();
  ASSERT_TRUE(dev.connected());
  auto y_at = [&](int r) {
    axis(SDL_CONTROLLER_AXIS_LEFTX, r);
    return readAfterPump(dev).axes[1];
  };
  EXPECT_EQ(y_at(raw(0.10)), 0.0);
  EXPECT_EQ(y_at(raw(-0.15)), 0.0);
  EXPECT_EQ(y_at(32767), 1.0);
  EXPECT_EQ(y_at(-32768), -1.0);
  // Continuity across the edge: stepping the raw value by 50 counts through 0.15 moves the output
  // by at most 50 counts / 0.85 (no jump to 0.15 as a plain cut-off would give).
  double prev = y_at(raw(0.12));
  for (int r = raw(0.12); r <= raw(0.20); r += 50) {
    const double v = y_at(r);
    EXPECT_LE(std::fabs(v - prev), 50 * kCount / 0.85 + 1e-12) << r;
    EXPECT_GE(v, prev);
    prev = v;
  }
  // And the pure function.
  EXPECT_DOUBLE_EQ(applyDeadzone(0.575, 0.15), 0.5);
  EXPECT_DOUBLE_EQ(applyDeadzone(-1.2, 0.15), -1.0);
  EXPECT_DOUBLE_EQ(applyDeadzone(0.15, 0.15), 0.0);
}

// Triggers suit force magnitude: right trigger pushes +z, left trigger pulls -z; both together
// cancel; released reads 0 (SDL maps raw -32768 to 0).
TEST_F(Gamepad, TriggersDriveZ) {
  InputDevice dev;
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  attach();
  EXPECT_EQ(readAfterPump(dev).axes[2], 0.0);
  axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, 32767);
  EXPECT_NEAR(readAfterPump(dev).axes[2], 1.0, kTol);
  axis(SDL_CONTROLLER_AXIS_TRIGGERLEFT, 32767);
  EXPECT_NEAR(readAfterPump(dev).axes[2], 0.0, kTol);
  axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, -32768);
  EXPECT_NEAR(readAfterPump(dev).axes[2], -1.0, kTol);
  // Half-pressed right trigger: raw 0 is SDL's 16383 of 32767 = 0.5; (0.5 - 0.05)/0.95 = 0.4737.
  axis(SDL_CONTROLLER_AXIS_TRIGGERLEFT, -32768);
  axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, 0);
  EXPECT_NEAR(readAfterPump(dev).axes[2], (16383.0 / 32767.0 - 0.05) / 0.95, kTol);
}

// Buttons -> actions, edge-triggered: a press is reported once, by the next read().
TEST_F(Gamepad, ButtonsTriggerActionsOnce) {
  InputDevice dev;
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  attach();
  dev.pump();
  button(SDL_CONTROLLER_BUTTON_RIGHTSHOULDER, true);
  InputSample s = readAfterPump(dev);
  EXPECT_TRUE(s.has(PadAction::kNextStrategy));
  EXPECT_FALSE(s.has(PadAction::kStop));
  s = readAfterPump(dev);  // still held: no new press
  EXPECT_EQ(s.actions, 0u);
  button(SDL_CONTROLLER_BUTTON_RIGHTSHOULDER, false);
  button(SDL_CONTROLLER_BUTTON_LEFTSHOULDER, true);
  button(SDL_CONTROLLER_BUTTON_Y, true);
  button(SDL_CONTROLLER_BUTTON_BACK, true);
  button(SDL_CONTROLLER_BUTTON_B, true);
  s = readAfterPump(dev);
  EXPECT_TRUE(s.has(PadAction::kPreviousStrategy));
  EXPECT_TRUE(s.has(PadAction::kToggleSwitching));
  EXPECT_TRUE(s.has(PadAction::kZeroSensor));
  EXPECT_TRUE(s.has(PadAction::kStop));
  EXPECT_FALSE(s.has(PadAction::kNextStrategy));
  // Direct selection: x selects "impact" (default mapping).
  button(SDL_CONTROLLER_BUTTON_X, true);
  s = readAfterPump(dev);
  ASSERT_GE(s.select, 0);
  EXPECT_EQ(dev.mapping().strategies[static_cast<std::size_t>(s.select)], "impact");
  // The d-pad drives rz while held.
  button(SDL_CONTROLLER_BUTTON_DPAD_LEFT, true);
  EXPECT_EQ(readAfterPump(dev).axes[5], -1.0);
}

// The requirement: a disconnect mid-run sets every deflection to zero within one reader
// period and is reported; a reconnect resumes. Driven through the 30 Hz reader at reader times.
TEST_F(Gamepad, DisconnectZeroesWithinOneReaderPeriodAndReconnectResumes) {
  InputDevice dev;
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  Rates rates;  // 30 Hz reader, 150 Hz interpolator
  AppInputPath path(&dev, nullptr, rates);
  attach();
  axis(SDL_CONTROLLER_AXIS_LEFTY, -32768);        // x = +1
  axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, 32767);  // z = +1
  ReaderSample rs;
  bool fresh = false;
  double t = 0;
  const double dt = 1.0 / rates.interpolator;
  int k = 0;
  for (; k < 30; ++k, t = k * dt) path.tick(t, &rs, &fresh);
  EXPECT_TRUE(path.connected);
  EXPECT_NEAR(path.command()[0], 1.0, kTol);
  EXPECT_NEAR(path.command()[2], 1.0, kTol);
  dev.takeMessages();

  // Unplug halfway between two reader samples.
  path.tick(t, &rs, &fresh);
  ++k;
  detach();
  const double t_detach = k * dt;
  bool zeroed = false;
  double t_zero = 0;
  for (; k < 60; ++k) {
    t = k * dt;
    path.tick(t, &rs, &fresh);
    if (fresh && !zeroed) {
      zeroed = true;
      t_zero = t;
      EXPECT_FALSE(rs.connected);
      EXPECT_TRUE(rs.axes.isZero()) << rs.axes.transpose();
    }
  }
  ASSERT_TRUE(zeroed);
  EXPECT_LE(t_zero - t_detach, 1.0 / rates.joystick + 1e-9);
  EXPECT_FALSE(path.connected);
  // The command ramps to zero over the next reader period (continuous, no step) and holds there.
  EXPECT_TRUE(path.command().isZero());
  bool reported = false;
  for (const auto& m : dev.takeMessages())
    reported =
        reported || m.find("gamepad disconnected: forcelab virtual pad") != std::string::npos;
  EXPECT_TRUE(reported);
  EXPECT_EQ(dev.name(), "keyboard");

  // Plug back in, deflect: it resumes.
  attach();
  axis(SDL_CONTROLLER_AXIS_LEFTX, 32767);  // y = +1
  for (int j = 0; j < 15; ++j, ++k) path.tick(k * dt, &rs, &fresh);
  EXPECT_TRUE(path.connected);
  EXPECT_NEAR(path.command()[1], 1.0, kTol);
  EXPECT_TRUE(dev.connected());
}

// The keyboard, when no gamepad is connected, with the same meaning (W/S x, A/D y, Q/E z, ...).
// Key events go through SDL's event queue (SDL_PushEvent), as a window's would.
TEST_F(Gamepad, KeyboardFallback) {
  InputDevice dev;
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  auto key = [](SDL_Scancode sc, bool down) {
    SDL_Event e;
    SDL_zero(e);
    e.type = down ? SDL_KEYDOWN : SDL_KEYUP;
    e.key.state = down ? SDL_PRESSED : SDL_RELEASED;
    e.key.keysym.scancode = sc;
    ASSERT_EQ(SDL_PushEvent(&e), 1) << SDL_GetError();
  };
  key(SDL_SCANCODE_W, true);
  key(SDL_SCANCODE_Q, true);
  key(SDL_SCANCODE_ESCAPE, true);
  InputSample s = readAfterPump(dev);
  EXPECT_TRUE(s.keyboard);
  EXPECT_FALSE(s.connected);
  EXPECT_EQ(s.axes[0], 1.0);
  EXPECT_EQ(s.axes[2], -1.0);
  EXPECT_TRUE(s.has(PadAction::kStop));
  key(SDL_SCANCODE_W, false);
  key(SDL_SCANCODE_2, true);
  s = readAfterPump(dev);
  EXPECT_EQ(s.axes[0], 0.0);
  EXPECT_EQ(s.axes[2], -1.0);
  EXPECT_FALSE(s.has(PadAction::kStop));
  ASSERT_GE(s.select, 0);
  EXPECT_EQ(dev.mapping().strategies[static_cast<std::size_t>(s.select)], "impact");
  // A gamepad takes over the axes when plugged in (held keys no longer move the arm).
  attach();
  s = readAfterPump(dev);
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.axes[2], 0.0);
}

// A user mapping file: swap what drives z, and check it takes effect through SDL.
TEST_F(Gamepad, MappingFromFileTakesEffect) {
  const std::string f = tempPath("mapping_ok.yaml");
  writeFile(f,
            "deadzone: 0.0\n"
            "axes:\n"
            "  z: {source: lefty, scale: 0.5}\n"
            "buttons: {stop: a}\n");
  MappingError me;
  auto m = loadMapping(f, me);
  ASSERT_TRUE(m) << me.str();
  EXPECT_TRUE(m->axes[0].empty());  // axes: replaces the whole section
  InputDevice dev(*m);
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  attach();
  dev.pump();  // opens it: button events reach only an open controller
  axis(SDL_CONTROLLER_AXIS_LEFTY, 32767);
  button(SDL_CONTROLLER_BUTTON_A, true);
  const InputSample s = readAfterPump(dev);
  EXPECT_NEAR(s.axes[2], 0.5, kTol);
  EXPECT_EQ(s.axes[0], 0.0);
  EXPECT_TRUE(s.has(PadAction::kStop));
  std::filesystem::remove(f);
}

// Errors name the file, the key and the line.
TEST(GamepadMapping, ErrorsNameFileKeyAndLine) {
  struct Case {
    std::string text, key, says;
    int line;
  };
  const std::vector<Case> cases = {
      {"axes:\n  z: {source: lefttriger}\n", "axes.z.source", "lefttriger", 2},
      {"axes:\n  w: lefty\n", "axes.w", "found task axis 'w'; allowed x, y, z", 2},
      {"deadzone: 1.5\n", "deadzone", "found 1.5; allowed a number in [0, 0.95]", 1},
      {"buttons:\n  stop: [b, trianglee]\n", "buttons.stop[1]", "trianglee", 2},
      {"buttons:\n  explode: a\n", "buttons.explode", "found action 'explode'", 2},
      {"keyboard:\n  axes:\n    x: {plus: NoSuchKey}\n", "keyboard.axes.x.plus", "NoSuchKey", 3},
      {"joystick: 1\n", "joystick", "found an unknown key", 1},
      {"axes: [1, 2\n", "", "found malformed YAML", 0},
      {"strategies: [integral, no_such_law]\n", "strategies[1]", "found 'no_such_law'", 1},
      {"deadzone: 0.1\n---\ndeadzone: 0.2\n", "", "found 2 YAML documents", 0},
  };
  const std::string f = tempPath("mapping_bad.yaml");
  for (const auto& c : cases) {
    writeFile(f, c.text);
    MappingError e;
    EXPECT_FALSE(loadMapping(f, e)) << c.text;
    EXPECT_EQ(e.file, f);
    EXPECT_EQ(e.key, c.key) << e.str();
    EXPECT_NE(e.message.find(c.says), std::string::npos) << e.str();
    if (c.line > 0) {
      EXPECT_EQ(e.line, c.line) << e.str();
    }
    EXPECT_NE(e.str().find(f), std::string::npos);
  }
  MappingError e;
  EXPECT_FALSE(loadMapping(tempPath("does_not_exist.yaml"), e));
  EXPECT_NE(e.str().find("found no file there"), std::string::npos) << e.str();
  // Not a regular file: refused before reading (a FIFO would block, /dev/zero never ends).
  EXPECT_FALSE(loadMapping("/dev/zero", e));
  EXPECT_NE(e.str().find("found a character device"), std::string::npos) << e.str();
  std::filesystem::remove(f);
}

// assets/mappings/default.yaml is what defaultMapping() builds in (so the documented file and the
// behaviour without one agree).
TEST(GamepadMapping, DefaultFileMatchesBuiltIn) {
  MappingError e;
  const auto m = loadMapping(std::string(FORCELAB_ASSET_DIR) + "/mappings/default.yaml", e);
  ASSERT_TRUE(m) << e.str();
  const Mapping d = defaultMapping();
  for (std::size_t i = 0; i < 6; ++i) {
    ASSERT_EQ(m->axes[i].size(), d.axes[i].size()) << i;
    for (std::size_t j = 0; j < d.axes[i].size(); ++j) {
      EXPECT_EQ(m->axes[i][j].is_button, d.axes[i][j].is_button);
      EXPECT_EQ(m->axes[i][j].source, d.axes[i][j].source);
      EXPECT_EQ(m->axes[i][j].scale, d.axes[i][j].scale);
    }
    EXPECT_EQ(m->key_plus[i], d.key_plus[i]);
    EXPECT_EQ(m->key_minus[i], d.key_minus[i]);
  }
  EXPECT_EQ(m->buttons, d.buttons);
  EXPECT_EQ(m->keys, d.keys);
  EXPECT_EQ(m->strategies, d.strategies);
  EXPECT_EQ(m->select_buttons, d.select_buttons);
  EXPECT_EQ(m->select_keys, d.select_keys);
  EXPECT_EQ(m->deadzone, d.deadzone);
  EXPECT_EQ(m->trigger_deadzone, d.trigger_deadzone);
  EXPECT_EQ(m->key_deflection, d.key_deflection);
}

// SDL's community mapping format: a joystick SDL does not know as a game controller becomes one
// after its line is loaded from a gamecontrollerdb.txt (here with leftx on raw axis 2). The stick
// has a USB vendor and product id, as real pads do (SDL 2.26 does not match database lines to a
// GUID made from the name alone, which only virtual devices without ids have).
TEST_F(Gamepad, CommunityMappingFileMakesUnknownJoystickAGamepad) {
  InputDevice dev;
  std::string err;
  ASSERT_TRUE(dev.init(err)) << err;
  attach(SDL_JOYSTICK_TYPE_UNKNOWN, "forcelab odd stick", 0x1234, 0x5678);
  dev.pump();
  const int idx = virtualIndex();
  ASSERT_GE(idx, 0);
  char guid[64];
  SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(idx), guid, sizeof guid);
  const std::string db = tempPath("gamecontrollerdb.txt");
  writeFile(db, "# comment line\n" + std::string(guid) +
                    ",forcelab odd stick,a:b0,b:b1,leftx:a2,lefty:a1,rightx:a0,righty:a3,"
                    "lefttrigger:a4,righttrigger:a5,platform:" +
                    SDL_GetPlatform() + ",\n");
  const bool was_controller = SDL_IsGameController(idx);
  const int n = dev.addMappingsFromFile(db, err);
  ASSERT_EQ(n, 1) << err;
  EXPECT_TRUE(SDL_IsGameController(idx));
  dev.pump();
  ASSERT_TRUE(dev.connected());
  // Raw axis 2 is leftx under this mapping: y follows it.
  axis(static_cast<SDL_GameControllerAxis>(2), 32767);
  axis(static_cast<SDL_GameControllerAxis>(0), 0);
  const InputSample s = readAfterPump(dev);
  EXPECT_NEAR(s.axes[1], 1.0, kTol);
  std::printf("unknown virtual joystick was %sa game controller before the db line\n",
              was_controller ? "" : "not ");
  EXPECT_EQ(dev.addMappingsFromFile(tempPath("no_such_db.txt"), err), -1);
  EXPECT_NE(err.find("no_such_db.txt"), std::string::npos);
  std::filesystem::remove(db);
}

// The scripted gamepad and the device share one reader -> interpolator path: a scripted step is
// sampled at 30 Hz and ramped at 150 Hz; no command step exceeds one increment (1/5 of the jump).
TEST(InputPathScripted, ScriptedStepIsInterpolated) {
  std::vector<InputEntry> script(2);
  script[0].t = 0;
  script[1].t = 0.5;
  script[1].axes[2] = 0.5;
  ScriptedInput src(script);
  Rates rates;
  AppInputPath path(nullptr, &src, rates);
  const double dt = 1.0 / rates.interpolator;
  double prev = 0, t_reached = -1;
  int samples = 0;
  for (int k = 0; k < 150; ++k) {
    bool fresh = false;
    const double z = path.tick(k * dt, nullptr, &fresh)[2];
    samples += fresh ? 1 : 0;
    EXPECT_LE(std::fabs(z - prev), 0.5 / 5 + 1e-12) << k;
    if (t_reached < 0 && z == 0.5) t_reached = k * dt;
    prev = z;
  }
  EXPECT_EQ(samples, 30);  // 1 s at 30 Hz
  // The step is sampled at t = 0.5 s (reader sample 15) and reached one reader period later.
  EXPECT_NEAR(t_reached, 0.5 + 1.0 / 30 - dt, 1e-9);
}

// Contact felt through the pad: the app's intensity rule, and SDL's rumble reaching a pad (SDL's
// virtual joystick reports what it was asked through its rumble callback, as a driver would).
TEST(Rumble, IntensityRisesWithTheContactForceAndStopsAtLiftOffAndAtAStop) {
  // max_force 20 N, lift-off below 1 N (the hybrid switch's from_force).
  EXPECT_EQ(rumbleIntensity(0.5, 20, 1, false), 0.0);
  EXPECT_EQ(rumbleIntensity(1.0, 20, 1, false), 0.0);
  EXPECT_NEAR(rumbleIntensity(1.0 + 1e-9, 20, 1, false), 0.2, 1e-9);
  EXPECT_NEAR(rumbleIntensity(10.5, 20, 1, false), 0.2 + 0.8 * 9.5 / 19, 1e-12);
  EXPECT_EQ(rumbleIntensity(20, 20, 1, false), 1.0);
  EXPECT_EQ(rumbleIntensity(80, 20, 1, false), 1.0);  // saturates
  EXPECT_EQ(rumbleIntensity(15, 20, 1, true), 0.0);   // a safety stop silences it
  double prev = 0;
  for (double f = 1.5; f < 20; f += 0.5) {
    EXPECT_GT(rumbleIntensity(f, 20, 1, false), prev) << f;
    prev = rumbleIntensity(f, 20, 1, false);
  }
}

TEST_F(Gamepad, RumbleReachesThePadAndAPadWithoutItSaysSo) {
  // A pad without rumble motors (no rumble callback): the device says so and rumble() fails.
  {
    InputDevice dev;
    std::string err;
    ASSERT_TRUE(dev.init(err)) << err;
    attach();
    dev.pump();
    ASSERT_TRUE(dev.connected());
    EXPECT_FALSE(dev.hasRumble());
    EXPECT_FALSE(dev.rumble(0.5, 100));
    detach();
    dev.pump();
  }
  // The app's virtual gamepad has rumble: the level SDL hands its driver is the one asked for.
  const std::string script = tempPath("rumble_pad.txt");
  writeFile(script, "10 quit\n");
  std::string err;
  auto pad = VirtualPad::load(script, err);
  ASSERT_TRUE(pad) << err;
  InputDevice dev;
  ASSERT_TRUE(dev.init(err)) << err;
  ASSERT_TRUE(pad->attach(err)) << err;
  dev.pump();
  ASSERT_TRUE(dev.connected());
  EXPECT_TRUE(dev.hasRumble());
  EXPECT_TRUE(dev.rumble(0.5, 200));
  EXPECT_NEAR(pad->rumbleLevel(), 0.5 * 65535, 1.0);
  EXPECT_TRUE(dev.rumble(rumbleIntensity(20, 20, 1, false), 200));
  EXPECT_EQ(pad->rumbleLevel(), 65535);
  EXPECT_TRUE(dev.rumble(0, 0));  // lift-off: off
  EXPECT_EQ(pad->rumbleLevel(), 0);
  std::filesystem::remove(script);
}
