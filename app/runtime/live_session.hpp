// A run driven by the periodic real-time control thread, with the UI (or a test) on another
// thread (MuJoCo simulate's rule): the UI renders a copied LiveFrame taken from a triple buffer,
// reads telemetry and markers from rings that drop rather than block, and sends typed Requests
// through a single-producer single-consumer queue that the control thread drains between cycles.
// A new strategy is built and configured on the UI side and handed over by pointer; the old one
// comes back through another queue to be destroyed outside the control thread. Nothing here makes
// the control thread wait for the UI, and nothing the control thread does here allocates.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <variant>

#include "app/runtime/exchange.hpp"
#include "app/runtime/rt.hpp"
#include "app/runtime/simulation.hpp"
#include "control/stack/commands.hpp"

namespace forcelab::app {

/// What the UI draws each frame. Plain data, copied whole.
struct LiveFrame {
  double t = 0;
  long cycles = 0;
  int joints = 0;
  std::array<control::Iso3, control::kMaxJoints> link_pose{};
  control::Iso3 sensor_pose = control::Iso3::Identity(), tool_pose = control::Iso3::Identity();
  control::PaperSignalsF sig;  // RefForc, MezForc, Filter_Forc, Fdot, MezXVel, MezP, SHybrid
  control::Float6 true_force{};
  bool contact = false;
  control::Vec3 contact_point = control::Vec3::Zero();
  bool bidirectional = true;
  double to_force = 2, from_force = 1;
  int strategy = 0;            // index in control::strategies()
  std::uint32_t instance = 0;  // Simulation::strategyInstance(): what a gain request must name
  control::ParamValues gains;
  control::InternalValues internals{};
  control::RoutineTimes routine_us{};
  float physics_us = 0;  // simulator steps of the last cycle
  control::SafetyReason safety = control::SafetyReason::kNone;
  bool paused = false, finished = false, script_playing = false, recording = true;
  control::Vec6 deflection = control::Vec6::Zero();  // newest reader sample
  bool input_connected = false;
  std::uint64_t log_rows = 0, log_capacity = 0;  // rows held, ring size
  std::uint64_t rejected = 0;                    // requests rejected so far (stale gains)
};

/// Fills a frame from a simulation (the control thread between cycles, or any thread while the
/// simulation is not running).
void fillFrame(LiveFrame& f, const Simulation& sim) noexcept;

/// One telemetry sample per control cycle (the plots and the live Figure 3).
struct TelemetryPoint {
  double t = 0;
  control::PaperSignalsF sig;
  control::Float6 true_force{};
  std::array<float, control::kMaxInternals> internals{};
  control::RoutineTimes routine_us{};
  float physics_us = 0;
  std::uint8_t strategy = 0, safety = 0;
};
/// Fills a telemetry point from a simulation (as fillFrame).
void fillTelemetry(TelemetryPoint& p, const Simulation& sim) noexcept;

/// Something that happened at a time, for the plots' vertical markers: an event of control's
/// event table (control/stack/commands.hpp), which also gives its label and colour.
struct Marker {
  act::Event event = act::Event::kNone;
  std::uint8_t arg = 0;  // the event's argument (a strategy, a gain's index, a stop's reason)
  double t = 0;
  int strategy = 0;  // the strategy running after it
};

/// Session controls (not simulation actions).
namespace req {
struct Pause {
  bool on = true;
};
struct Step {};
struct Stop {};
struct PlayScript {};
struct Recording {
  bool on = true;
};
}  // namespace req
using Request =
    std::variant<act::Action, req::Pause, req::Step, req::Stop, req::PlayScript, req::Recording>;

class LiveSession {
 public:
  explicit LiveSession(std::unique_ptr<Simulation> sim);
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  /// Starts the periodic thread at the scenario's control rate. `stop_at_end`: the thread ends
  /// when a scenario run reaches its duration (headless --realtime); a session runs until stop().
  bool start(bool stop_at_end, std::string& err, bool quiet = false);
  /// Asks the thread to stop after the present cycle and joins it.
  void stop();
  /// Waits for the thread to end by itself.
  void join();
  bool running() const { return thread_ && thread_->running(); }

  // ---- UI side ----
  /// Builds and configures the strategy here, then hands it over. False if the queue is full or
  /// `p` is not valid for `info` (control::validateParams).
  bool requestSwitch(const control::StrategyInfo& info, const control::ParamValues& p);
  /// New gains for the strategy the frame shows (its type and instance travel with them). False
  /// if the queue is full or `p` is not valid for that strategy (control::paramsValid).
  bool requestGains(const LiveFrame& frame, const control::ParamValues& p);
  bool post(const Request& r) { return requests_.try_push(r); }
  /// The newest frame (true when it is new since the last call).
  bool latest(LiveFrame& out);
  bool popTelemetry(TelemetryPoint& p) { return telemetry_.try_pop(p); }
  bool popMarker(Marker& m) { return markers_.try_pop(m); }
  std::uint64_t telemetryDropped() const { return telemetry_.dropped(); }
  /// Destroys strategies the control thread has retired.
  void collectRetired();
  const TimingStats* timing() const { return thread_ ? &thread_->stats() : nullptr; }
  RtStatus rtStatus() const { return thread_ ? thread_->rtStatus() : RtStatus{}; }

  /// The simulation: its constant parts (scenario, arm, log ring for export) from any thread;
  /// everything else only while the thread is not running.
  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }
  /// Takes the simulation back (after the thread ended).
  std::unique_ptr<Simulation> releaseSim() {
    stop();
    collectRetired();
    return std::move(sim_);
  }

  /// The control thread's side of one request (also for tests: call it only while the thread is
  /// not running). Real-time safe.
  void apply(Request& r) noexcept;

 private:
  bool work() noexcept;
  void publish() noexcept;
  void mark(act::Event e, std::uint8_t arg = 0) noexcept;
  void passRetired() noexcept;

  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<PeriodicThread> thread_;
  SpscQueue<Request, 64> requests_;
  SpscQueue<control::Strategy*, 64> retired_;
  TripleBuffer<LiveFrame> frames_;
  TelemetryRing<TelemetryPoint, 16384> telemetry_;
  TelemetryRing<Marker, 256> markers_;
  control::Strategy* pending_retired_ = nullptr;
  bool paused_ = false, step_once_ = false, stop_at_end_ = true;
  control::SafetyReason last_safety_ = control::SafetyReason::kNone;
  std::uint64_t rejected_ = 0;
  std::atomic<bool> stop_{false};
};

}  // namespace forcelab::app
