#include "app/runtime/live_session.hpp"

#include <chrono>

namespace forcelab::app {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

LiveSession::LiveSession(std::unique_ptr<Simulation> sim) : sim_(std::move(sim)) {
  last_safety_ = sim_->stack().safety().reason();
  publish();
}

LiveSession::~LiveSession() {
  stop();
  collectRetired();
  Request r;
  while (requests_.try_pop(r)) {
    if (auto* a = std::get_if<act::Action>(&r))
      if (auto* sw = std::get_if<act::Switch>(a)) delete sw->strategy;
  }
  delete pending_retired_;
}

bool LiveSession::start(bool stop_at_end, std::string& err, bool quiet) {
  stop_at_end_ = stop_at_end;
  PeriodicConfig pc;
  pc.rate_hz = sim_->scenario().rates.control;
  pc.watchdog_overruns = sim_->scenario().safety.overrun_limit;
  pc.quiet = quiet;
  // Above a few kHz the kernel's wake-up latency (about 20 us here) is a large part of the
  // period: sleep until 20 us before the deadline, then spin.
  if (pc.rate_hz >= 2000) pc.spin_us = 20;
  thread_ = std::make_unique<PeriodicThread>(pc);
  return thread_->start([this](const CycleInfo&) { return work(); },
                        [this](std::uint64_t) {
                          act::Action a = act::SafetyStop{control::SafetyReason::kWatchdog};
                          sim_->apply(a);
                        },
                        err);
}

void LiveSession::stop() {
  if (!thread_ || !sim_) return;
  thread_->requestStop();
  thread_->join();
  sim_->stats().overruns = static_cast<long>(thread_->stats().overruns.load());
}

void LiveSession::join() {
  if (!thread_ || !sim_) return;
  thread_->join();
  sim_->stats().overruns = static_cast<long>(thread_->stats().overruns.load());
}

bool LiveSession::requestSwitch(const control::StrategyInfo& info, const control::ParamValues& p) {
  std::string err;
  std::unique_ptr<control::Strategy> s = sim_->makeStrategy(info, p, err);
  if (!s) return false;  // values the law refuses (validateParams): nothing to send
  act::Switch sw;
  sw.strategy = s.get();
  sw.type = control::strategyIndex(info.type);
  sw.params = p;
  if (!requests_.try_push(Request{act::Action{sw}})) return false;
  s.release();  // now owned by the control thread
  return true;
}

bool LiveSession::requestGains(const LiveFrame& frame, const control::ParamValues& p) {
  const auto& all = control::strategies();
  if (frame.strategy < 0 || frame.strategy >= static_cast<int>(all.size()) ||
      !control::paramsValid(all[static_cast<std::size_t>(frame.strategy)], p, sim_->joints()))
    return false;  // validated where it is made; the stack refuses it again in the cycle
  act::Gains g;
  g.type = frame.strategy;
  g.instance = frame.instance;
  g.params = p;
  return requests_.try_push(Request{act::Action{g}});
}

bool LiveSession::latest(LiveFrame& out) {
  const bool fresh = frames_.update();
  out = frames_.read();
  return fresh;
}

void LiveSession::collectRetired() {
  control::Strategy* s = nullptr;
  while (retired_.try_pop(s)) delete s;
}

void LiveSession::passRetired() noexcept {
  for (;;) {
    if (pending_retired_ == nullptr) pending_retired_ = sim_->takeRetired();
    if (pending_retired_ == nullptr) return;
    if (!retired_.try_push(pending_retired_)) return;  // the UI is behind: try next cycle
    pending_retired_ = nullptr;
  }
}

void LiveSession::mark(act::Event e, std::uint8_t arg) noexcept {
  if (act::eventInfo(e).marker.empty()) return;
  Marker m;
  m.event = e;
  m.arg = arg;
  m.t = sim_->time();
  m.strategy = sim_->strategyType();
  markers_.push(m);
}

void LiveSession::apply(Request& r) noexcept {
  std::visit(
      [&](auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, act::Action>) {
          if (!sim_->apply(x)) {
            ++rejected_;
            return;
          }
          // A stop is marked when the stack's reason changes, whatever tripped it (work()).
          if (sim_->appliedEvent() != act::Event::kSafetyStop)
            mark(sim_->appliedEvent(), sim_->appliedArg());
        } else if constexpr (std::is_same_v<T, req::Pause>) {
          paused_ = x.on;
        } else if constexpr (std::is_same_v<T, req::Step>) {
          step_once_ = true;
        } else if constexpr (std::is_same_v<T, req::Stop>) {
          stop_.store(true, std::memory_order_relaxed);
        } else if constexpr (std::is_same_v<T, req::PlayScript>) {
          sim_->playScript();
          mark(act::Event::kScript);
        } else if constexpr (std::is_same_v<T, req::Recording>) {
          sim_->setRecording(x.on);
        }
      },
      r);
  passRetired();
}

bool LiveSession::work() noexcept {
  Request r;
  while (requests_.try_pop(r)) apply(r);
  passRetired();
  if (stop_.load(std::memory_order_relaxed)) return false;
  if (stop_signals::requested()) return false;
  if (sim_->finished()) {
    publish();
    return !stop_at_end_;
  }
  if (paused_ && !step_once_) {
    publish();
    return true;
  }
  step_once_ = false;
  const auto t0 = Clock::now();
  sim_->cycle();
  sim_->recordCycleTime(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  const control::SafetyReason now = sim_->stack().safety().reason();
  if (now != last_safety_ && now != control::SafetyReason::kNone)
    mark(act::Event::kSafetyStop, static_cast<std::uint8_t>(now));
  last_safety_ = now;
  publish();
  TelemetryPoint p;
  fillTelemetry(p, *sim_);
  telemetry_.push(p);
  return !(stop_at_end_ && sim_->finished());
}

void fillFrame(LiveFrame& f, const Simulation& sim) noexcept {
  const control::ControlStack& stack = sim.stack();
  const physics::GroundTruth& tr = sim.world().truth();
  f.t = sim.time();
  f.cycles = sim.stats().cycles;
  f.joints = sim.joints();
  f.link_pose = tr.link_pose;
  f.sensor_pose = tr.sensor_pose;
  f.tool_pose = tr.tool_pose;
  f.sig = control::toStored(stack.signals());
  f.true_force = control::toFloat6(tr.contact_wrench_task);
  f.contact = tr.contact;
  f.contact_point = tr.contact_point;
  f.bidirectional = stack.hybrid().bidirectional();
  f.to_force = stack.hybrid().toForce();
  f.from_force = stack.hybrid().fromForce();
  f.strategy = sim.strategyType();
  f.instance = sim.strategyInstance();
  f.gains = stack.params();
  if (stack.strategy() != nullptr) stack.strategy()->internals(f.internals);
  f.routine_us = stack.routineUs();
  f.physics_us = sim.physicsUs();
  f.safety = stack.safety().reason();
  f.finished = sim.finished();
  f.script_playing = sim.scriptPlaying();
  f.recording = sim.log().recording();
  f.deflection = sim.lastReaderSample().axes;
  f.input_connected = sim.lastReaderSample().connected;
  f.log_rows = sim.log().size();
  f.log_capacity = sim.log().capacity();
}

void fillTelemetry(TelemetryPoint& p, const Simulation& sim) noexcept {
  const control::ControlStack& stack = sim.stack();
  const control::PaperSignals& z = stack.signals();
  p.t = stack.state().t;
  p.sig = control::toStored(z);
  p.true_force = control::toFloat6(sim.world().truth().contact_wrench_task);
  control::InternalValues iv{};
  if (stack.strategy() != nullptr) stack.strategy()->internals(iv);
  for (std::size_t i = 0; i < iv.size(); ++i) p.internals[i] = static_cast<float>(iv[i]);
  p.routine_us = stack.routineUs();
  p.physics_us = sim.physicsUs();
  p.strategy = static_cast<std::uint8_t>(sim.strategyType());
  p.safety = static_cast<std::uint8_t>(stack.safety().reason());
}

void LiveSession::publish() noexcept {
  LiveFrame& f = frames_.writeBuffer();
  fillFrame(f, *sim_);
  f.paused = paused_;
  f.rejected = rejected_;
  frames_.publish();
}

}  // namespace forcelab::app
