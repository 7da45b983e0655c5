// The free-axis law: first-order impedance, Cartesian PD (paper eq. 25),
//   tau = Jt^T (Kp e + Kv (xdot_c - xdot_m)) + g,
// which the hybrid framework runs on its position-controlled axes and cartesian_pd on every axis.
// Two rules keep it stable on a light wrist over the whole workspace (issue 12: turning the tool
// from the default pose diverged at 2.5 s; a linearised model of the sampled loop predicted the
// divergence to the cycle, see tests/control/test_free_axis.cpp):
//
// 1. Rotational gains act about the tool's own axes: rx and ry about the tool's x and y, rz about
//    its approach axis. Expressed in the task frame, a small rz gain for the light last joint
//    (its axis is the approach axis) lands on that joint only while the tool points along task z;
//    once the tool turns, the larger rx/ry gains reach it (joint 6: 0.9 g m^2, Kv 1 N m s/rad
//    gives Kv T / I = 3.7 at 300 Hz, beyond any sampled loop's reach). About the tool's axes the
//    last joint sees the rz gains whatever the orientation. For a tool pointing along task z (the
//    shipped start pose) and equal rx, ry gains (every default) the two are the same law.
//
// 2. The damping a sampled loop can inject into a mass m is bounded: b T / m < 2 with an exact
//    velocity, less with eq. 27's n-cycle average (1.5 for n = 3, 0.95 for n = 5). A task-space
//    damping sized for the arm's 10 kg at the tool (Kv 200 N s/m on z) reaches the wrist through
//    the tool's 0.2 m lever as soon as the tool tilts (8 N m s/rad on a 0.02 kg m^2 joint: b T / m
//    = 1.3). So per mode of the arm (the generalised eigenvectors of the joint-space damping Jt^T
//    Kv Jt against the mass matrix D(q)), the damping is limited to CycleState:: mode_damping_limit
//    (1/s, set by the control stack to half the bound for the longest eq. 27 window). Modes below
//    the limit, which is every mode of the heavy arm at any sane gain, keep exactly Kv; only the
//    modes the loop could not damp anyway lose the excess. This is not a gain change: beyond the
//    bound more damping only destabilises the sampled loop.
//
// The modal analysis in task space, and at the 150 Hz process's rate. The non-zero generalised
// eigenvalues of (Jt^T Gv Jt, D) are those of P = K^1/2 B^T Lambda^-1 B K^1/2 (6 x 6 whatever the
// joint count; Lambda^-1 = Jt D^-1 Jt^T, B = blockdiag(I, R) turns task into tool axes, K the free
// axes' damping gains), and the excess damping is the task wrench -B Q B^T de on the velocity
// error de = xdot_c - xdot_m, with Q = K^1/2 U diag((s_i - limit)+ / s_i) U^T K^1/2 from P = U
// diag(s) U^T: the same torques as the joint-space form (D's Cholesky factor, two triangular
// solves and an n x n eigenproblem, then a joint-rate solve for the error) with none of the
// joint-space work. Two rules keep its cost off the cycle:
// - Gershgorin's bound on P (its largest row sum of magnitudes) is cheap and exact as a test: no
//   mode can be above the limit when the bound is below it, and then there is no eigenproblem and
//   Q = 0. Pressing at the start pose (z force-controlled) the bound holds.
// - The analysis runs on the interpolator process's ticks (CycleState::interp_tick, 150 Hz at
//   every control rate: every second cycle at 300 Hz, every 133rd at 20 kHz), and the cycles in
//   between apply the held Q in the tool's present axes. The modes are functions of the pose, and
//   in one tick (6.7 ms) the pose barely moves: at the tool's 2 m/s speed limit 13 mm, at the
//   teleop's 0.5 rad/s turn rate 3.3 mrad, against modes that change over tenths of a radian
//   (tests/control/test_free_axis.cpp checks the held law against the exact one over a turn). A
//   change of the free axes (which the hybrid switch makes on a tick) or of Kv refreshes at once.
#pragma once

#include <cstdint>

#include "control/strategies/strategy.hpp"

namespace forcelab::control {

/// The largest b T / m for which a mass m under damping b, with the velocity taken as eq. 27's
/// average over n cycles of period T and the torque held over a cycle, does not oscillate (2 for
/// n <= 2; within 2.5% below the exact bound for n >= 3; tests/control/test_free_axis.cpp checks it
/// against the recurrence for n = 1..30).
double sampledDampingBound(int n);

/// The free axes' gain matrix in the task frame: diag(k_x, k_y, k_z) on translations, R diag(k_rx,
/// k_ry, k_rz) R^T on rotations (R = task <- tool), rows and columns of the axes outside `free`
/// (bit i: task axis i) zeroed.
Mat6 freeAxisGain(const Vec6& k, const Mat3& R_task_tool, std::uint8_t free);

/// The damping limit's state, kept by the law between cycles: the reduction Q (tool axes) from
/// the newest modal analysis and what it was computed for.
struct FreeAxisLimit {
  Mat6 Q = Mat6::Zero();
  bool active = false;  // some mode is above the limit (Q != 0)
  std::uint64_t tick = 0;
  bool valid = false;  // false: analyse on the next call (a reset)
  std::uint8_t free = 0;
  Vec6 kv = Vec6::Zero();
  double limit = 0;
  /// Analyses afresh on the next call (a law's reset).
  void invalidate() noexcept { valid = false; }
};

/// The free-axis law on the axes in `free`: its task wrench (zero on the other axes; add
/// Jt^T f + g), and in `f_limit` the task wrench that takes away the damping beyond
/// s.mode_damping_limit (zero while no mode exceeds it, or when the limit is 0). Refreshes `lim`
/// when due (above), using d.M (massMatrix(), once per pose) and the cycle's task Jacobian.
/// Real-time safe.
Vec6 freeAxisLaw(const Vec6& Kp, const Vec6& Kv, const CycleState& s, ArmData& d, std::uint8_t free,
                 FreeAxisLimit& lim, Vec6& f_limit) noexcept;

}  // namespace forcelab::control
