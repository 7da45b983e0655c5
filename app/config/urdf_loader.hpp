// URDF -> control::ArmDescription (urdfdom). Reads the file once, at start-up, never in a cycle.
//
// What the loader accepts (anything else is an error with one line naming the file and the link,
// joint or element), and what it chooses for a URDF taken as it comes (each choice is one line
// in ArmDescription::notices, which the program prints once):
//   root link -> 1 to 7 revolute/continuous joints -> (fixed joints) -> sensor frame
//   -> (fixed joints) -> tool frame.
// - Tool frame: the link named by the request; unnamed, `tool_tip` if the URDF has one, else the
//   end of the chain: from the root (or from a named sensor frame) down the branch with the most
//   revolute joints, then on through fixed joints while a link has exactly one fixed child
//   (notice). Two branches with as many revolute joints are an error that asks for a name.
// - Sensor frame: the link named by the request; unnamed, `ft_sensor` if the URDF has one, else
//   the last link (the child of the last revolute joint on the path to the tool; notice). Sensor
//   and tool frame may be the same link, named or chosen (a flange-mounted sensor with the tool
//   point at the flange: an end effector of no mass but the contact tip).
// - The path followed is the one from the root to the tool frame. Fixed joints on it: the fixed
//   child link is merged into the preceding moving link (mass, centre of mass and inertia composed
//   with rotation and the parallel-axis theorem: control::merged; visuals kept with their
//   transforms); the next joint's origin is expressed in that link's frame. Fixed links between
//   the root and joint 1 belong to the base (their visuals drawn, their mass on the fixed base).
// - Side branches (links hanging off the path: a camera bracket, a tool changer, a gripper's
//   fingers) are lumped into the path link that carries them: into that moving link, into the
//   last link when they hang between it and the sensor, into the end effector beyond the sensor.
//   A moving joint in a side branch (a finger joint) is held fixed at its URDF zero and lumped the
//   same way (notice naming the joints): forcelab simulates and controls the serial chain only.
// - The sensor frame is a link after the last moving joint on the path. Links from the last link up
//   to and including the sensor link are merged into the last link (the sensor's arm-side body, as
//   the paper's sgtoft assumes).
// - Links after the sensor frame up to and including the tool frame are the end effector: their
//   inertials merged into desc.tool, their visuals into desc.tool_visuals, and their first
//   collision sphere into desc.tool_collision, all expressed in the sensor frame. No sphere there:
//   a contact tip of radius `tip_radius` is added with its far point along the tool frame's z axis
//   at the tool point, an aluminium ball of its size (11 g for 1 cm) in the model and the
//   simulator alike (notice).
// - Mesh visuals are not drawn (forcelab draws boxes, cylinders and spheres): a link with one is
//   drawn as a capsule between the joint origins; one notice says how many meshes were not found
//   (package:// names cannot be resolved without ROS) and how many were found but not drawn.
//   Collision uses the primitives and the contact tip only.
// - Moving joints need an inertial with mass > 0 on their child link, a <limit> with effort > 0,
//   lower < upper (revolute), and a non-zero axis. Continuous joints get lower/upper = -/+inf.
// - No prismatic, floating or planar joint on the path; every number finite.
// - The whole file is a tree: no joint whose parent is its own child, no link with two parent
//   joints, no loop (urdfdom accepts all three).
// - The file is read as every configuration file is (app/config/validate.hpp: regular files only,
//   at most kMaxUrdfBytes), UTF-8, one <robot> element, nested at most kMaxUrdfNesting elements
//   deep and of at most kMaxUrdfLinks links (both checked before urdfdom, which recurses on each).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "control/model/arm_description.hpp"

namespace forcelab::app {

/// Default radius of the contact tip added to an end effector without one (m).
inline constexpr double kDefaultTipRadius = 0.01;

/// What to load from a URDF: the frames (empty: chosen as the header says) and the contact tip.
struct ArmRequest {
  std::string sensor_frame;               // empty: `ft_sensor` if present, else the last link
  std::string tool_frame;                 // empty: `tool_tip` if present, else the end of the chain
  double tip_radius = kDefaultTipRadius;  // m, of the contact tip added when there is none
};

/// Loads `path`. On failure returns std::nullopt and writes one line to `error`:
/// "FILE: WHERE: found WHAT; allowed WHAT" (WHERE left out for problems of the whole file). Never
/// throws, never crashes; urdfdom's own console output is captured (its first error is quoted in
/// ours) rather than printed.
std::optional<control::ArmDescription> loadArm(const std::string& path, const ArmRequest& req,
                                               std::string& error);
/// The same with both frames named (as a scenario naming them does).
std::optional<control::ArmDescription> loadArm(const std::string& path,
                                               const std::string& sensor_frame,
                                               const std::string& tool_frame, std::string& error);

/// The same from URDF text already in memory; `source` names it in messages (and its folder is
/// where mesh files are looked up).
std::optional<control::ArmDescription> loadArmText(const std::string& xml,
                                                   const std::string& source, const ArmRequest& req,
                                                   std::string& error);
std::optional<control::ArmDescription> loadArmText(const std::string& xml,
                                                   const std::string& source,
                                                   const std::string& sensor_frame,
                                                   const std::string& tool_frame,
                                                   std::string& error);

/// loadArm through a process-wide cache of parsed descriptions (keyed by path, request, size and
/// modification time): a sweep or a reload parses each URDF once. Thread-safe.
std::shared_ptr<const control::ArmDescription> loadArmCached(const std::string& path,
                                                             const ArmRequest& req,
                                                             std::string& error);

/// Largest URDF file accepted (bytes), and its deepest nesting of XML elements (checked before
/// urdfdom's XML parser, which recurses once per level).
inline constexpr std::size_t kMaxUrdfBytes = 16u << 20;
inline constexpr int kMaxUrdfNesting = 32;
/// The most <link> elements a URDF may have (counted before urdfdom parses it).
inline constexpr int kMaxUrdfLinks = 1024;

}  // namespace forcelab::app
