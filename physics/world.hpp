// The plant: the arm, its actuators, its sensors and the surfaces, simulated in Bullet (float64).
// Nothing here is visible to a controller except through SensorReadings, as on a real arm.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "control/model/arm_description.hpp"
#include "control/model/types.hpp"

namespace forcelab::physics {

using control::Iso3;
using control::Vec3;
using control::Vec6;
using control::VecJ;

struct SurfaceSpec {
  enum class Kind { kTable, kWall } kind = Kind::kTable;
  double stiffness = 1e4;             // N/m
  double damping = 20;                // N s/m
  double friction = 0.3;              // Coulomb coefficient
  Vec3 position = Vec3(0.9, 0, 0.3);  // world: centre of the contact face
  Vec3 size = Vec3(0.8, 0.8, 0.05);   // extents along the face (u, v) and thickness
};

/// World <- task frame of a surface: origin at the centre of the contact face, +z into it.
Iso3 taskFrame(const SurfaceSpec& s);

/// Per joint (sized for the arm; an empty vector means "none" for friction, "no limit" for the
/// torque limit).
struct ActuatorSpec {
  double torque_scale = 1.0;  // delivered / commanded
  VecJ torque_limit;          // N m, the motors' peak torque (saturation)
  VecJ coulomb;               // N m
  VecJ viscous;               // N m s/rad
};

struct SensorSpec {
  double rate = 416;            // Hz, the sensor's own clock
  double phase = 0.37;          // fraction of a period at which the first set is sampled
  double force_noise = 0.1;     // N std dev (per force axis, sensor frame)
  double torque_noise = 0.005;  // N m std dev
  int resolver_bits = 16;
};

struct WorldConfig {
  control::ArmDescription arm;
  VecJ q0;  // rad, one per joint
  SurfaceSpec surface;
  ActuatorSpec actuator;
  SensorSpec sensor;
  double physics_rate = 3000;  // Hz
  std::uint64_t seed = 1;
};

/// Everything in `cfg` a World's steps depend on, as bytes: two configurations of the same key
/// build worlds that step alike (the arm by the parts the simulator reads: joints' origins, axes
/// and inertials, the sensor and tool frames, the tool's inertial and collision shape; names,
/// limits and visuals aside). The key of World::State.
std::string stateKey(const WorldConfig& cfg);

/// What the simulator knows that a controller never sees (for logs, tests and drawing).
struct GroundTruth {
  VecJ q, qd;
  Vec6 contact_wrench_task = Vec6::Zero();  // tool on surface, task frame, torque about tool point
  bool contact = false;
  Iso3 tool_pose = Iso3::Identity();                // world
  Vec3 contact_point = Vec3::Zero();                // world, valid while contact
  std::array<Iso3, control::kMaxJoints> link_pose;  // world <- link frames
  Iso3 sensor_pose = Iso3::Identity();
  VecJ applied_torque;  // N m delivered to the joints (after actuator model)
  /// Noise-free wrench of the newest gauge set before noise, bias and unit conversion: what the
  /// end effector exerts on the sensor (contact + weight - inertia), SI, sensor frame, torque
  /// about the sensor origin.
  Vec6 sensor_wrench = Vec6::Zero();
};

class World {
 public:
  /// Builds the Bullet world. Throws std::runtime_error with a clear message on a bad config.
  explicit World(const WorldConfig& cfg);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances by one physics step (1 / physics_rate) with these commanded joint torques. The
  /// actuator model (scale, friction, saturation) is applied here, every step.
  void step(const VecJ& commanded_torque);
  double time() const;
  double dt() const;

  /// Joint angles through the resolvers (quantized), the way the 320 joint controllers report them:
  /// the newest resolver sample's angles.
  VecJ readJoints() const;
  /// The newest resolver sample: the quantized angles and the sample's sequence number. The
  /// resolvers sample once per physics step (the number is the step count at sampling).
  control::ResolverSample readResolvers() const;
  /// The newest strain-gauge set sampled by the sensor's own 416 Hz clock (no `drop` here: that is
  /// the receiving side's job). Returns false while no set has been produced yet.
  bool latestGauges(control::StrainGaugeSet& out) const;
  const GroundTruth& truth() const;
  /// Plant faults (scenario events sensor_fault / resolver_fault): while on, the force sensor
  /// produces no strain-gauge set (its clock runs on; latestGauges() keeps returning the last set),
  /// and the resolvers take no sample (readResolvers() keeps returning the last one, number and
  /// angles frozen).
  void setSensorFault(bool on);
  void setResolverFault(bool on);
  const WorldConfig& config() const;
  /// The sensor's fixed zero bias (counts per gauge, drawn once from the seed): ground truth only.
  const control::GaugeVec& gaugeBias() const;

  /// The plant's whole dynamic state after some steps, to carry into another World of the same
  /// configuration: Bullet's joint positions and velocities (and through them every link's and the
  /// tool collider's pose), the tool's finite-difference velocities, the ground truth, the step
  /// count (the clock), the resolvers, the sensor's noise stream, its bias and its 416 Hz phase
  /// (the next set's index and the newest set). Immutable once saved; one State may seed any
  /// number of worlds, on any thread.
  struct State;
  /// The present state, or nullptr when Bullet holds something a new world cannot be given: a
  /// contact point that carries an impulse (the solver's warm start lives in the manifold) or a
  /// plant fault on. A contact point without impulse (the tool within Bullet's contact threshold
  /// of the surface, not pressing) is carried: the narrow phase finds it again at the next step
  /// from the restored poses, and its zero impulse is all the solver would have kept.
  std::shared_ptr<const State> saveState() const;
  /// Makes this world continue exactly as the world `s` was saved from: true when it did. This
  /// world must be new (no step yet: its Bullet objects are then as the saved world's were, the
  /// manifold and the broad phase aside, which hold nothing the next step depends on) and built
  /// from a configuration of the same stateKey(); otherwise returns false and changes nothing.
  bool restoreState(const State& s);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace forcelab::physics
