// One run of a scenario: the plant (physics::World), the controller side (control::ControlStack),
// the joystick reader (scripted or live), the scenario's events and the in-memory log, advanced
// one control cycle at a time. Headless-fast, --realtime and the desktop app all call the same
// cycle(), so the tests exercise what users run.
//
// Two modes. A scenario run (headless) plays the scenario's input script and ends at its duration.
// A session (the desktop app) is open-ended: the live device drives, the script plays only when
// asked (playScript), and the log is a ring holding the newest rows.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "app/config/scenario.hpp"
#include "app/config/scenario_keys.hpp"
#include "app/input/reader.hpp"
#include "app/runtime/rt.hpp"
#include "app/runtime/run_log.hpp"
#include "control/model/result.hpp"
#include "control/stack/commands.hpp"
#include "control/stack/control_stack.hpp"
#include "physics/world.hpp"

namespace forcelab::app {

/// The command vocabulary (control/stack/commands.hpp), as app/ names it.
namespace act = control::act;

enum class RunMode { kScenario, kSession };

/// The power-up on the joint brakes before control starts (Simulation::powerUp): this long in
/// simulated time, with the sensor bias averaged over its last kPowerUpBiasS (README states both;
/// a test checks it against these).
inline constexpr double kPowerUpBrakeS = 0.5;
inline constexpr double kPowerUpBiasS = 0.2;
/// The log may take at most this fraction of the memory the machine has for the process
/// (app/runtime/memory.hpp): the rest is the program, the simulator and the CSV's buffers.
inline constexpr double kMaxLogMemoryFraction = 0.5;

struct RunStats {
  long cycles = 0;
  long overruns = 0;
  Histogram cycle_us{0.25, 20000.0};  // wall time of whole cycles (controller + simulator)
  long mode_switches = 0;
  long contact_losses = 0;
  double max_force = 0;  // N, largest true contact force norm
  std::optional<control::SafetyReason> safety;
  double safety_t = 0;  // s, controller clock of the first safety stop
  /// s of wall time the run took: a headless run's, or a live session's from the control
  /// thread's start to its stop (LiveSession).
  double wall_s = 0;
  double paused_s = 0;  // s of wall_s a live session spent paused
};

/// A session's record of what the operator did, for --record-session: every reader sample that
/// changed and every applied action, each with the control cycle at which it took effect.
/// Preallocated; appended without allocation on the control thread.
struct SessionRecord {
  struct Input {
    long cycle = 0;
    control::Vec6 axes = control::Vec6::Zero();
  };
  struct Applied {
    long cycle = 0;
    act::Action action;  // Switch keeps only type and params (the pointer is cleared)
  };
  std::vector<Input> inputs;
  std::vector<Applied> actions;
  std::size_t inputs_lost = 0, actions_lost = 0;  // beyond the reserved capacity
  long first_cycle = 0;  // cycle the record starts at (a reset starts a new one)
};

/// Power-ups kept between runs, for a program that builds many runs of one arm and world (a
/// sweep's workers, forcelab test): the first run of a plant powers up on its brakes as always and
/// leaves its powered-up state here; a later run of a plant with the same physics::stateKey() (the
/// same arm, q0, surface, actuator, sensor and its noise, physics rate and seed) gets that state
/// in its new world instead of simulating the 0.5 s again, and its log is the same byte for byte
/// (tests/app/test_power_up.cpp). Thread-safe; bounded (kCapacity power-ups, then it starts
/// afresh).
class PowerUpCache {
 public:
  /// What a power-up leaves: the world's state at its end and every new strain-gauge set the
  /// controller's sensor port received during it, with the simulator's time when it arrived.
  struct Entry {
    std::shared_ptr<const physics::World::State> world;
    struct Set {
      control::StrainGaugeSet set;
      double world_t = 0;
    };
    std::vector<Set> sets;
  };
  static constexpr std::size_t kCapacity = 256;
  std::shared_ptr<const Entry> find(const std::string& key) const;
  void store(const std::string& key, std::shared_ptr<const Entry> e);
  /// Runs that took a kept power-up, that simulated theirs, and whose power-up could not be
  /// kept (physics::World::saveState() refused it: a contact carrying force at its end).
  long restored() const;
  long simulated() const;
  long refused() const;

 private:
  friend class Simulation;
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<const Entry>> map_;
  long restored_ = 0, simulated_ = 0, refused_ = 0;
};

/// The values a strategy of `info` starts with in a run of `sc` on an arm of `joints` joints
/// whose effective joint inertias at q0 are `joint_inertia`: its defaults (GainScale's inertia
/// scale, ParamSpec::default_from's scenario key), overlaid with `gains`, which must belong to
/// `info`. Simulation::paramsFor, and the Python module's view of a scenario's gains.
control::ParamValues startParams(const Scenario& sc, int joints, const control::VecJ& joint_inertia,
                                 const control::StrategyInfo& info,
                                 const std::map<std::string, control::GainValue>& gains);

class Simulation {
 public:
  struct Options {
    RunMode mode = RunMode::kScenario;
    /// Session: keep a SessionRecord of this many inputs (0: no record).
    std::size_t record_inputs = 0;
    /// The run locks its memory (mlockall: --realtime, the desktop app): said in the message
    /// when the log does not fit in memory.
    bool locks_memory = false;
    /// Power-ups to take from and keep in (nullptr: this run simulates its own).
    PowerUpCache* power_ups = nullptr;
  };

  /// Builds everything the run needs (the world, the controller, every strategy the scenario's
  /// events switch to), after checking that the log fits in memory (at most
  /// kMaxLogMemoryFraction of availableMemory()), then powers the arm up on its brakes. On invalid
  /// input the Result carries the one-line message (exit 2). A stop signal during the power-up
  /// cuts it short: the caller checks stop_signals::requested() before running.
  static Result<std::unique_ptr<Simulation>> create(const Scenario& sc, const Options& opt);
  static Result<std::unique_ptr<Simulation>> create(const Scenario& sc) {
    return create(sc, Options{});
  }
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One control cycle: reader tick, events, sensor hand-over, controller, actuators, physics
  /// steps up to the next cycle, log. Real-time safe after create().
  void cycle() noexcept;
  /// The two halves of cycle(), for tests that look at one of them: the controller's side
  /// (reader tick, events, ControlStack::cycle, statistics, log row) and the plant's (the
  /// actuators and simulator steps up to the next cycle, the sensor sets, the clock).
  void controlStep() noexcept;
  void plantStep() noexcept;
  /// A scenario run has run its duration (a session never finishes).
  bool finished() const { return mode_ == RunMode::kScenario && cycle_index_ >= total_cycles_; }
  double time() const { return t_; }
  long cycleIndex() const { return cycle_index_; }
  long totalCycles() const { return total_cycles_; }
  RunMode mode() const { return mode_; }

  // ---- input ----
  /// Session: the live device the reader samples (call before the run starts).
  void setLiveInput(InputSource* live);
  /// Bytes the log of a run of `sc` in `mode` takes (RunLog::kRowBytes a row).
  static double logBytes(const Scenario& sc, RunMode mode);

  /// Session (control thread): the scenario's input script plays from now, over its duration;
  /// meanwhile the live device is ignored, afterwards it drives again.
  void playScript() noexcept;
  bool scriptPlaying() const noexcept;
  /// The newest reader sample (deflections as the control thread saw them).
  const ReaderSample& lastReaderSample() const { return reader_->last(); }

  // ---- actions (control thread, between cycles) ----
  /// Applies an action now. False when it was rejected (act::Gains for a strategy no longer
  /// running, or with values the running law refuses: control::paramsValid). A Switch takes the
  /// strategy; the old one waits in retired() until taken.
  bool apply(act::Action& a) noexcept;
  /// The event (control/stack/commands.hpp's kEvents) of the last action apply() took, and its
  /// argument: what the plots' marker of it says.
  act::Event appliedEvent() const noexcept { return applied_event_; }
  std::uint8_t appliedArg() const noexcept { return applied_arg_; }
  /// The running strategy: its registry index and the count of switches so far (the identity a
  /// gain request must name).
  int strategyType() const { return type_; }
  std::uint32_t strategyInstance() const { return instance_; }
  /// A strategy the cycle has retired (nullptr when none): the caller owns it now.
  control::Strategy* takeRetired() noexcept;

  // ---- building (outside the cycle) ----
  /// Defaults of `info` (the arm's joint count; a gain with ParamSpec::default_from takes that
  /// scenario key's value), overlaid with `gains`. Gains must belong to `info`.
  control::ParamValues paramsFor(const control::StrategyInfo& info,
                                 const std::map<std::string, control::GainValue>& gains) const;
  /// Builds `info` with `p` on this arm (control::makeStrategy: nullptr with `err` when `p` is
  /// not valid for it).
  std::unique_ptr<control::Strategy> makeStrategy(const control::StrategyInfo& info,
                                                  const control::ParamValues& p,
                                                  std::string& err) const;

  void recordCycleTime(double us) noexcept;

  // ---- session record ----
  const SessionRecord* record() const { return record_ ? &*record_ : nullptr; }
  /// Starts the record afresh at the present cycle with the present strategy and gains.
  void restartRecord();
  /// The strategy and gains the record starts with.
  int recordStartType() const { return record_start_type_; }
  const control::ParamValues& recordStartParams() const { return record_start_params_; }
  /// "record": whether the log keeps rows (the GUI's checkbox).
  void setRecording(bool on) noexcept { log_.setRecording(on); }

  const Scenario& scenario() const { return sc_; }
  const control::ArmDescription& arm() const { return *arm_; }
  const control::ArmModel& model() const { return model_; }
  int joints() const { return model_.nj; }
  /// Each joint's effective inertia at the start pose, 1/(D^-1)_jj at q0: the scale of the
  /// GainScale::kJointInertia defaults.
  const control::VecJ& jointInertia() const { return joint_inertia_; }
  /// What forcelab chose for the user on this arm, one line each: the loader's notices and the
  /// task axes a short arm controls. The fronts print them once.
  const std::vector<std::string>& notices() const { return notices_; }
  physics::World& world() { return *world_; }
  const physics::World& world() const { return *world_; }
  control::ControlStack& stack() { return stack_; }
  const control::ControlStack& stack() const { return stack_; }
  const RunLog& log() const { return log_; }
  RunLog& log() { return log_; }
  /// After the run: hands the log over whole, leaving this simulation's empty (the Python module
  /// keeps a finished run's log and frees its world).
  RunLog takeLog() noexcept { return std::move(log_); }
  RunStats& stats() { return stats_; }
  const RunStats& stats() const { return stats_; }
  const control::Iso3& worldToTask() const { return world_to_task_; }
  const std::string& activeController() const;
  /// Wall time of the simulator steps in the last cycle, us.
  float physicsUs() const { return physics_us_; }
  /// Every controller type that has run (in order of first use).
  std::vector<std::string> controllersUsed() const;

 private:
  Simulation() = default;
  struct PreparedEvent {
    double t = 0;
    std::vector<act::Action> actions;  // built before the run; a Switch owns its strategy until
                                       // applied (the destructor frees any never applied)
  };
  class SessionInput;
  // create()'s phases, in order; each fails with the scenario's one-line message.
  Result<void> buildArm();                                           // model, q0, notices
  Result<void> buildPlant(physics::WorldConfig& wc);                 // the simulated world
  Result<void> configureController(const physics::WorldConfig& wc);  // the control stack
  Result<void> prepareStrategy();                                    // the first strategy
  Result<void> prepareEvents();                                      // the events' actions
  static void appendPlainActions(const Event& ev, std::vector<act::Action>& out);
  void prepareClock();                             // cycles, steps, reader
  Result<void> logFits(const Options& opt) const;  // against the memory
  Result<void> prepareLog(const Options& opt);     // log and session record
  Error invalid(const std::string& key, int line, const std::string& msg) const;
  void powerUp(PowerUpCache* cache);
  /// The controller's side of a power-up: the sensor port gets each new set in order, the bias
  /// is averaged over the sets of the last kPowerUpBiasS that the port took, and the stack starts.
  void startAfterPowerUp(const std::vector<PowerUpCache::Entry::Set>& sets);
  void noteApplied(const act::Action& a) noexcept;

  Scenario sc_;
  RunMode mode_ = RunMode::kScenario;
  std::shared_ptr<const control::ArmDescription> arm_;
  control::ArmModel model_;
  control::VecJ joint_inertia_;
  std::vector<std::string> notices_;
  std::unique_ptr<physics::World> world_;
  control::ControlStack stack_;
  control::Iso3 world_to_task_ = control::Iso3::Identity();
  std::vector<PreparedEvent> events_;
  std::vector<std::unique_ptr<control::Strategy>> retired_;  // reserved; never freed in a cycle
  std::size_t retired_taken_ = 0;
  size_t next_event_ = 0;
  std::unique_ptr<SessionInput> input_;
  std::optional<JoystickReader> reader_;
  RunLog log_;
  RunStats stats_;
  std::optional<SessionRecord> record_;
  int record_start_type_ = 0;
  control::ParamValues record_start_params_;
  control::Vec6 last_recorded_axes_ = control::Vec6::Constant(2.0);  // none yet
  float physics_us_ = 0;
  double world_t0_ = 0;  // simulator time when control starts (after the power-up on brakes)
  double t_ = 0, dt_ = 0;
  long cycle_index_ = 0, total_cycles_ = 0;
  int max_steps_ = kMaxPhysicsStepsPerCycle;  // simulator steps one cycle may run
  std::uint64_t last_seq_ = 0;
  bool any_set_ = false;
  bool prev_contact_ = false;
  control::HybridMask prev_mode_;
  int type_ = 0;
  std::uint32_t instance_ = 0;
  std::array<bool, control::kMaxStrategies> used_{};  // registry indices that have run
  act::Event pending_event_ = act::Event::kNone;      // for the next log row
  std::uint8_t pending_arg_ = 0;
  act::Event applied_event_ = act::Event::kNone;  // of the last apply() that took effect
  std::uint8_t applied_arg_ = 0;
};

}  // namespace forcelab::app
