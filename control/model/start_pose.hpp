// The pose an arm starts in when its scenario gives none: the tool point a given height above the
// centre of the surface, the tool frame's z axis pointing into it, found by damped-least-squares
// inverse kinematics on the arm's own model (outside the control cycle: it allocates).
#pragma once

#include "control/model/arm_model.hpp"

namespace forcelab::control {

struct StartPoseGoal {
  /// World <- surface (task) frame: origin at the centre of the contact face, +z into it.
  Iso3 X_WS = Iso3::Identity();
  double half_u = 0.4, half_v = 0.4;  // m, half the contact face's extents along its x and y
  double height = 0.05;               // m, of the tool point above the face's centre
};

struct StartPose {
  VecJ q;
  bool found = false;  // the tool point is at the goal (within kStartPoseTolerance)
  /// rad between the tool's z axis and the surface's +z (0 when the arm can point into it; an
  /// arm of fewer than five joints may not).
  double tilt = 0;
  /// m, the tool point's distance from the goal (of the best pose tried when none was found).
  double miss = 0;
};

/// m: how close the tool point must come to the goal (far below the 1 mm a press can notice).
inline constexpr double kStartPoseTolerance = 1e-6;

/// Tries the zero pose and then fixed pseudo-random poses within the URDF's joint limits as
/// starting points, and takes the first solution that keeps every joint origin over the contact
/// face above it (an arm folded through the table is no start). Deterministic.
StartPose startPoseAbove(const ArmModel& m, const StartPoseGoal& goal);

}  // namespace forcelab::control
