#include "app/runtime/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "app/runtime/memory.hpp"
#include "control/sensing/sgtoft.hpp"

namespace forcelab::app {

using control::Vec6;
using control::VecJ;

/// The reader's source: in a scenario run the script; in a session the live device, or the
/// script while it plays (from the moment it was asked for, over the scenario's duration).
class Simulation::SessionInput final : public InputSource {
 public:
  SessionInput(std::vector<InputEntry> script, double duration, bool playing)
      : script_(std::move(script)), duration_(duration), playing_(playing) {}
  InputSample sample(double t) override {
    if (playing_ && (live_ == nullptr || t - t0_ < duration_ + 1e-9))
      return script_.sample(t - t0_);
    playing_ = false;
    if (live_ != nullptr) return live_->sample(t);
    return InputSample{};
  }
  void play(double t0) noexcept {
    t0_ = t0;
    playing_ = true;
  }
  bool playing() const noexcept { return playing_; }
  void setLive(InputSource* live) noexcept {
    live_ = live;
    playing_ = false;
  }

 private:
  ScriptedInput script_;
  double duration_;
  double t0_ = 0;
  bool playing_;
  InputSource* live_ = nullptr;
};

namespace {

std::string gainList(const control::StrategyInfo& info) {
  std::string s;
  for (const auto& p : info.params) {
    if (!s.empty()) s += ", ";
    s += p.name;
  }
  return s;
}

/// The task axes an arm of fewer than six joints can control at q0: force axes first, then the
/// translations, then the rotations, each kept while it adds a rank to the task Jacobian.
control::AxisSet reachableAxes(const control::ArmModel& m, const VecJ& q0, const control::Mat3& R,
                               const std::array<bool, control::kAxes>& force_axes) {
  if (m.nj >= control::kAxes) return control::kAllAxes;
  control::ArmData d = control::makeData(m);
  control::fkj(m, d, q0);
  control::Jac Jt(6, m.nj);
  Jt.topRows<3>() = R * d.J.topRows<3>();
  Jt.bottomRows<3>() = R * d.J.bottomRows<3>();
  std::array<int, 6> order{};
  int k = 0;
  for (int i = 0; i < 6; ++i)
    if (force_axes[static_cast<std::size_t>(i)]) order[static_cast<std::size_t>(k++)] = i;
  for (int i = 0; i < 6; ++i)
    if (!force_axes[static_cast<std::size_t>(i)]) order[static_cast<std::size_t>(k++)] = i;
  control::AxisSet set = 0;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, control::kMaxJoints> rows(0, m.nj);
  int rank = 0;
  for (int axis : order) {
    if (rank == m.nj) break;
    auto trial = rows;
    trial.conservativeResize(rank + 1, m.nj);
    trial.row(rank) = Jt.row(axis);
    Eigen::FullPivLU<decltype(trial)> lu(trial);
    lu.setThreshold(1e-6);
    if (lu.rank() > rank) {
      rows = trial;
      ++rank;
      set = static_cast<control::AxisSet>(set | (1u << axis));
    }
  }
  return set;
}

/// One line: which task axes a short arm controls.
std::string axesNotice(int nj, control::AxisSet axes) {
  static constexpr const char* kNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
  std::string on, off;
  for (int i = 0; i < control::kAxes; ++i) {
    std::string& s = ((axes >> i) & 1u) != 0 ? on : off;
    if (!s.empty()) s.push_back(' ');
    s.append(kNames[i]);
  }
  std::string out = "a ";
  out.append(std::to_string(nj)).append("-joint arm controls task axes ").append(on);
  out.append(" at q0; ").append(off).append(" kept out of control (neither commanded nor damped)");
  return out;
}

}  // namespace

control::ParamValues startParams(const Scenario& sc, int joints, const control::VecJ& joint_inertia,
                                 const control::StrategyInfo& info,
                                 const std::map<std::string, control::GainValue>& gains) {
  control::ParamValues p = control::defaultParams(info, joints, &joint_inertia);
  for (std::size_t i = 0; i < info.params.size(); ++i) {
    const auto& spec = info.params[i];
    if (spec.default_from.empty()) continue;
    if (const std::optional<double> d = scenarioNumber(sc, spec.default_from))
      p.v[i].setConstant(*d);
  }
  for (const auto& [name, value] : gains) {
    const int i = control::paramIndex(info, name);
    if (i >= 0) p.v[static_cast<std::size_t>(i)] = value;
  }
  return p;
}

control::ParamValues Simulation::paramsFor(
    const control::StrategyInfo& info,
    const std::map<std::string, control::GainValue>& gains) const {
  return startParams(sc_, model_.nj, joint_inertia_, info, gains);
}

std::unique_ptr<control::Strategy> Simulation::makeStrategy(const control::StrategyInfo& info,
                                                            const control::ParamValues& p,
                                                            std::string& err) const {
  return control::makeStrategy(info, p, model_, err);
}

const std::string& Simulation::activeController() const {
  return log_.controller_names[static_cast<std::size_t>(type_)];
}

std::vector<std::string> Simulation::controllersUsed() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < log_.controller_names.size() && i < used_.size(); ++i)
    if (used_[i]) out.push_back(log_.controller_names[i]);
  return out;
}

Simulation::~Simulation() {
  for (auto& e : events_)
    for (auto& a : e.actions)
      if (auto* sw = std::get_if<act::Switch>(&a)) delete sw->strategy;
}

double Simulation::logBytes(const Scenario& sc, RunMode mode) {
  const auto row = static_cast<double>(RunLog::kRowBytes);
  if (mode == RunMode::kScenario)
    return (std::floor(sc.duration * sc.rates.control + 1e-9) + 1) * row;
  return std::floor(sc.log.memory_mb * 1048576.0 / row) * row;
}

Error Simulation::invalid(const std::string& key, int line, const std::string& msg) const {
  return Error{ScenarioError{sc_.file, key, line, msg}.str()};
}

Result<std::unique_ptr<Simulation>> Simulation::create(const Scenario& sc, const Options& opt) {
  std::unique_ptr<Simulation> sim(new Simulation());
  sim->sc_ = sc;
  sim->mode_ = opt.mode;
  physics::WorldConfig wc;
  if (Result<void> r = sim->buildArm(); !r) return r.failure();
  if (Result<void> r = sim->buildPlant(wc); !r) return r.failure();
  if (Result<void> r = sim->configureController(wc); !r) return r.failure();
  if (Result<void> r = sim->prepareStrategy(); !r) return r.failure();
  if (Result<void> r = sim->prepareEvents(); !r) return r.failure();
  sim->prepareClock();
  if (Result<void> r = sim->prepareLog(opt); !r) return r.failure();
  sim->powerUp(opt.power_ups);
  sim->restartRecord();
  return sim;
}

Result<void> Simulation::buildArm() {
  const Scenario& sc = sc_;
  if (!sc.arm.desc) return invalid("arm.model", 0, "the arm description was not loaded");
  arm_ = sc.arm.desc;
  model_ = control::buildModel(*arm_);
  const int nj = model_.nj;
  if (sc.arm.q0.size() != nj) {
    return invalid("arm.q0", 0,
                   "found " + std::to_string(sc.arm.q0.size()) + " numbers; allowed " +
                       std::to_string(nj) + " (one per joint of " + sc.arm.model + ")");
  }
  {
    // Each joint's effective inertia at the start pose: the scale of the joint-space defaults.
    control::ArmData d = control::makeData(model_);
    control::massMatrix(model_, d, sc.arm.q0);
    joint_inertia_ = control::effectiveJointInertia(d);
  }
  notices_ = arm_->notices;
  if (!sc.arm.q0_notice.empty()) notices_.push_back(sc.arm.q0_notice);
  return {};
}

Result<void> Simulation::buildPlant(physics::WorldConfig& wc) {
  const Scenario& sc = sc_;
  const int nj = model_.nj;
  wc.arm = *arm_;
  wc.q0 = sc.arm.q0;
  wc.surface = sc.surface;
  wc.actuator = sc.actuator;
  wc.actuator.torque_limit.resize(nj);
  for (int j = 0; j < nj; ++j) {
    const double given = j < sc.actuator.torque_limit.size() ? sc.actuator.torque_limit[j] : -1;
    wc.actuator.torque_limit[j] =
        given > 0 ? given : arm_->joints[static_cast<std::size_t>(j)].effort;
  }
  wc.sensor.rate = sc.rates.sensor;
  wc.sensor.force_noise = sc.sensor.noise;
  wc.sensor.torque_noise = sc.sensor.noise * sc.sensor.torque_noise_arm;
  wc.sensor.resolver_bits = sc.sensor.resolver_bits;
  wc.physics_rate = sc.rates.physics;
  wc.seed = sc.seed;
  try {
    world_ = std::make_unique<physics::World>(wc);
  } catch (const std::exception& e) {
    // physics::World throws on an arm it cannot build; the room boundary turns it into a Result.
    return invalid("arm.model", 0, std::string("the simulator cannot build this arm: ") + e.what());
  }
  world_to_task_ = physics::taskFrame(wc.surface);
  return {};
}

Result<void> Simulation::configureController(const physics::WorldConfig& wc) {
  // The scenario holds the stack's own settings.
  const Scenario& sc = sc_;
  control::StackConfig cfg;
  cfg.control_rate = sc.rates.control;
  cfg.interpolator_rate = sc.rates.interpolator;
  cfg.joystick_rate = sc.rates.joystick;
  cfg.filters = sc.filters;
  cfg.hybrid = sc.hybrid;
  cfg.drop = sc.sensor.drop;
  cfg.teleop = sc.teleop;
  cfg.safety = sc.safety.limits;  // joint_speed empty: the URDF's velocity limits
  cfg.safety.torque_limit = wc.actuator.torque_limit;
  cfg.safety.sensor_rate = sc.rates.sensor;
  cfg.world_to_task = world_to_task_;
  cfg.axes =
      reachableAxes(model_, sc.arm.q0, world_to_task_.linear().transpose(), sc.hybrid.force_axes);
  if (cfg.axes != control::kAllAxes) notices_.push_back(axesNotice(model_.nj, cfg.axes));
  if (std::string e = stack_.configure(&model_, cfg); !e.empty()) {
    return invalid("", 0, "the controller cannot be configured: " + e);
  }
  return {};
}

Result<void> Simulation::prepareStrategy() {
  const Scenario& sc = sc_;
  for (const auto& s : control::strategies()) log_.controller_names.emplace_back(s.type);
  const control::StrategyInfo* info = control::findStrategy(sc.controller.type);
  if (info == nullptr) return invalid("controller.type", sc.controller.line, "unknown strategy");
  for (const auto& [name, v] : sc.controller.gains) {
    if (control::paramIndex(*info, name) < 0)
      return invalid("controller.gains." + name, sc.controller.line,
                     "not a gain of " + std::string(info->type) + "; allowed: " + gainList(*info));
  }
  const control::ParamValues p = paramsFor(*info, sc.controller.gains);
  std::string why;
  std::unique_ptr<control::Strategy> first = makeStrategy(*info, p, why);
  if (!first) return invalid("controller.gains", sc.controller.line, why);
  type_ = control::strategyIndex(info->type);
  used_[static_cast<std::size_t>(type_)] = true;
  stack_.swapStrategy(std::move(first), info, p);
  return {};
}

Result<void> Simulation::prepareEvents() {
  // Every strategy the events switch to is built and configured now, outside the cycle.
  const Scenario& sc = sc_;
  const control::StrategyInfo* cur = control::findStrategy(sc.controller.type);
  control::ParamValues cur_p = paramsFor(*cur, sc.controller.gains);  // prepareStrategy's
  for (size_t k = 0; k < sc.events.size(); ++k) {
    const Event& ev = sc.events[k];
    PreparedEvent pe;
    pe.t = ev.t;
    const std::string key = "events[" + std::to_string(k) + "]";
    if (ev.controller) {
      const control::StrategyInfo* ni = control::findStrategy(ev.controller->type);
      if (ni == nullptr) return invalid(key + ".controller.type", ev.line, "unknown strategy");
      const control::ParamValues np = paramsFor(*ni, ev.controller->gains);
      std::string why;
      std::unique_ptr<control::Strategy> made = makeStrategy(*ni, np, why);
      if (!made) return invalid(key + ".controller.gains", ev.line, why);
      act::Switch sw;
      sw.strategy = made.release();
      sw.type = control::strategyIndex(ni->type);
      sw.params = np;
      pe.actions.emplace_back(sw);
      cur = ni;
      cur_p = np;
    }
    if (!ev.gains.empty()) {
      for (const auto& [name, value] : ev.gains) {
        const int i = control::paramIndex(*cur, name);
        if (i < 0)
          return invalid(key + ".gains." + name, ev.line,
                         "not a gain of the strategy running then (" + std::string(cur->type) +
                             "); allowed: " + gainList(*cur));
        cur_p.v[static_cast<std::size_t>(i)] = value;
      }
      act::Gains g;
      g.type = control::strategyIndex(cur->type);
      g.instance = 0;  // filled when applied: the scenario's own events name the running law
      g.params = cur_p;
      pe.actions.emplace_back(g);
    }
    appendPlainActions(ev, pe.actions);
    events_.push_back(std::move(pe));
  }
  retired_.reserve(events_.size() + 256);
  return {};
}

void Simulation::appendPlainActions(const Event& ev, std::vector<act::Action>& out) {
  if (ev.bidirectional) out.emplace_back(act::Bidirectional{*ev.bidirectional});
  if (ev.thresholds) out.emplace_back(act::Thresholds{(*ev.thresholds)[0], (*ev.thresholds)[1]});
  if (ev.zero_sensor) out.emplace_back(act::ZeroSensor{});
  if (ev.safety_stop) out.emplace_back(act::SafetyStop{*ev.safety_stop});
  if (ev.clear_stop) out.emplace_back(act::ClearStop{});
  if (ev.sensor_fault)
    out.emplace_back(act::PlantFault{act::PlantFault::Part::kForceSensor, *ev.sensor_fault});
  if (ev.resolver_fault)
    out.emplace_back(act::PlantFault{act::PlantFault::Part::kResolvers, *ev.resolver_fault});
}

void Simulation::prepareClock() {
  const Scenario& sc = sc_;
  dt_ = 1.0 / sc.rates.control;
  total_cycles_ = static_cast<long>(std::floor(sc.duration * sc.rates.control + 1e-9)) + 1;
  // The simulator steps one cycle runs: the rates' ratio, rounded up, and never more than the
  // parser's bound (a cycle's wall time stays bounded whatever the caller built).
  max_steps_ = static_cast<int>(std::min<double>(
      kMaxPhysicsStepsPerCycle + 1, std::ceil(sc.rates.physics / sc.rates.control - 1e-9) + 1));
  input_ = std::make_unique<SessionInput>(sc.input, sc.duration, mode_ == RunMode::kScenario);
  reader_.emplace(*input_, sc.rates.joystick);
}

Result<void> Simulation::logFits(const Options& opt) const {
  // The log is allocated (and touched) before the first cycle: it must fit in the memory the
  // machine has, which is said now rather than found out while it fills or at the write.
  const Scenario& sc = sc_;
  const double bytes = logBytes(sc, opt.mode);
  const MemoryBudget mem = availableMemory();
  const double allowed = kMaxLogMemoryFraction * static_cast<double>(mem.bytes);
  if (bytes <= allowed) return {};
  const double rows = bytes / static_cast<double>(RunLog::kRowBytes);
  char buf[400];
  const std::string lock =
      opt.locks_memory ? "; the real-time thread locks it all in RAM (mlockall)" : "";
  if (opt.mode == RunMode::kScenario) {
    std::snprintf(buf, sizeof buf,
                  "found %g s at %g Hz control: a log of %.0f rows x %zu B = %.0f bytes "
                  "(%s)%s; allowed at most %.0f bytes (%s), half of the %s available (%s)",
                  sc.duration, sc.rates.control, rows, RunLog::kRowBytes, bytes,
                  humanBytes(bytes).c_str(), lock.c_str(), allowed, humanBytes(allowed).c_str(),
                  humanBytes(double(mem.bytes)).c_str(), mem.source.c_str());
    return invalid("duration", 0, buf);
  }
  std::snprintf(buf, sizeof buf,
                "found %g MiB for the session's log ring (%.0f bytes)%s; allowed at most "
                "%.0f bytes (%s), half of the %s available (%s)",
                sc.log.memory_mb, bytes, lock.c_str(), allowed, humanBytes(allowed).c_str(),
                humanBytes(double(mem.bytes)).c_str(), mem.source.c_str());
  return invalid("log.memory_mb", 0, buf);
}

Result<void> Simulation::prepareLog(const Options& opt) {
  if (Result<void> r = logFits(opt); !r) return r;
  const Scenario& sc = sc_;
  try {
    log_.reserve(
        static_cast<size_t>(logBytes(sc, opt.mode) / static_cast<double>(RunLog::kRowBytes)));
  } catch (const std::bad_alloc&) {
    return invalid(opt.mode == RunMode::kScenario ? "duration" : "log.memory_mb", 0,
                   "found a log of " + humanBytes(logBytes(sc, opt.mode)) +
                       " that cannot be allocated; allowed a log that fits in memory");
  }
  if (opt.mode == RunMode::kSession && opt.record_inputs > 0) {
    record_.emplace();
    record_->inputs.reserve(opt.record_inputs);
    record_->actions.reserve(std::max<std::size_t>(opt.record_inputs / 4, 4096));
  }
  return {};
}

std::shared_ptr<const PowerUpCache::Entry> PowerUpCache::find(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = map_.find(key);
  return it == map_.end() ? nullptr : it->second;
}

void PowerUpCache::store(const std::string& key, std::shared_ptr<const Entry> e) {
  std::lock_guard<std::mutex> lock(mu_);
  if (map_.size() >= kCapacity) map_.clear();
  map_[key] = std::move(e);
}

long PowerUpCache::restored() const {
  std::lock_guard<std::mutex> lock(mu_);
  return restored_;
}
long PowerUpCache::simulated() const {
  std::lock_guard<std::mutex> lock(mu_);
  return simulated_;
}
long PowerUpCache::refused() const {
  std::lock_guard<std::mutex> lock(mu_);
  return refused_;
}

void Simulation::powerUp(PowerUpCache* cache) {
  std::string key;
  if (cache != nullptr) {
    key = physics::stateKey(world_->config());
    if (auto e = cache->find(key); e && world_->restoreState(*e->world)) {
      {
        std::lock_guard<std::mutex> lock(cache->mu_);
        ++cache->restored_;
      }
      startAfterPowerUp(e->sets);
      return;
    }
  }
  // The arm powers up on its joint brakes (the plant's hardware, not the controller): the sensor
  // is zeroed at rest before control starts, as on the real arm. Without this the start-up bias
  // would include the tool's inertial force while the arm accelerates.
  // The brakes are a joint PD on the start pose, critically damped at 60 rad/s on each joint's own
  // inertia (the mass matrix's diagonal at q0: stiff on the heavy shoulder, soft on a light wrist,
  // stable at any physics rate above 200 Hz). With an inaccurate actuator (torque_scale < 1) they
  // settle a little below q0; the bias is averaged over the last 0.2 s, when the arm is at rest (an
  // arm still ringing would put the tool's inertial force into the bias). A stop signal ends it
  // early (the run will not start, and nothing is kept).
  constexpr double kOmega = 60;  // rad/s
  const VecJ q0 = sc_.arm.q0;
  control::ArmData d = control::makeData(model_);
  control::massMatrix(model_, d, q0);
  const VecJ inertia = d.M.diagonal();
  const VecJ kb = inertia * (kOmega * kOmega);
  const VecJ db = inertia * (2 * kOmega);
  auto e = std::make_shared<PowerUpCache::Entry>();
  const int steps = static_cast<int>(std::lround(kPowerUpBrakeS / world_->dt()));
  // At most one set a step, and one a sensor period (a bound for the reserve only).
  e->sets.reserve(static_cast<std::size_t>(
      std::min<double>(steps, std::ceil(kPowerUpBrakeS * sc_.rates.sensor) + 2)));
  bool complete = true;
  bool have = false;
  std::uint64_t seq = 0;
  for (int k = 0; k < steps; ++k) {
    if (k == steps / 2) stop_signals::testPause("power-up");
    if (stop_signals::requested()) {
      complete = false;
      break;
    }
    const physics::GroundTruth& tr = world_->truth();
    control::gravity(model_, d, tr.q);
    world_->step(d.g + kb.cwiseProduct(q0 - tr.q) - db.cwiseProduct(tr.qd));
    control::StrainGaugeSet g;
    if (world_->latestGauges(g) && (!have || g.seq != seq)) {
      have = true;
      seq = g.seq;
      e->sets.push_back({g, world_->time()});
    }
  }
  if (cache != nullptr && complete) {
    e->world = world_->saveState();
    std::lock_guard<std::mutex> lock(cache->mu_);
    ++(e->world ? cache->simulated_ : cache->refused_);
  }
  startAfterPowerUp(e->sets);
  if (cache != nullptr && e->world) cache->store(key, std::move(e));
}

void Simulation::startAfterPowerUp(const std::vector<PowerUpCache::Entry::Set>& sets) {
  constexpr double kBiasFrom = kPowerUpBrakeS - kPowerUpBiasS;  // s
  control::GaugeVec sum = control::GaugeVec::Zero();
  int n = 0;
  control::StrainGaugeSet last;
  for (const PowerUpCache::Entry::Set& s : sets) {
    any_set_ = true;
    last_seq_ = s.set.seq;
    stack_.sensor().onSet(s.set);
    if (s.world_t > kBiasFrom && stack_.sensor().newest().seq == s.set.seq) {
      sum += s.set.counts;
      ++n;
      last = s.set;
    }
  }
  world_t0_ = world_->time();
  if (n > 0) {
    last.counts = sum / n;
    stack_.start(0.0, world_->readJoints(), &last);
  } else {
    stack_.start(0.0, world_->readJoints(), nullptr);
  }
}

void Simulation::setLiveInput(InputSource* live) { input_->setLive(live); }

void Simulation::playScript() noexcept {
  input_->play(t_);
  if (pending_event_ == act::Event::kNone) pending_event_ = act::Event::kScript;
}

bool Simulation::scriptPlaying() const noexcept { return input_->playing(); }

void Simulation::restartRecord() {
  record_start_type_ = type_;
  record_start_params_ = stack_.params();
  last_recorded_axes_.setConstant(2.0);
  if (!record_) return;
  record_->inputs.clear();
  record_->actions.clear();
  record_->inputs_lost = record_->actions_lost = 0;
  record_->first_cycle = cycle_index_;
}

void Simulation::noteApplied(const act::Action& a) noexcept {
  if (!record_) return;
  if (record_->actions.size() == record_->actions.capacity()) {
    ++record_->actions_lost;
    return;
  }
  record_->actions.push_back({cycle_index_, a});
  if (auto* sw = std::get_if<act::Switch>(&record_->actions.back().action)) sw->strategy = nullptr;
}

bool Simulation::apply(act::Action& a) noexcept {
  bool ok = true;
  std::uint8_t arg = 0;  // the event's argument, as kEvents' row for this action reads it
  std::visit(
      [&](auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, act::Switch>) {
          const auto& info = control::strategies()[static_cast<std::size_t>(x.type)];
          std::unique_ptr<control::Strategy> old =
              stack_.swapStrategy(std::unique_ptr<control::Strategy>(x.strategy), &info, x.params);
          x.strategy = nullptr;
          if (retired_.size() < retired_.capacity())
            retired_.push_back(std::move(old));
          else
            old.release();  // never free in the cycle (the reserve covers every normal use)
          type_ = x.type;
          ++instance_;
          used_[static_cast<std::size_t>(x.type)] = true;
          arg = static_cast<std::uint8_t>(x.type);
        } else if constexpr (std::is_same_v<T, act::Gains>) {
          if (x.type != type_ || x.instance != instance_) {
            ok = false;
            return;
          }
          const control::ParamValues& before = stack_.params();
          for (int i = 0; i < x.params.n; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (before.v[k].size() != x.params.v[k].size() || before.v[k] != x.params.v[k]) {
              arg = static_cast<std::uint8_t>(i);
              break;
            }
          }
          if (!stack_.setParams(x.params)) {  // not valid for the law (refused by the stack)
            ok = false;
            return;
          }
        } else if constexpr (std::is_same_v<T, act::Bidirectional>) {
          stack_.setBidirectional(x.on);
          arg = x.on ? 1 : 0;
        } else if constexpr (std::is_same_v<T, act::Thresholds>) {
          stack_.setThresholds(x.to_force, x.from_force);
        } else if constexpr (std::is_same_v<T, act::ZeroSensor>) {
          stack_.zeroSensor();
        } else if constexpr (std::is_same_v<T, act::SafetyStop>) {
          stack_.tripSafety(x.reason);
          arg = static_cast<std::uint8_t>(x.reason);
        } else if constexpr (std::is_same_v<T, act::ClearStop>) {
          stack_.clearStop();
        } else if constexpr (std::is_same_v<T, act::PlantFault>) {
          if (x.part == act::PlantFault::Part::kForceSensor)
            world_->setSensorFault(x.on);
          else
            world_->setResolverFault(x.on);
        } else {
          static_assert(sizeof(T) == 0, "every action is applied");
        }
      },
      a);
  if (!ok) return false;
  noteApplied(a);
  applied_event_ = act::eventOf(a);
  applied_arg_ = arg;
  // One event a row: the first applied in a cycle that the log shows.
  if (pending_event_ == act::Event::kNone && act::logged(applied_event_)) {
    pending_event_ = applied_event_;
    pending_arg_ = arg;
  }
  return true;
}

control::Strategy* Simulation::takeRetired() noexcept {
  if (retired_taken_ >= retired_.size()) return nullptr;
  return retired_[retired_taken_++].release();
}

void Simulation::recordCycleTime(double us) noexcept { stats_.cycle_us.record(us); }

void Simulation::cycle() noexcept {
  if (finished()) return;
  controlStep();
  plantStep();
}

void Simulation::controlStep() noexcept {
  // Scenario events due now: the scenario's own gain changes name the law running then.
  while (next_event_ < events_.size() && events_[next_event_].t <= t_ + 1e-9) {
    for (act::Action& a : events_[next_event_].actions) {
      if (auto* g = std::get_if<act::Gains>(&a)) g->instance = instance_;
      apply(a);
    }
    ++next_event_;
  }
  // The 30 Hz joystick reader, on the controller's clock.
  ReaderSample rs;
  if (reader_->poll(t_, rs)) {
    stack_.pushDeflection(rs.axes);
    if (record_ && rs.axes != last_recorded_axes_) {
      last_recorded_axes_ = rs.axes;
      if (record_->inputs.size() < record_->inputs.capacity())
        record_->inputs.push_back({cycle_index_, rs.axes});
      else
        ++record_->inputs_lost;
    }
  }

  const control::CycleResult& r = stack_.cycle(t_, world_->readResolvers());
  const control::PaperSignals& z = stack_.signals();
  const physics::GroundTruth& truth = world_->truth();

  // Statistics from the simulator's own contact signal and the hybrid switch.
  for (int i = 0; i < control::kAxes; ++i)
    if (z.shybrid.force(i) != prev_mode_.force(i)) ++stats_.mode_switches;
  prev_mode_ = z.shybrid;
  if (prev_contact_ && !truth.contact) ++stats_.contact_losses;
  prev_contact_ = truth.contact;
  stats_.max_force = std::max(stats_.max_force, truth.contact_wrench_task.head<3>().norm());
  if (r.safety != control::SafetyReason::kNone && !stats_.safety) {
    stats_.safety = r.safety;
    stats_.safety_t = t_;
  }

  LogRow row;
  row.t = t_;
  row.sig = control::toStored(z);
  row.true_forc = control::toFloat6(truth.contact_wrench_task);
  row.ref_p = control::toFloat6(stack_.state().x_c);
  for (int j = 0; j < model_.nj; ++j)
    row.tau[static_cast<std::size_t>(j)] = static_cast<float>(r.tau[j]);
  row.contact = truth.contact;
  row.controller = static_cast<std::uint8_t>(type_);
  row.safety = static_cast<std::uint8_t>(r.safety);
  row.event = static_cast<std::uint8_t>(pending_event_);
  row.event_arg = pending_arg_;
  pending_event_ = act::Event::kNone;
  log_.append(row);
}

void Simulation::plantStep() noexcept {
  const VecJ& tau = stack_.result().tau;
  // Actuators and plant until the next control instant. Every strain-gauge set the sensor
  // produces goes to the interrupt handler (which drops one in `drop`).
  ++cycle_index_;
  const double t_next = static_cast<double>(cycle_index_) * dt_;
  const auto t_phys = std::chrono::steady_clock::now();
  // Bounded by max_steps_ (the rates' ratio), and a stop signal ends the steps at once (the run
  // ends after this cycle anyway).
  for (int k = 0; k < max_steps_ && world_->time() - world_t0_ < t_next - 0.25 * world_->dt();
       ++k) {
    if (stop_signals::requested()) break;
    world_->step(tau);
    control::StrainGaugeSet g;
    if (world_->latestGauges(g) && (!any_set_ || g.seq != last_seq_)) {
      any_set_ = true;
      last_seq_ = g.seq;
      stack_.sensor().onSet(g);
    }
  }
  physics_us_ =
      std::chrono::duration<float, std::micro>(std::chrono::steady_clock::now() - t_phys).count();
  t_ = t_next;
  ++stats_.cycles;
}

}  // namespace forcelab::app
