#include "control/stack/control_stack.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "control/model/task_math.hpp"
#include "control/sensing/sgtoft.hpp"
#include "control/strategies/free_axis.hpp"

namespace forcelab::control {

namespace {
using Clock = std::chrono::steady_clock;
float usBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<float, std::micro>(b - a).count();
}
void setRoutine(RoutineTimes& r, Routine k, Clock::time_point a, Clock::time_point b) {
  r[static_cast<int>(k)] = usBetween(a, b);
}
}  // namespace

std::string ControlStack::configure(const ArmModel* model, const StackConfig& cfg) {
  if (model == nullptr || model->nj < 1 || model->nj > kMaxJoints) return "no arm model";
  if (!(cfg.control_rate > 0) || !std::isfinite(cfg.control_rate))
    return "control rate must be > 0";
  if (!(cfg.interpolator_rate > 0) || cfg.interpolator_rate > cfg.control_rate)
    return "interpolator rate must be in (0, control rate]";
  const int n = model->nj;
  for (int j = 0; j < n; ++j) {
    const int w = cfg.filters.velocity_window[static_cast<std::size_t>(j)];
    if (w < 1 || w > VelocityAverager::kMaxWindow)
      return "velocity window of joint " + std::to_string(j + 1) + ": found " + std::to_string(w) +
             "; allowed 1 to " + std::to_string(VelocityAverager::kMaxWindow) + " cycles";
  }
  if (!(cfg.filters.force_cutoff > 0) || !std::isfinite(cfg.filters.force_cutoff))
    return "force filter cutoff must be finite and > 0";
  if (cfg.drop < 0 || cfg.drop == 1)
    return "sensor drop: found " + std::to_string(cfg.drop) +
           "; allowed 0 (keep every set) or 2 and more";
  if (std::string e = interp_.configure(cfg.joystick_rate, cfg.interpolator_rate); !e.empty())
    return e;
  if (std::string e = hybrid_.configure(cfg.hybrid); !e.empty()) return e;
  dt_ = 1.0 / cfg.control_rate;
  if (std::string e = safety_.configure(model, cfg.safety, dt_); !e.empty()) return e;
  model_ = model;
  cfg_ = cfg;
  interp_period_ = 1.0 / cfg.interpolator_rate;
  vel_.configure(cfg.filters.velocity_window, n, dt_);
  lp_.configure(cfg.filters.force_cutoff, dt_);
  deriv_.configure(dt_);
  hold_.configure(*model, dt_, cfg.safety.hold);
  holding_ = false;
  port_.configure(cfg.drop);
  data_ = makeData(*model);
  state_ = CycleState{};
  state_.model = model_;
  state_.interp_tick = 1;
  state_.R = cfg_.world_to_task.linear().transpose();
  {
    // Half the sampled-damping bound of the longest velocity window (free_axis.hpp).
    int n_max = 1;
    for (int j = 0; j < n; ++j) n_max = std::max(n_max, vel_.window()[static_cast<std::size_t>(j)]);
    state_.mode_damping_limit = 0.5 * sampledDampingBound(n_max) / dt_;
  }
  for (VecJ* v :
       {&state_.q, &state_.qd, &state_.q_c, &state_.qd_c, &state_.qdd_c, &state_.tau_last})
    v->setZero(n);
  result_.tau.setZero(n);
  return {};
}

Clock::time_point ControlStack::sense(double t, const VecJ& q, Clock::time_point t0) noexcept {
  state_.t = t;
  state_.dt = dt_;
  state_.q = q;
  state_.qd = vel_.update(q);
  const auto t1 = Clock::now();
  setRoutine(routine_us_, Routine::kVelocity, t0, t1);

  fkj(*model_, data_, q);
  factorTaskJacobian(data_, state_.R, cfg_.axes);
  PaperSignals& z = state_.sig;
  state_.pose = cfg_.world_to_task.inverse() * data_.tool_pose;
  z.mez_p = poseVector(state_.pose, R0_);
  z.mez_xvel.head<3>() = state_.R * (data_.J.topRows<3>() * state_.qd);
  z.mez_xvel.tail<3>() = state_.R * (data_.J.bottomRows<3>() * state_.qd);
  const auto t2 = Clock::now();
  setRoutine(routine_us_, Routine::kFkjij, t1, t2);

  gravity(*model_, data_);
  const auto t3 = Clock::now();
  setRoutine(routine_us_, Routine::kGravcomp, t2, t3);

  if (port_.has()) {
    if (bias_count_ < cfg_.bias_sets) {
      // Start-up bias: average the first sets at rest in free space, then zero on their mean.
      if (port_.newest().seq != last_seq_) {
        bias_sum_ += port_.newest().counts;
        ++bias_count_;
        last_seq_ = port_.newest().seq;
        if (bias_count_ == cfg_.bias_sets) {
          StrainGaugeSet mean = port_.newest();
          mean.counts = bias_sum_ / cfg_.bias_sets;
          bias_ = zeroBias(mean, *model_, data_.sensor_pose);
        }
      }
      z.mez_forc.setZero();
    } else {
      z.mez_forc = sgtoft(port_.newest(), bias_, *model_, data_.sensor_pose, cfg_.world_to_task);
    }
  }
  z.filter_forc = lp_.update(z.mez_forc);
  z.fdot = deriv_.update(z.filter_forc);
  const auto t4 = Clock::now();
  setRoutine(routine_us_, Routine::kSgtoft, t3, t4);
  return t4;
}

void ControlStack::start(double t, const VecJ& q, const StrainGaugeSet* gauges) {
  vel_.reset(q);
  fkj(*model_, data_, q);
  factorTaskJacobian(data_, state_.R, cfg_.axes);
  gravity(*model_, data_);
  const int n = model_->nj;
  state_.q = q;
  state_.qd.setZero(n);
  state_.t = t;
  state_.dt = dt_;
  state_.pose = cfg_.world_to_task.inverse() * data_.tool_pose;
  R0_ = state_.pose.linear();
  state_.sig = PaperSignals{};
  state_.sig.mez_p = poseVector(state_.pose, R0_);
  state_.pose_c = state_.pose;
  state_.x_c = state_.sig.mez_p;
  state_.xd_c.setZero();
  state_.xdd_c.setZero();
  state_.q_c = q;
  state_.qd_c.setZero(n);
  state_.qdd_c.setZero(n);
  lp_.reset(Vec6::Zero());
  deriv_.reset(Vec6::Zero());
  hybrid_.reset();
  hybrid_.settle(HybridSwitch::kStartSettleTicks);
  state_.sig.shybrid = hybrid_.mode();
  tick_xvel_.setZero();  // the arm starts at rest
  interp_.reset(Vec6::Zero());
  deflection_.setZero();
  bias_sum_.setZero();
  bias_count_ = 0;
  last_seq_ = ~std::uint64_t{0};
  if (gauges != nullptr) {
    bias_ = zeroBias(*gauges, *model_, data_.sensor_pose);
    bias_count_ = cfg_.bias_sets;
  }
  state_.tau_last = data_.g;
  result_.tau = data_.g;
  safety_.reset(data_.g);
  holding_ = false;
  massMatrix(*model_, data_);
  hold_.setInertia(effectiveJointInertia(data_));
  next_interp_t_ = t;
  state_.interp_tick = 1;
  if (strategy_) strategy_->reset(state_, data_);
}

void ControlStack::followFilterPole() noexcept {
  const double a = strategy_ ? strategy_->forceFilterPole() : 0.0;
  lp_.setPole(a > 0 ? a : cfg_.filters.force_cutoff);
}

std::unique_ptr<Strategy> ControlStack::swapStrategy(std::unique_ptr<Strategy> s,
                                                     const StrategyInfo* info,
                                                     const ParamValues& p) noexcept {
  std::unique_ptr<Strategy> old = std::move(strategy_);
  strategy_ = std::move(s);
  info_ = info;
  params_ = p;
  if (strategy_) strategy_->reset(state_, data_);
  followFilterPole();
  return old;
}

bool ControlStack::setParams(const ParamValues& p) noexcept {
  if (info_ == nullptr || !paramsValid(*info_, p, model_->nj)) return false;
  params_ = p;
  if (strategy_) strategy_->setParams(p);
  followFilterPole();
  return true;
}

void ControlStack::clearStop() noexcept {
  if (!safety_.stopped()) return;
  safety_.clear();
  holding_ = false;
  tick_xvel_ = state_.sig.mez_xvel.head<3>();  // the 150 Hz process was frozen in the stop
  // From the held state: the present pose, and the reference offset at which the law, at rest,
  // carries the load the hold's torque carries (zero for a law whose integrator takes it on in
  // reset()).
  Vec6 dx = Vec6::Zero();
  VecJ dq = VecJ::Zero(model_->nj);
  if (strategy_) strategy_->restOffset(state_, data_, state_.tau_last - data_.g, dx, dq);
  if (!dx.allFinite()) dx.setZero();
  if (!dq.allFinite()) dq.setZero();
  state_.pose_c.translation() = state_.pose.translation() + dx.head<3>();
  state_.pose_c.linear() = expRotation(dx.tail<3>()) * state_.pose.linear();
  state_.x_c = poseVector(state_.pose_c, R0_);
  state_.xd_c.setZero();
  state_.q_c = state_.q + dq;
  state_.qd_c.setZero();
  if (strategy_) strategy_->reset(state_, data_);
}

void ControlStack::zeroSensor() noexcept {
  if (port_.has()) bias_ = zeroBias(port_.newest(), *model_, data_.sensor_pose);
}

void ControlStack::interpolatorProcess() noexcept {
  // The paper's second joystick process: interpolate the reader's samples, run the hybrid switch,
  // and interpret the deflections as velocity on free axes and force on constrained ones.
  deflection_ = interp_.step();
  PaperSignals& z = state_.sig;
  if (info_ != nullptr && info_->hybrid) {
    // The tool's inertial force on the sensor, m a, from the change of its measured velocity over
    // one tick (hybrid_switch.hpp: the entry discounts it). Rotations: none (the tool's 0.4 g m^2
    // about the sensor turns no reading near the switch's thresholds).
    Vec6 f_inertia = Vec6::Zero();
    f_inertia.head<3>() = model_->tool_mass / interp_period_ * (z.mez_xvel.head<3>() - tick_xvel_);
    if (!f_inertia.allFinite()) f_inertia.setZero();
    result_.to_force_mask = hybrid_.update(z.mez_forc, f_inertia);
  } else {
    // Impedance, position and joint-space laws do not use the hybrid selection: every axis is
    // position-commanded (and the switch starts afresh if a hybrid law comes back).
    hybrid_.reset();
  }
  tick_xvel_ = z.mez_xvel.head<3>();
  z.shybrid = hybrid_.mode();
  for (int i = 0; i < kAxes; ++i) {
    const bool lin = i < 3;
    if (z.shybrid.force(i)) {
      z.ref_forc[i] = deflection_[i] * (lin ? cfg_.teleop.max_force : cfg_.teleop.max_torque);
      state_.xd_c[i] = 0;
    } else {
      z.ref_forc[i] = 0;
      state_.xd_c[i] = deflection_[i] * (lin ? cfg_.teleop.max_speed : cfg_.teleop.max_turn);
    }
  }
}

const CycleResult& ControlStack::cycle(double t, const ResolverSample& joints) noexcept {
  const auto t_cycle = Clock::now();
  result_.to_force_mask = 0;
  const bool finite = joints.q.size() == state_.q.size() && joints.q.allFinite();
  // Eight clock readings a cycle time its routines (the Timing panel): each boundary is read
  // once, the end of one routine being the start of the next.
  const auto t_i = sense(t, finite ? joints.q : state_.q, t_cycle);
  // A stop freezes the 150 Hz process (its clock runs on), the commands and the strategy.
  const bool stopped = safety_.stopped();
  if (t + 1e-9 >= next_interp_t_) {
    ++state_.interp_tick;
    if (!stopped) interpolatorProcess();
    next_interp_t_ += interp_period_;
  }
  state_.contact_event = result_.to_force_mask != 0;
  if (!stopped) integrateCommands();
  const auto t_l = Clock::now();
  setRoutine(routine_us_, Routine::kInterpolator, t_i, t_l);

  VecJ& tau = result_.tau;
  tau = state_.tau_last;
  if (stopped) {
    // The hold, in place of the strategy (its time shows as the law's).
    if (!holding_) hold_.enter(safety_.reason(), state_, data_, safety_.sensorFresh());
    holding_ = true;
    hold_.update(state_, data_, safety_.sensorFresh(), tau);
  } else if (strategy_) {
    strategy_->update(state_, data_, tau);
  }
  const auto t_s = Clock::now();
  setRoutine(routine_us_, Routine::kLaw, t_l, t_s);
  const bool singular = data_.singular || !(data_.rcond >= kSingularStopRcond);
  const SafetyInput si{state_.q, state_.qd,        state_.sig.mez_forc, state_.sig.mez_xvel,
                       singular, port_.accepted(), joints.seq,          finite};
  result_.safety = safety_.apply(si, tau);
  const auto t_e = Clock::now();
  setRoutine(routine_us_, Routine::kSafety, t_s, t_e);
  setRoutine(routine_us_, Routine::kCycle, t_cycle, t_e);
  state_.tau_last = tau;
  return result_;
}

void ControlStack::integrateCommands() noexcept {
  const HybridMask mode = state_.sig.shybrid;

  // Integrate the commanded pose on free axes; force axes follow the measured pose so a return to
  // position control is bumpless.
  Vec3 p_c = state_.pose_c.translation();
  for (int i = 0; i < 3; ++i) {
    if (mode.force(i)) {
      p_c[i] = state_.pose.translation()[i];
    } else {
      p_c[i] += state_.xd_c[i] * dt_;
    }
  }
  Mat3 R_c = state_.pose_c.linear();
  if (mode.force(3) || mode.force(4) || mode.force(5)) {
    R_c = state_.pose.linear();
  } else {
    R_c = expRotation(state_.xd_c.tail<3>() * dt_) * R_c;
  }
  state_.pose_c.linear() = R_c;
  state_.pose_c.translation() = p_c;
  state_.x_c = poseVector(state_.pose_c, R0_);

  // Joint-space commands (eq. 23/24): while a joint-space law runs, resolve the commanded tool
  // velocity into joint rates, qd_c = J^-1 xd_c (the cycle's task-frame inverse; damped least
  // squares near a singularity), and integrate q_c; otherwise follow the measured joints so a
  // switch to a joint-space law starts bumpless. qdd_c stays zero (the stack commands no
  // acceleration).
  if (info_ != nullptr && info_->joint_space) {
    state_.qd_c = solveTaskTwist(data_, state_.xd_c);
    state_.q_c += state_.qd_c * dt_;
  } else {
    state_.q_c = state_.q;
    state_.qd_c = state_.qd;
  }
}

}  // namespace forcelab::control
