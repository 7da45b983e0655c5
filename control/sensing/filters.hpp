// Small signal-processing value types with their own state, all real-time safe.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "control/model/types.hpp"

namespace forcelab::control {

/// The sensing filters' configuration (a scenario's `filters` keys), with its defaults.
struct FilterSettings {
  std::array<int, kMaxJoints> velocity_window = {5, 5, 5, 3, 3, 3, 3};  // n of eq. 27, per joint
  double force_cutoff = 10;  // a of eq. 5/6, rad/s: Filter_Forc's pole (unless the law has one)
};

/// Joint velocity by n-cycle position differencing (paper eq. 27): v = (p(t) - p(t - nT)) / (nT),
/// with n chosen per joint. The signal lags the true velocity by about n T / 2. The history is a
/// ring of the longest window's length, sized by configure() (which may allocate); update()
/// allocates nothing.
class VelocityAverager {
 public:
  static constexpr int kMaxWindow = 2000;
  /// `n` per joint (the first `joints` are used: ControlStack::configure checks them against
  /// [1, kMaxWindow]; they are clamped into it all the same); `dt` the period.
  void configure(const std::array<int, kMaxJoints>& n, int joints, double dt) {
    nj_ = joints;
    int longest = 1;
    for (int j = 0; j < kMaxJoints; ++j) {
      n_[j] = n[j] < 1 ? 1 : (n[j] > kMaxWindow ? kMaxWindow : n[j]);
      if (j < joints) longest = n_[j] > longest ? n_[j] : longest;
    }
    len_ = longest + 1;
    hist_.assign(static_cast<std::size_t>(len_) * static_cast<std::size_t>(kMaxJoints), 0.0);
    dt_ = dt;
    count_ = 0;
    head_ = 0;
  }
  /// Starts from rest at q (no spurious velocity on the first cycles).
  void reset(const VecJ& q) {
    for (int k = 0; k < len_; ++k)
      for (int j = 0; j < nj_; ++j) at(k, j) = q[j];
    count_ = len_;
    head_ = 0;
  }
  VecJ update(const VecJ& q) {
    head_ = head_ + 1 == len_ ? 0 : head_ + 1;
    for (int j = 0; j < nj_; ++j) at(head_, j) = q[j];
    if (count_ < len_) ++count_;
    VecJ v(nj_);
    for (int j = 0; j < nj_; ++j) {
      const int n = n_[j] < count_ ? n_[j] : count_ - 1;
      if (n <= 0) {
        v[j] = 0;
        continue;
      }
      const int back = head_ >= n ? head_ - n : head_ + len_ - n;
      v[j] = (q[j] - at(back, j)) / (n * dt_);
    }
    return v;
  }
  const std::array<int, kMaxJoints>& window() const { return n_; }

 private:
  double& at(int k, int j) {
    return hist_[static_cast<std::size_t>(k) * kMaxJoints + static_cast<std::size_t>(j)];
  }
  std::vector<double> hist_;  // len_ rows of kMaxJoints angles
  std::array<int, kMaxJoints> n_ = FilterSettings{}.velocity_window;
  int nj_ = 0, len_ = 1;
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
