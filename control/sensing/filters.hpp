// Small signal-processing value types with their own state, all real-time safe.
#pragma once

#include <array>
#include <cmath>

#include "control/model/types.hpp"

namespace forcelab::control {

/// The sensing filters' configuration (a scenario's `filters` keys), with its defaults.
struct FilterSettings {
  std::array<int, kMaxJoints> velocity_window = {5, 5, 5, 3, 3, 3, 3};  // n of eq. 27, per joint
  double force_cutoff = 10;  // a of eq. 5/6, rad/s: Filter_Forc's pole (unless the law has one)
};

/// Joint velocity by n-cycle position differencing (paper eq. 27): v = (p(t) - p(t - nT)) / (nT),
/// with n chosen per joint. The signal lags the true velocity by about n T / 2.
class VelocityAverager {
 public:
  static constexpr int kMaxWindow = 100;
  /// `n` per joint (the first `joints` are used: ControlStack::configure checks them against
  /// [1, kMaxWindow]; they are clamped into it all the same); `dt` the period.
  void configure(const std::array<int, kMaxJoints>& n, int joints, double dt) {
    nj_ = joints;
    for (int j = 0; j < kMaxJoints; ++j)
      n_[j] = n[j] < 1 ? 1 : (n[j] > kMaxWindow ? kMaxWindow : n[j]);
    dt_ = dt;
    count_ = 0;
    head_ = 0;
  }
  /// Starts from rest at q (no spurious velocity on the first cycles).
  void reset(const VecJ& q) {
    for (auto& h : hist_) h = q;
    count_ = kMaxWindow + 1;
    head_ = 0;
  }
  VecJ update(const VecJ& q) {
    head_ = (head_ + 1) % (kMaxWindow + 1);
    hist_[head_] = q;
    if (count_ <= kMaxWindow) ++count_;
    VecJ v(nj_);
    for (int j = 0; j < nj_; ++j) {
      const int n = n_[j] < count_ ? n_[j] : count_ - 1;
      if (n <= 0) {
        v[j] = 0;
        continue;
      }
      const int back = (head_ + (kMaxWindow + 1) - n) % (kMaxWindow + 1);
      v[j] = (q[j] - hist_[back][j]) / (n * dt_);
    }
    return v;
  }
  const std::array<int, kMaxJoints>& window() const { return n_; }

 private:
  std::array<VecJ, kMaxWindow + 1> hist_{};
  std::array<int, kMaxJoints> n_ = FilterSettings{}.velocity_window;
  int nj_ = 0;
  double dt_ = 1.0 / 300;
  int count_ = 0, head_ = 0;
};

/// First-order low pass a / (s + a), discretised exactly for a held input (zero-order hold).
class LowPass {
 public:
  void configure(double a, double dt) {
    dt_ = dt;
    setPole(a);
  }
  /// A new pole; the state is kept (bumpless).
  void setPole(double a) {
    a_ = a;
    alpha_ = a > 0 ? 1.0 - std::exp(-a * dt_) : 1.0;
  }
  void reset(const Vec6& y) { y_ = y; }
  const Vec6& update(const Vec6& u) {
    y_ += alpha_ * (u - y_);
    return y_;
  }
  const Vec6& value() const { return y_; }
  double pole() const { return a_; }

 private:
  Vec6 y_ = Vec6::Zero();
  double a_ = 10, alpha_ = 1, dt_ = 1.0 / 300;
};

/// Backward-difference derivative.
class Derivative {
 public:
  void configure(double dt) { dt_ = dt; }
  void reset(const Vec6& u) {
    prev_ = u;
    d_.setZero();
  }
  const Vec6& update(const Vec6& u) {
    d_ = (u - prev_) / dt_;
    prev_ = u;
    return d_;
  }
  const Vec6& value() const { return d_; }

 private:
  Vec6 prev_ = Vec6::Zero(), d_ = Vec6::Zero();
  double dt_ = 1.0 / 300;
};

}  // namespace forcelab::control
