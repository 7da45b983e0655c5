// An Orocos KDL tree (Debian's liborocos-kdl-dev) built from urdfdom's parse of a URDF, without ROS
// and without forcelab's loader: the independent implementation the model is cross-checked
// against (tests/app/test_kdl_crosscheck.cpp) and benchmarked against (tests/bench/
// bench_peers.cpp). KDL keeps every link as its own segment (fixed joints, side branches).
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <kdl/tree.hpp>
#include <map>
#include <string>

namespace forcelab::testing {

inline KDL::Vector kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }
inline KDL::Frame kdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      kdl(p.position));
}

/// A link's <inertial> as KDL wants it: about the link frame's origin, in the link frame. The
/// inertia about the centre of mass is given in the inertial frame: made a RigidBodyInertia there
/// and moved by KDL's own Frame * RigidBodyInertia.
inline KDL::RigidBodyInertia inertiaOf(const urdf::Link& l) {
  if (!l.inertial) return KDL::RigidBodyInertia::Zero();
  const auto& i = *l.inertial;
  const KDL::RotationalInertia Ic(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz);
  return kdl(i.origin) * KDL::RigidBodyInertia(i.mass, KDL::Vector::Zero(), Ic);
}

/// Adds `l`'s children (and theirs) to `tree`; false when KDL refuses a segment.
inline bool addChildren(const urdf::Link& l, KDL::Tree& tree) {
  for (const auto& c : l.child_links) {
    const auto& j = *c->parent_joint;
    const KDL::Frame F = kdl(j.parent_to_joint_origin_transform);
    KDL::Joint kj(j.name, KDL::Joint::Fixed);
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
      kj = KDL::Joint(j.name, F.p, F.M * kdl(j.axis), KDL::Joint::RotAxis);
    else if (j.type == urdf::Joint::PRISMATIC)
      kj = KDL::Joint(j.name, F.p, F.M * kdl(j.axis), KDL::Joint::TransAxis);
    if (!tree.addSegment(KDL::Segment(c->name, kj, F, inertiaOf(*c)), l.name)) return false;
    if (!addChildren(*c, tree)) return false;
  }
  return true;
}

struct Kdl {
  KDL::Tree tree;
  std::map<std::string, int> qnr;  // segment (child link) name -> KDL joint index
  bool ok = false;
};

/// The tree of a URDF's text (ok false when urdfdom or KDL refuses it).
inline Kdl kdlTree(const std::string& xml) {
  Kdl k;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) return k;
  k.tree = KDL::Tree(model->getRoot()->name);
  if (!addChildren(*model->getRoot(), k.tree)) return k;
  for (const auto& [name, el] : k.tree.getSegments())
    if (GetTreeElementSegment(el).getJoint().getType() != KDL::Joint::Fixed)
      k.qnr[name] = static_cast<int>(GetTreeElementQNr(el));
  k.ok = true;
  return k;
}

}  // namespace forcelab::testing
