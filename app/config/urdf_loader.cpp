#include "app/config/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <vector>

#include "app/config/validate.hpp"

namespace forcelab::app {
namespace {

using control::Inertial;
using control::Iso3;
using control::Mat3;
using control::Shape;
using control::Vec3;

/// Collects urdfdom's console output instead of printing it; we quote its first error.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && first.empty()) first = text;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first, first_error;  // the first is the most specific (urdfdom unwinds after it)
};

std::mutex& parseMutex() {
  static std::mutex m;
  return m;
}

bool finite(double v) { return std::isfinite(v); }
bool finite(const urdf::Vector3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }
bool finite(const urdf::Pose& p) {
  return finite(p.position) && finite(p.rotation.x) && finite(p.rotation.y) &&
         finite(p.rotation.z) && finite(p.rotation.w);
}

Iso3 toIso(const urdf::Pose& p) {
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (q.norm() > 0) T.linear() = q.normalized().toRotationMatrix();
  return T;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

bool isMoving(int type) { return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS; }

/// Several rigid bodies expressed in one target frame, merged as they come (control::merged:
/// the one inertia-merging routine, shared with the model).
struct Composite {
  Inertial total;
  bool any = false;
  void add(double m, const Vec3& c, const Mat3& I) {
    Inertial part;
    part.mass = m;
    part.com = c;
    part.inertia = I;
    total = any ? control::merged(total, part) : part;
    any = true;
  }
  void clear() {
    total = Inertial{};
    any = false;
  }
  [[nodiscard]] Inertial combined() const { return any && total.mass > 0 ? total : Inertial{}; }
};

constexpr double kAluminiumDensity = 2700;  // kg/m^3, of the contact tip forcelab adds

/// A link's position on the path and the body its mass goes to.
struct Sink {
  Composite* body = nullptr;  // nullptr: the fixed base (mass has no effect)
  std::vector<Shape>* visuals = nullptr;
  bool* capsule = nullptr;  // set when a visual cannot be drawn
};

class Loader {
 public:
  Loader(std::string source, std::string& error) : src_(std::move(source)), error_(error) {
    namespace fs = std::filesystem;
    dir_ = fs::path(src_).parent_path().string();
  }

  bool fail(const std::string& where, const std::string& what) {
    error_ = src_ + ": " + where + ": " + what;
    return false;
  }

  /// Checks a link's <inertial> and adds it to `into`, moved by `T` (target <- link).
  bool addInertial(const urdf::Link& link, const Iso3& T, Composite& into) {
    if (!link.inertial) return true;
    const auto& in = *link.inertial;
    const std::string where = "link '" + link.name + "' <inertial>";
    if (!finite(in.mass) || !finite(in.origin) || !finite(in.ixx) || !finite(in.ixy) ||
        !finite(in.ixz) || !finite(in.iyy) || !finite(in.iyz) || !finite(in.izz))
      return fail(where, "found a non-finite number; allowed finite numbers");
    if (in.mass < 0) return fail(where, "found mass " + fmt(in.mass) + "; allowed mass >= 0 kg");
    Mat3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::SelfAdjointEigenSolver<Mat3> es(I, Eigen::EigenvaluesOnly);
    const double tol = 1e-12 * std::max(1.0, I.trace());
    if (es.eigenvalues().minCoeff() < -tol)
      return fail(where, "found an inertia with principal moment " +
                             fmt(es.eigenvalues().minCoeff()) +
                             "; allowed a positive semi-definite inertia (kg m^2)");
    const Iso3 Ti = T * toIso(in.origin);
    const Mat3 R = Ti.linear();
    into.add(in.mass, Ti.translation(), R * I * R.transpose());
    return true;
  }

  /// Converts a link's visuals, moved by `T` (target <- link), into `out`. A mesh is counted (found
  /// or not) and marks the link for a capsule.
  bool addVisuals(const urdf::Link& link, const Iso3& T, std::vector<Shape>& out, bool* capsule) {
    for (const auto& v : link.visual_array) {
      if (!v || !v->geometry) continue;
      const std::string where = "link '" + link.name + "' <visual>";
      if (!finite(v->origin))
        return fail(where, "found a non-finite origin; allowed finite numbers");
      if (v->geometry->type == urdf::Geometry::MESH) {
        noteMesh(static_cast<const urdf::Mesh&>(*v->geometry).filename);
        if (capsule != nullptr) *capsule = true;
        continue;
      }
      Shape s;
      if (!toShape(*v->geometry, where, s)) return false;
      if (s.kind == Shape::Kind::kNone) continue;
      s.origin = T * toIso(v->origin);
      if (v->material) {
        const auto& c = v->material->color;
        if (!finite(c.r) || !finite(c.g) || !finite(c.b) || !finite(c.a))
          return fail(where, "found a non-finite colour; allowed rgba in [0, 1]");
        s.rgba = {c.r, c.g, c.b, c.a};
      }
      out.push_back(s);
    }
    return true;
  }

  /// A link of the path or a branch: its inertial and visuals into `sink`, moved by `T`.
  bool addLink(const urdf::Link& link, const Iso3& T, const Sink& sink) {
    if (sink.body != nullptr && !addInertial(link, T, *sink.body)) return false;
    return addVisuals(link, T, *sink.visuals, sink.capsule);
  }

  /// Every link hanging off path link `link` (children other than `next`), and every link below
  /// those, lumped into `sink` at its URDF zero (T: target <- `link`). Moving joints met are held
  /// and named. Depth first with a stack of its own (a side branch of 30,000 fixed links recursed
  /// as deep and overflowed the stack), in the order the recursion visited them.
  bool addBranches(const urdf::Link& link, const urdf::Link* next, const Iso3& T,
                   const Sink& sink) {
    struct Visit {
      const urdf::Link* link;
      Iso3 T;
      std::size_t child = 0;  // the next child of `link` to visit
    };
    std::vector<Visit> stack{{&link, T, 0}};
    while (!stack.empty()) {
      Visit& v = stack.back();
      if (v.child >= v.link->child_links.size()) {
        stack.pop_back();
        continue;
      }
      const auto& child = v.link->child_links[v.child++];
      if (!child || (stack.size() == 1 && child.get() == next)) continue;
      const auto& j = child->parent_joint;
      if (!j) continue;
      if (!finite(j->parent_to_joint_origin_transform))
        return fail("joint '" + j->name + "' <origin>",
                    "found a non-finite number; allowed finite numbers");
      if (j->type != urdf::Joint::FIXED) held_.push_back(j->name);
      const Iso3 Tc = v.T * toIso(j->parent_to_joint_origin_transform);
      if (!addLink(*child, Tc, sink)) return false;
      stack.push_back(Visit{child.get(), Tc, 0});  // `v` is not used after this
    }
    return true;
  }

  bool toShape(const urdf::Geometry& g, const std::string& where, Shape& s) {
    auto positive = [&](double v, const char* what) {
      if (finite(v) && v > 0) return true;
      return fail(where, std::string("found ") + what + " " + fmt(v) + "; allowed a number > 0 m");
    };
    switch (g.type) {
      case urdf::Geometry::SPHERE: {
        const auto& sp = static_cast<const urdf::Sphere&>(g);
        if (!positive(sp.radius, "sphere radius")) return false;
        s.kind = Shape::Kind::kSphere;
        s.size = Vec3(sp.radius, 0, 0);
        return true;
      }
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        if (!positive(b.dim.x, "box size x") || !positive(b.dim.y, "box size y") ||
            !positive(b.dim.z, "box size z"))
          return false;
        s.kind = Shape::Kind::kBox;
        s.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
        return true;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        if (!positive(c.radius, "cylinder radius") || !positive(c.length, "cylinder length"))
          return false;
        s.kind = Shape::Kind::kCylinder;
        s.size = Vec3(c.radius, c.length, 0);
        return true;
      }
      default:
        s.kind = Shape::Kind::kNone;
        return true;
    }
  }

  /// urdfdom links each joint's child to its parent without asking whether the result is a tree:
  /// it accepts a joint whose parent link is its own child, a link that is the child of two
  /// joints (the last one wins) and loops of joints, anywhere in the file. Refused here, whether
  /// or not the loop touches the chain to the tool.
  bool checkTree(const urdf::ModelInterface& model) {
    std::map<std::string, std::string> parent_joint;  // child link -> its joint
    for (const auto& [name, j] : model.joints_) {
      if (!j) continue;
      if (j->parent_link_name == j->child_link_name)
        return fail("joint '" + name + "'", "found link '" + j->child_link_name +
                                                "' as both its parent and its child; allowed a "
                                                "joint between two different links");
      const auto [it, fresh] = parent_joint.emplace(j->child_link_name, name);
      if (!fresh)
        return fail("link '" + j->child_link_name + "'",
                    "found it the child of two joints ('" + it->second + "' and '" + name +
                        "'); allowed one parent joint per link (a tree)");
    }
    // Each link's chain of parents must end at a link without a parent joint. Walks are memoised
    // (0 unseen, 1 on the walk in progress, 2 known to end at a root): linear in the links.
    std::map<std::string, int> state;
    for (const auto& start : parent_joint) {
      std::vector<std::string> walk;
      std::string l = start.first;
      for (;;) {
        int& st = state[l];
        if (st == 2) break;
        if (st == 1) {
          const std::string& jn = parent_joint.at(l);
          return fail("joint '" + jn + "'", "found it closes a loop: link '" + l +
                                                "' is among its own ancestors; allowed a tree of "
                                                "links and joints with one root");
        }
        st = 1;
        walk.push_back(l);
        const auto it = parent_joint.find(l);
        if (it == parent_joint.end()) break;
        const auto jt = model.joints_.find(it->second);
        l = jt->second->parent_link_name;
      }
      for (const auto& w : walk) state[w] = 2;
    }
    return true;
  }

  /// Revolute/continuous joints on the longest path below `link` (other moving joints end a path).
  static int revoluteDepth(const urdf::Link& link, std::size_t guard = 0) {
    int best = 0;
    if (guard > 4096) return 0;
    for (const auto& c : link.child_links) {
      if (!c || !c->parent_joint) continue;
      const int t = c->parent_joint->type;
      if (t == urdf::Joint::FIXED) {
        best = std::max(best, revoluteDepth(*c, guard + 1));
      } else if (isMoving(t)) {
        best = std::max(best, 1 + revoluteDepth(*c, guard + 1));
      }
    }
    return best;
  }

  /// The end of the chain from `from` (see the header). Null and an error when ambiguous.
  urdf::LinkConstSharedPtr chainEnd(urdf::LinkConstSharedPtr from) {
    urdf::LinkConstSharedPtr l = from;
    for (std::size_t guard = 0; l && guard < 4096; ++guard) {
      int best = 0;
      std::vector<urdf::LinkConstSharedPtr> top;
      for (const auto& c : l->child_links) {
        if (!c || !c->parent_joint) continue;
        const int t = c->parent_joint->type;
        int depth = 0;
        if (t == urdf::Joint::FIXED)
          depth = revoluteDepth(*c);
        else if (isMoving(t))
          depth = 1 + revoluteDepth(*c);
        else
          continue;
        if (depth > best) {
          best = depth;
          top.clear();
        }
        if (depth == best && depth > 0) top.push_back(c);
      }
      if (best > 0) {
        if (top.size() > 1) {
          fail("link '" + l->name + "'",
               "found " + std::to_string(top.size()) + " branches of " + std::to_string(best) +
                   " revolute joints ('" + top[0]->name + "', '" + top[1]->name +
                   "'); allowed one chain, or arm.tool_frame naming the tool link");
          return nullptr;
        }
        l = top[0];
        continue;
      }
      // Past the last revolute joint: on through a single fixed child.
      urdf::LinkConstSharedPtr only;
      int fixed_children = 0;
      for (const auto& c : l->child_links)
        if (c && c->parent_joint && c->parent_joint->type == urdf::Joint::FIXED) {
          only = c;
          ++fixed_children;
        }
      if (fixed_children != 1) return l;
      l = only;
    }
    return l;
  }

  std::optional<control::ArmDescription> run(const urdf::ModelInterface& model,
                                             const ArmRequest& req) {
    Chain c;
    if (!checkTree(model) || !findFrames(model, req, c) || !findPath(model, c) || !placeSensor(c) ||
        !checkJoints(c))
      return std::nullopt;
    control::ArmDescription d;
    d.joints.resize(static_cast<std::size_t>(c.moving));
    d.name = model.getName();
    d.source = src_;
    d.base_link = c.root->name;
    d.sensor_frame = c.sensor_frame;
    d.tool_frame = c.tool_frame;
    if (!readArm(c, d) || !checkInertias(d) || !readTool(c, req, d)) return std::nullopt;
    finalNotices();
    d.notices = notices_;
    return d;
  }

 private:
  /// What run() finds of the chain, phase by phase.
  struct Chain {
    urdf::LinkConstSharedPtr root, sensor, tool;
    std::string sensor_frame, tool_frame;
    std::vector<urdf::LinkConstSharedPtr> path;  // root -> tool
    std::size_t sensor_idx = 0, tool_idx = 0;
    int moving = 0;  // revolute/continuous joints before the sensor
    const urdf::Link* next(std::size_t i) const {
      return i + 1 < path.size() ? path[i + 1].get() : nullptr;
    }
  };

  /// The root, and the sensor and tool frames when named (or `ft_sensor`, `tool_tip`); an
  /// unnamed tool frame is the end of the chain.
  bool findFrames(const urdf::ModelInterface& model, const ArmRequest& req, Chain& c) {
    c.root = model.getRoot();
    if (!c.root) return fail("<robot>", "found no root link; allowed a tree of links and joints");
    // The sensor frame when it is known before the path: named, or `ft_sensor`.
    c.sensor_frame = req.sensor_frame;
    if (req.sensor_frame.empty() && model.getLink("ft_sensor")) c.sensor_frame = "ft_sensor";
    if (!c.sensor_frame.empty()) {
      c.sensor = model.getLink(c.sensor_frame);
      if (!c.sensor)
        return fail("sensor frame",
                    "found no link named '" + c.sensor_frame +
                        "'; allowed the name of a link after the last revolute joint");
    }
    // The tool frame: named, `tool_tip`, or the end of the chain.
    c.tool_frame = req.tool_frame;
    if (req.tool_frame.empty() && model.getLink("tool_tip")) c.tool_frame = "tool_tip";
    if (!c.tool_frame.empty()) {
      c.tool = model.getLink(c.tool_frame);
      if (!c.tool)
        return fail("tool frame", "found no link named '" + c.tool_frame +
                                      "'; allowed the name of a link after the sensor frame");
      return true;
    }
    c.tool = chainEnd(c.sensor ? c.sensor : c.root);
    if (!c.tool) return false;
    c.tool_frame = c.tool->name;
    notices_.push_back(
        "no tool frame named and no link 'tool_tip': the tool point is the end "
        "of the chain, link '" +
        c.tool_frame + "' (arm.tool_frame names another)");
    return true;
  }

  /// The path root -> tool (checkTree has rejected loops and links with two parents).
  bool findPath(const urdf::ModelInterface& model, Chain& c) {
    std::vector<urdf::LinkConstSharedPtr> rev;
    urdf::LinkConstSharedPtr l = c.tool;
    const std::size_t cap = model.links_.size() + 1;
    while (l && rev.size() <= cap) {
      rev.push_back(l);
      l = l->getParent();
    }
    if (rev.size() > cap || rev.back()->name != c.root->name)
      return fail("link '" + c.tool_frame + "'", "found it is not connected to the root link '" +
                                                     c.root->name + "'; allowed a tree");
    c.path.assign(rev.rbegin(), rev.rend());
    c.tool_idx = c.path.size() - 1;
    return true;
  }

  /// The sensor's place on the path; with no sensor frame named and none called ft_sensor, the
  /// last link, the child of the last moving joint on the path.
  bool placeSensor(Chain& c) {
    const auto& path = c.path;
    if (!c.sensor) {
      bool any = false;
      for (std::size_t i = 1; i < path.size(); ++i)
        if (path[i]->parent_joint && isMoving(path[i]->parent_joint->type)) {
          c.sensor_idx = i;
          any = true;
        }
      if (!any)
        return fail("chain '" + c.root->name + "' -> '" + c.tool_frame + "'",
                    "found 0 revolute/continuous joints; allowed 1 to " +
                        std::to_string(control::kMaxJoints));
      c.sensor = path[c.sensor_idx];
      c.sensor_frame = c.sensor->name;
      notices_.push_back(
          "no sensor frame named and no link 'ft_sensor': the force sensor is at "
          "the last link's frame, '" +
          c.sensor_frame + "' (arm.sensor_frame names another)");
      return true;
    }
    bool sensor_on_path = false;
    for (std::size_t i = 0; i < path.size(); ++i)
      if (path[i]->name == c.sensor_frame) {
        c.sensor_idx = i;
        sensor_on_path = true;
      }
    if (sensor_on_path) return true;
    // Is the tool before the sensor?
    bool tool_before = false;
    for (urdf::LinkConstSharedPtr l = c.sensor; l; l = l->getParent())
      if (l->name == c.tool_frame) tool_before = true;
    if (tool_before)
      return fail("tool frame '" + c.tool_frame + "'",
                  "found it before the sensor frame '" + c.sensor_frame +
                      "'; allowed a link after the sensor frame");
    return fail("sensor frame '" + c.sensor_frame + "'",
                "found it is not on the chain from '" + c.root->name + "' to tool frame '" +
                    c.tool_frame +
                    "'; allowed a link between the last revolute joint and the tool "
                    "frame");
  }

  /// Joint types along the path, then the count of moving joints before the sensor, then no
  /// moving joint after it.
  bool checkJoints(Chain& c) {
    const auto& path = c.path;
    int moving = 0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const auto& j = path[i]->parent_joint;
      if (!j) return fail("link '" + path[i]->name + "'", "found no parent joint; allowed a tree");
      if (!isMoving(j->type) && j->type != urdf::Joint::FIXED)
        return fail("joint '" + j->name + "'", std::string("found type ") + jointTypeName(j->type) +
                                                   "; allowed revolute, continuous or fixed");
      if (isMoving(j->type) && i <= c.sensor_idx) ++moving;
    }
    if (moving < 1 || moving > control::kMaxJoints)
      return fail("chain '" + c.root->name + "' -> '" + c.sensor_frame + "'",
                  "found " + std::to_string(moving) +
                      " revolute/continuous joints before the sensor frame; allowed 1 to " +
                      std::to_string(control::kMaxJoints));
    for (std::size_t i = c.sensor_idx + 1; i < path.size(); ++i) {
      const auto& j = path[i]->parent_joint;
      if (isMoving(j->type))
        return fail("joint '" + j->name + "'",
                    std::string("found a ") + jointTypeName(j->type) +
                        " joint after the sensor frame '" + c.sensor_frame +
                        "'; allowed fixed joints only between the sensor and the tool");
    }
    c.moving = moving;
    return true;
  }

  /// Base and arm links up to the sensor. `T` maps the current moving link's (or base's) frame
  /// <- path[i] frame; at the end, the last link's <- the sensor frame.
  bool readArm(const Chain& c, control::ArmDescription& d) {
    const auto& path = c.path;
    const std::size_t sensor_idx = c.sensor_idx;
    int k = -1;  // current moving joint index (-1: base)
    Iso3 T = Iso3::Identity();
    Composite body;  // of the current moving link
    auto sink = [&]() {
      if (k < 0) return Sink{nullptr, &d.base_visuals, &d.base_capsule};
      auto& jd = d.joints[static_cast<std::size_t>(k)];
      return Sink{&body, &jd.visuals, &jd.capsule};
    };
    auto finishLink = [&]() {
      if (k >= 0) d.joints[static_cast<std::size_t>(k)].inertial = body.combined();
      body.clear();
    };
    if (!addLink(*c.root, T, sink()) || !addBranches(*c.root, c.next(0), T, sink())) return false;
    for (std::size_t i = 1; i <= sensor_idx; ++i) {
      const auto& link = *path[i];
      const auto& j = *link.parent_joint;
      const std::string where = "joint '" + j.name + "'";
      if (!finite(j.parent_to_joint_origin_transform))
        return fail(where + " <origin>", "found a non-finite number; allowed finite numbers");
      const Iso3 origin = T * toIso(j.parent_to_joint_origin_transform);
      if (j.type == urdf::Joint::FIXED) {
        T = origin;
        if (!addLink(link, T, sink())) return false;
        if (i < sensor_idx && !addBranches(link, c.next(i), T, sink())) return false;
        continue;
      }
      // A moving joint: close the previous link, open this one.
      finishLink();
      ++k;
      auto& jd = d.joints[static_cast<std::size_t>(k)];
      jd.name = j.name;
      jd.child_link = link.name;
      jd.origin = origin;
      if (!readJoint(j, link, where, jd)) return false;
      T = Iso3::Identity();
      if (!addLink(link, T, sink())) return false;
      if (i < sensor_idx && !addBranches(link, c.next(i), T, sink())) return false;
    }
    // Branches off the sensor link belong to the arm side; its path child is the end effector's.
    if (!addBranches(*path[sensor_idx], c.next(sensor_idx), T, sink())) return false;
    finishLink();
    d.link6_to_sensor = T;
    return true;
  }

  /// A moving joint's axis, limits and dynamics, and the mass of the link it moves.
  bool readJoint(const urdf::Joint& j, const urdf::Link& link, const std::string& where,
                 control::JointDesc& jd) {
    if (!finite(j.axis))
      return fail(where + " <axis>", "found a non-finite number; allowed finite numbers");
    const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    if (axis.norm() < 1e-9)
      return fail(where + " <axis>", "found a zero vector; allowed a non-zero direction");
    jd.axis = axis.normalized();
    if (!j.limits) return fail(where, "found no <limit>; allowed a <limit> with effort > 0 N m");
    if (!readLimits(j, where, jd)) return false;
    if (j.dynamics) {
      if (!finite(j.dynamics->damping) || !finite(j.dynamics->friction))
        return fail(where + " <dynamics>", "found a non-finite number; allowed finite numbers");
      if (j.dynamics->damping < 0 || j.dynamics->friction < 0)
        return fail(where + " <dynamics>", "found damping " + fmt(j.dynamics->damping) +
                                               ", friction " + fmt(j.dynamics->friction) +
                                               "; allowed numbers >= 0");
      jd.damping = j.dynamics->damping;
      jd.friction = j.dynamics->friction;
    }
    if (!link.inertial)
      return fail("link '" + link.name + "'", "found no <inertial> on the link moved by " + where +
                                                  "; allowed an <inertial> with mass > 0 kg");
    if (finite(link.inertial->mass) && !(link.inertial->mass > 0))
      return fail("link '" + link.name + "' <inertial>",
                  "found mass " + fmt(link.inertial->mass) + "; allowed mass > 0 kg");
    return true;
  }

  bool readLimits(const urdf::Joint& j, const std::string& where, control::JointDesc& jd) {
    const auto& lim = *j.limits;
    if (!finite(lim.lower) || !finite(lim.upper) || !finite(lim.effort) || !finite(lim.velocity))
      return fail(where + " <limit>", "found a non-finite number; allowed finite numbers");
    if (!(lim.effort > 0))
      return fail(where + " <limit>", "found effort " + fmt(lim.effort) +
                                          "; allowed effort > 0 N m (peak motor torque)");
    if (lim.velocity < 0)
      return fail(where + " <limit>",
                  "found velocity " + fmt(lim.velocity) + "; allowed >= 0 rad/s");
    jd.effort = lim.effort;
    jd.velocity = lim.velocity;
    if (j.type != urdf::Joint::REVOLUTE) {
      jd.lower = -std::numeric_limits<double>::infinity();
      jd.upper = std::numeric_limits<double>::infinity();
      return true;
    }
    if (!(lim.lower < lim.upper))
      return fail(where + " <limit>", "found lower " + fmt(lim.lower) + " and upper " +
                                          fmt(lim.upper) + "; allowed lower < upper (rad)");
    jd.lower = lim.lower;
    jd.upper = lim.upper;
    return true;
  }

  /// Every moving link, with the fixed links merged into it, has a positive-definite inertia.
  bool checkInertias(const control::ArmDescription& d) {
    for (std::size_t i = 0; i < d.joints.size(); ++i) {
      const auto& in = d.joints[i].inertial;
      const Eigen::SelfAdjointEigenSolver<Mat3> es(in.inertia, Eigen::EigenvaluesOnly);
      if (!(es.eigenvalues().minCoeff() > 0))
        return fail("link '" + d.joints[i].child_link + "' <inertial>",
                    "found principal moment " + fmt(es.eigenvalues().minCoeff()) +
                        " (with merged fixed links); allowed a positive-definite inertia (kg m^2)");
    }
    return true;
  }

  /// End effector: everything after the sensor frame, in the sensor frame, and its contact tip.
  bool readTool(const Chain& c, const ArmRequest& req, control::ArmDescription& d) {
    Iso3 S = Iso3::Identity();
    Composite tool_body;
    const Sink tool_sink{&tool_body, &d.tool_visuals, &d.tool_capsule};
    bool have_collision = false;
    for (std::size_t i = c.sensor_idx + 1; i <= c.tool_idx; ++i) {
      const auto& link = *c.path[i];
      const auto& j = *link.parent_joint;
      if (!finite(j.parent_to_joint_origin_transform))
        return fail("joint '" + j.name + "' <origin>",
                    "found a non-finite number; allowed finite numbers");
      S = S * toIso(j.parent_to_joint_origin_transform);
      if (!addLink(link, S, tool_sink) || !addBranches(link, c.next(i), S, tool_sink)) return false;
      for (const auto& col : link.collision_array) {
        if (have_collision || !col || !col->geometry) continue;
        const std::string where = "link '" + link.name + "' <collision>";
        if (!finite(col->origin))
          return fail(where, "found a non-finite origin; allowed finite numbers");
        if (col->geometry->type != urdf::Geometry::SPHERE) continue;
        Shape s;
        if (!toShape(*col->geometry, where, s)) return false;
        s.origin = S * toIso(col->origin);
        d.tool_collision = s;
        have_collision = true;
      }
    }
    d.sensor_to_tool = S;
    if (!have_collision && !addTip(c, req.tip_radius, S, tool_body, d)) return false;
    d.tool = tool_body.combined();
    return true;
  }

  /// The contact tip: a sphere whose far point along the tool frame's z axis is the tool point,
  /// an aluminium ball of its size, in the end effector (the model and the simulator alike).
  bool addTip(const Chain& c, double r, const Iso3& S, Composite& tool_body,
              control::ArmDescription& d) {
    if (!(std::isfinite(r) && r > 0))
      return fail("arm.tip_radius", "found " + fmt(r) + "; allowed a radius > 0 m");
    Shape tip;
    tip.kind = Shape::Kind::kSphere;
    tip.size = Vec3(r, 0, 0);
    tip.origin = Iso3::Identity();
    tip.origin.translation() = S * Vec3(0, 0, -r);
    tip.rgba = {0.90f, 0.15f, 0.15f, 1.0f};
    const double mass = kAluminiumDensity * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    tool_body.add(mass, tip.origin.translation(), Mat3::Identity() * (0.4 * mass * r * r));
    d.tool_collision = tip;
    if (!d.tool_visuals.empty()) d.tool_visuals.push_back(tip);
    char buf[224];
    std::snprintf(buf, sizeof buf,
                  "no contact tip (a <collision> sphere between '%s' and '%s'): added a sphere "
                  "of radius %g mm (%.3g g of aluminium) with its far point at the tool frame "
                  "(arm.tip_radius)",
                  c.sensor_frame.c_str(), c.tool_frame.c_str(), 1e3 * r, 1e3 * mass);
    notices_.push_back(buf);
    return true;
  }

  /// The held side joints and the meshes, one note each.
  void finalNotices() {
    if (!held_.empty()) {
      std::string names;
      for (std::size_t i = 0; i < held_.size() && i < 4; ++i)
        names += (i ? ", '" : "'") + held_[i] + "'";
      if (held_.size() > 4) names += " and " + std::to_string(held_.size() - 4) + " more";
      notices_.push_back(std::to_string(held_.size()) + " moving joint(s) off the chain (" + names +
                         ") held fixed at their URDF zero, their links lumped into the link "
                         "that carries them");
    }
    if (meshes_missing_ + meshes_found_ > 0) {
      std::string n;
      if (meshes_missing_ > 0)
        n += std::to_string(meshes_missing_) + " mesh visual(s) not found (first: '" +
             first_missing_ + "')";
      if (meshes_found_ > 0)
        n += std::string(n.empty() ? "" : ", ") + std::to_string(meshes_found_) +
             " mesh visual(s) found but not drawn (forcelab draws boxes, cylinders and spheres)";
      notices_.push_back(n +
                         ": links drawn as capsules between the joint origins; collision "
                         "uses the contact tip only");
    }
  }
  /// Counts a mesh visual as found or missing (file:// and relative names against the URDF's
  /// folder; package:// needs ROS to resolve, so it is missing here).
  void noteMesh(const std::string& filename) {
    namespace fs = std::filesystem;
    std::string f = filename;
    bool found = false;
    if (f.rfind("file://", 0) == 0) f = f.substr(7);
    if (f.find("://") == std::string::npos && !f.empty()) {
      std::error_code ec;
      const fs::path p = fs::path(f).is_absolute() ? fs::path(f) : fs::path(dir_) / f;
      found = fs::is_regular_file(p, ec);
    }
    if (found) {
      ++meshes_found_;
    } else {
      if (meshes_missing_ == 0) first_missing_ = filename;
      ++meshes_missing_;
    }
  }

  std::string src_, dir_;
  std::string& error_;
  std::vector<std::string> notices_, held_;
  int meshes_missing_ = 0, meshes_found_ = 0;
  std::string first_missing_;
};

/// The document's shape before urdfdom sees it: "found ...; allowed ..." or "". TinyXML, under
/// urdfdom, recurses once per nested element (50,000 nested elements overflow the stack; a URDF
/// needs 6 levels: robot, link, visual, geometry, box; material, color), and urdfdom's links own
/// their children, so freeing a chain of 150,000 links recursed as deep: the link count is bounded
/// before the parse. UTF-16 (which the byte scan would misread) and a second <robot> (of which
/// urdfdom silently reads the first) are refused by name.
std::string shapeProblem(std::string_view xml) {
  const bool bom16 = xml.size() >= 2 && ((xml[0] == '\xFF' && xml[1] == '\xFE') ||
                                         (xml[0] == '\xFE' && xml[1] == '\xFF'));
  if (bom16 || xml.substr(0, 4096).find('\0') != std::string_view::npos)
    return "found UTF-16 text (or NUL bytes); allowed a URDF in UTF-8 (or ASCII), as ROS tools "
           "write it (iconv -f UTF-16 -t UTF-8 converts it)";
  const cfg::XmlOutline o = cfg::xmlOutline(xml, kMaxUrdfNesting, "link");
  if (o.depth > kMaxUrdfNesting)
    return "found XML elements nested more than " + std::to_string(kMaxUrdfNesting) +
           " deep; allowed at most " + std::to_string(kMaxUrdfNesting) + " levels (a URDF needs 6)";
  if (o.counted > kMaxUrdfLinks)
    return "found " + std::to_string(o.counted) + " <link> elements; allowed at most " +
           std::to_string(kMaxUrdfLinks) + " (a humanoid has about 100, the Panda 11)";
  if (o.top_elements > 1)
    return "found " + std::to_string(o.top_elements) + " elements at the top level (<" +
           cfg::shorten(o.first_top) + "> and more); allowed one <robot> element per file";
  return {};
}

}  // namespace

std::optional<control::ArmDescription> loadArmText(const std::string& xml,
                                                   const std::string& source, const ArmRequest& req,
                                                   std::string& error) {
  try {
    if (const std::string why = shapeProblem(xml); !why.empty()) {
      error = source + ": " + why;
      return std::nullopt;
    }
    urdf::ModelInterfaceSharedPtr model;
    std::string urdfdom_msg;
    bool logged_error = false;
    {
      std::lock_guard<std::mutex> lock(parseMutex());
      CaptureHandler capture;
      console_bridge::useOutputHandler(&capture);
      try {
        model = urdf::parseURDF(xml);
      } catch (const std::exception& e) {
        if (capture.first_error.empty()) capture.first_error = e.what();
        model.reset();
      }
      console_bridge::restorePreviousOutputHandler();
      logged_error = !capture.first_error.empty();
      urdfdom_msg = logged_error ? capture.first_error : capture.first;
    }
    for (char& c : urdfdom_msg)
      if (c == '\n' || c == '\r') c = ' ';
    if (!model) {
      error = source + ": found text that is not a valid URDF" +
              (urdfdom_msg.empty() ? std::string() : " (urdfdom: " + urdfdom_msg + ")") +
              "; allowed an XML <robot> document of links and joints";
      return std::nullopt;
    }
    // urdfdom drops elements it cannot read (a mass of "nan", a number out of range) with an
    // error on the console and carries on; we refuse the file instead.
    if (logged_error) {
      error = source + ": found an element urdfdom cannot read (" + urdfdom_msg +
              "); allowed finite numbers and well-formed URDF elements";
      return std::nullopt;
    }
    Loader loader(source, error);
    return loader.run(*model, req);
  } catch (const std::exception& e) {
    error = source + ": found a file the loader cannot read (" + std::string(e.what()) +
            "); allowed a URDF of links and joints";
    return std::nullopt;
  } catch (...) {
    error = source + ": found a file the loader cannot read; allowed a URDF of links and joints";
    return std::nullopt;
  }
}

std::optional<control::ArmDescription> loadArmText(const std::string& xml,
                                                   const std::string& source,
                                                   const std::string& sensor_frame,
                                                   const std::string& tool_frame,
                                                   std::string& error) {
  return loadArmText(xml, source, ArmRequest{sensor_frame, tool_frame, kDefaultTipRadius}, error);
}

std::optional<control::ArmDescription> loadArm(const std::string& path,
                                               const std::string& sensor_frame,
                                               const std::string& tool_frame, std::string& error) {
  return loadArm(path, ArmRequest{sensor_frame, tool_frame, kDefaultTipRadius}, error);
}

std::optional<control::ArmDescription> loadArm(const std::string& path, const ArmRequest& req,
                                               std::string& error) {
  try {
    // The one way forcelab reads a file: regular files only, size-limited, never blocking.
    ConfigError ce;
    const std::optional<std::string> text = readConfigFile(path, kMaxUrdfBytes, "URDF", ce);
    if (!text) {
      error = ce.str();
      return std::nullopt;
    }
    return loadArmText(*text, path, req, error);
  } catch (const std::exception& e) {
    error = path + ": found a file the loader cannot read (" + std::string(e.what()) +
            "); allowed a URDF of links and joints";
    return std::nullopt;
  }
}

std::shared_ptr<const control::ArmDescription> loadArmCached(const std::string& path,
                                                             const ArmRequest& req,
                                                             std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec);
  char tip[32];
  std::snprintf(tip, sizeof tip, "%.17g", req.tip_radius);
  const std::string key = path + '\n' + req.sensor_frame + '\n' + req.tool_frame + '\n' + tip +
                          '\n' + std::to_string(size) + '\n' +
                          std::to_string(mtime.time_since_epoch().count());
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const control::ArmDescription>> cache;
  {
    std::lock_guard<std::mutex> lock(mu);
    if (!ec) {
      auto it = cache.find(key);
      if (it != cache.end()) return it->second;
    }
  }
  auto d = loadArm(path, req, error);
  if (!d) return nullptr;
  auto shared = std::make_shared<const control::ArmDescription>(std::move(*d));
  if (!ec) {
    std::lock_guard<std::mutex> lock(mu);
    if (cache.size() > 64) cache.clear();  // a bound: a sweep over many URDFs stays small
    cache.emplace(key, shared);
  }
  return shared;
}

}  // namespace forcelab::app
