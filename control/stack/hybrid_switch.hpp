// Hybrid position/force selection with hysteresis (paper section 6.4), run by the 150 Hz
// interpolator process on the measured force (MezForc): an axis allowed to be force controlled
// switches to force when the measured force exceeds `to_force`, and back to position when it has
// stayed below `from_force` for `release_ticks` consecutive ticks, unless switching is
// unidirectional.
//
// Why the release waits and the entry does not. The paper guards the entry with the threshold's
// height: 2 N against a free-space noise of about 0.1 N, which no sample of noise reaches, and the
// entry must not wait (the impact is under way: the force rises at k v, 1000 N/s at 0.1 m/s into
// 1e4 N/m). The release is guarded only by the hysteresis band below the pressed force: pressing
// lightly (1.6 N) under 0.15 N noise, one sample in about 3000 falls below 1 N, so a single-sample
// decision releases a steady press every few seconds (issue 12: three times in 12 s). Three
// consecutive ticks below it (13 ms longer than the paper's rule on a real release) are a
// (3e-4)^3 event; a noise sample cannot flip the decision. release_ticks = 1 is the paper's rule.
// The filtered force (Filter_Forc) was not used: its pole follows the running law (pd_filtered's
// live `a`) and its lag would delay the entry by about 1/a (100 ms at a = 10 rad/s).
//
// What the entry looks at: the measured force less the part of it the tool's own acceleration
// into the surface explains. The sensor carries the tool (its mass m beyond the sensing elements,
// which the weight compensation of eq. 28-33 already uses), so with no contact at all it reads
// m a when the tool accelerates by a: an arm released with a 35 % actuator error (torque_scale
// 0.65) sags at 4.2 m/s^2, and the 0.57 kg tool read 2.3-2.6 N for 30 ms, above the 2 N entry, so
// z turned to force control in free air at 0.007 s and the force law drove the arm down for
// 0.1 s (issue 18). A real controller cannot see contact, but it knows m and measures a (the
// change of eq. 27's tool velocity over one 150 Hz tick, which the stack passes as m a). The
// correction only ever lowers the value the entry compares (min(f, f - m a)): a contact
// decelerates the tool (a < 0 into the surface), so an impact enters as fast as before, and the
// velocity's noise (16-bit resolvers through eq. 27 and a 6.7 ms difference; m a on z measured
// on the DD Arm II under integral control: std 0.22 N at rest, 0.33 N moving at 0.05 m/s, peaks
// 0.9 N) can at worst delay an entry whose reading is within 0.9 N of to_force by a tick or so,
// never make one. The
// release is left on the raw force: a tool pulled away accelerates out of the surface, which the
// correction must not mistake for contact. Persistence was not used: the inertial reading lasts
// as long as the acceleration (30 ms here), a real impact must not wait (above).
//
// The start-up settle: the first kStartSettleTicks ticks after the arm's start make no entry. At
// the start the sensor reads the release's m a at once, but the resolvers cannot show it yet: a
// tool released at 4.2 m/s^2 has moved 23 um after one cycle and 93 um after two (3.3, 6.7 ms),
// under the 16-bit resolvers' step at the tool (9.6e-5 rad through about 1 m: 0.1 mm), so
// eq. 27's velocity reads 0 and then 0.005 m/s (0.3 N of m a) while the sensor reads 2.3-2.4 N.
// From the third tick (13.3 ms) the velocity's change over a tick shows the acceleration (1.3 N
// of the 2.2 N reading, then 2.1 of 2.6). The settle costs an arm started in contact 13 ms of
// position control before its entry; a running arm never waits.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "control/model/paper_signals.hpp"

namespace forcelab::control {

/// The switch's configuration (a scenario's `hybrid` keys), with its defaults.
struct HybridSettings {
  std::array<bool, kAxes> force_axes = {false, false, true, false, false, false};
  double to_force = 2.0, from_force = 1.0;  // N
  bool bidirectional = true;
  int release_ticks = 3;  // ticks below from_force before a release (1: the paper's rule)
};

class HybridSwitch {
 public:
  /// Validates (to_force > from_force >= 0, both finite; release_ticks >= 1) and takes `s`.
  /// Returns the problem ("" when valid); an invalid configuration changes nothing.
  std::string configure(const HybridSettings& s) {
    if (!(std::isfinite(s.to_force) && s.from_force >= 0 && s.to_force > s.from_force))
      return "hybrid thresholds: found to_force " + std::to_string(s.to_force) + " N, from_force " +
             std::to_string(s.from_force) + " N; allowed to_force > from_force >= 0";
    if (s.release_ticks < 1)
      return "hybrid release_ticks: found " + std::to_string(s.release_ticks) +
             "; allowed 1 or more";
    allowed_ = s.force_axes;
    to_ = s.to_force;
    from_ = s.from_force;
    bidir_ = s.bidirectional;
    release_ticks_ = s.release_ticks;
    below_.fill(0);
    return {};
  }
  void setBidirectional(bool b) { bidir_ = b; }
  void setThresholds(double to_force, double from_force) {
    to_ = to_force;
    from_ = from_force;
  }
  bool bidirectional() const { return bidir_; }
  /// The start-up settle (above): the next `ticks` updates make no entry.
  void settle(int ticks) { settle_ = ticks; }
  static constexpr int kStartSettleTicks = 2;
  void reset() {
    mode_ = HybridMask{};
    below_.fill(0);
    settle_ = 0;
  }
  /// One 150 Hz tick on the measured force `f_m` and the tool's inertial force `f_inertia` (its
  /// mass times its measured acceleration, task frame; zero where unknown): an entry compares
  /// min(f_m, f_m - f_inertia) with to_force (above). Returns a bit mask of the axes that changed
  /// to force mode in this update.
  unsigned update(const Vec6& f_m, const Vec6& f_inertia = Vec6::Zero()) {
    unsigned to_force = 0;
    const bool may_enter = settle_ <= 0;
    if (settle_ > 0) --settle_;
    for (int i = 0; i < kAxes; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!allowed_[k]) {
        mode_.set(i, AxisMode::kPosition);
        below_[k] = 0;
        continue;
      }
      if (!mode_.force(i)) {
        if (may_enter && std::min(f_m[i], f_m[i] - f_inertia[i]) > to_) {
          mode_.set(i, AxisMode::kForce);
          to_force |= 1u << i;
        }
        below_[k] = 0;
      } else if (bidir_ && f_m[i] < from_) {
        if (++below_[k] >= release_ticks_) {
          mode_.set(i, AxisMode::kPosition);
          below_[k] = 0;
        }
      } else {
        below_[k] = 0;
      }
    }
    return to_force;
  }
  HybridMask mode() const { return mode_; }
  const std::array<bool, kAxes>& allowed() const { return allowed_; }
  double toForce() const { return to_; }
  double fromForce() const { return from_; }
  int releaseTicks() const { return release_ticks_; }

 private:
  std::array<bool, kAxes> allowed_ = HybridSettings{}.force_axes;
  HybridMask mode_;
  double to_ = HybridSettings{}.to_force, from_ = HybridSettings{}.from_force;
  bool bidir_ = HybridSettings{}.bidirectional;
  int release_ticks_ = HybridSettings{}.release_ticks;
  int settle_ = 0;                  // ticks left in the start-up settle
  std::array<int, kAxes> below_{};  // consecutive ticks below from_force, per axis
};

}  // namespace forcelab::control
