// forcelab's arm model against its peers, in one process, on the same arms and the same inputs:
// Orocos KDL 1.5 (Debian's liborocos-kdl-dev: its chain solvers on a tree built from urdfdom's
// parse of the same URDF, tests/common/kdl_tree.hpp) and MuJoCo 2.2 (Debian's libmujoco-dev: an
// MJCF written from the same ArmModel, bodies, inertias and hinge axes; its mass matrix and
// tool Jacobian are checked against forcelab's before timing, so the three compute one arm).
//
//   BM_peer_<routine>_<arm>_<library>   arm: dd (the DD Arm II, six joints) or panda (seven)
//   fkjij    joint angles -> kinematics, the tool point's Jacobian and the joint rates of a task
//            twist through J J^T's Cholesky factor (forcelab: fkjij + solveTaskTwist; KDL: its
//            FK and Jacobian solvers, then Eigen's LLT; MuJoCo: mj_kinematics, mj_comPos, mj_jac,
//            then mju_cholFactor / mju_cholSolve)
//   rnea     inverse dynamics with gravity from (q, qd, qdd) (KDL ChainIdSolver_RNE; MuJoCo
//            mj_kinematics, mj_comPos, mj_comVel, mj_rne)
//   gravity  g(q) (KDL ChainDynParam::JntToGravity; MuJoCo mj_rne at rest)
//   mass     D(q) from the joint angles (KDL ChainDynParam::JntToMass; MuJoCo mj_kinematics,
//            mj_comPos, mj_crb, mj_fullM)
// Each iteration takes the next of 64 precomputed inputs, so nothing is hoisted. forcelab_bench
// prints forcelab's time over each peer's after the run (bench_main.cpp).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Cholesky>
#include <array>
#include <cstdio>
#include <fstream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "../common/kdl_tree.hpp"
#include "app/config/urdf_loader.hpp"
#include "control/model/arm_model.hpp"

namespace {

using namespace forcelab::control;

constexpr int kRing = 64;

std::string readText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// MJCF of the controller's model: one body per link (its joint frame at q = 0 and its inertia,
/// the last link's with the end effector merged, as ArmModel has it), one hinge each.
std::string mjcfOf(const ArmModel& m) {
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco><compiler angle=\"radian\" inertiafromgeom=\"false\"/>"
       "<option gravity=\"0 0 -9.81\"/><worldbody>";
  for (int i = 0; i < m.nj; ++i) {
    const Iso3& O = m.joint_origin[i];
    const Eigen::Quaterniond qt(O.linear());
    const Inertial& in = m.link[i];
    const Mat3& I = in.inertia;
    x << "<body name=\"l" << i << "\" pos=\"" << O.translation().transpose() << "\" quat=\""
      << qt.w() << ' ' << qt.x() << ' ' << qt.y() << ' ' << qt.z() << "\"><inertial pos=\""
      << in.com.transpose() << "\" mass=\"" << std::max(in.mass, 1e-9) << "\" fullinertia=\""
      << I(0, 0) << ' ' << I(1, 1) << ' ' << I(2, 2) << ' ' << I(0, 1) << ' ' << I(0, 2) << ' '
      << I(1, 2) << "\"/><joint name=\"j" << i << "\" type=\"hinge\" axis=\""
      << m.axis[i].transpose() << "\"/>";
  }
  for (int i = 0; i < m.nj; ++i) x << "</body>";
  x << "</worldbody></mujoco>";
  return x.str();
}

struct Arm {
  std::string name;
  ArmModel m;
  std::array<VecJ, kRing> q, qd, qdd;
  Vec6 v = Vec6::Constant(0.1);  // the task twist of fkjij's solve
  // KDL
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> kfk;
  std::unique_ptr<KDL::ChainJntToJacSolver> kjac;
  std::unique_ptr<KDL::ChainIdSolver_RNE> kid;
  std::unique_ptr<KDL::ChainDynParam> kdyn;
  std::array<KDL::JntArray, kRing> kq, kqd, kqdd;
  // MuJoCo
  mjModel* mm = nullptr;
  mjData* md = nullptr;
  std::string error;

  Arm(const std::string& nm, const std::string& urdf, const VecJ& q0) : name(nm) {
    std::string err;
    const auto desc = forcelab::app::loadArm(urdf, forcelab::app::ArmRequest{}, err);
    if (!desc) {
      error = "forcelab: " + err;
      return;
    }
    m = buildModel(*desc);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto n = static_cast<unsigned>(m.nj);
    for (int k = 0; k < kRing; ++k) {
      q[k].resize(m.nj);
      qd[k].resize(m.nj);
      qdd[k].resize(m.nj);
      kq[k].resize(n);
      kqd[k].resize(n);
      kqdd[k].resize(n);
      for (int i = 0; i < m.nj; ++i) {
        q[k][i] = q0[i] + 0.2 * u(rng);
        qd[k][i] = u(rng);
        qdd[k][i] = 3.0 * u(rng);
        kq[k](static_cast<unsigned>(i)) = q[k][i];
        kqd[k](static_cast<unsigned>(i)) = qd[k][i];
        kqdd[k](static_cast<unsigned>(i)) = qdd[k][i];
      }
    }
    const forcelab::testing::Kdl k = forcelab::testing::kdlTree(readText(urdf));
    if (!k.ok || !k.tree.getChain(desc->base_link, desc->tool_frame, chain) ||
        static_cast<int>(chain.getNrOfJoints()) != m.nj) {
      error = "KDL: no chain of " + std::to_string(m.nj) + " joints from " + desc->base_link +
              " to " + desc->tool_frame;
      return;
    }
    const KDL::Vector g(0, 0, -9.81);
    kfk = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain);
    kjac = std::make_unique<KDL::ChainJntToJacSolver>(chain);
    kid = std::make_unique<KDL::ChainIdSolver_RNE>(chain, g);
    kdyn = std::make_unique<KDL::ChainDynParam>(chain, g);
    // MuJoCo from a temporary file (its loader reads files).
    char path[] = "/tmp/forcelab-bench-XXXXXX.xml";
    const int fd = mkstemps(path, 4);
    if (fd < 0) {
      error = "MuJoCo: no temporary file";
      return;
    }
    const std::string xml = mjcfOf(m);
    const bool wrote = write(fd, xml.data(), xml.size()) == static_cast<ssize_t>(xml.size());
    close(fd);
    char mjerr[1000] = "";
    mm = wrote ? mj_loadXML(path, nullptr, mjerr, sizeof mjerr) : nullptr;
    unlink(path);
    if (mm == nullptr) {
      error = std::string("MuJoCo: ") + mjerr;
      return;
    }
    md = mj_makeData(mm);
    if (!check()) return;
  }
  ~Arm() {
    if (md) mj_deleteData(md);
    if (mm) mj_deleteModel(mm);
  }
  Arm(const Arm&) = delete;
  Arm& operator=(const Arm&) = delete;

  /// The three compute one arm: mass matrices and tool Jacobians agree at q[0].
  bool check() {
    ArmData d = makeData(m);
    massMatrix(m, d, q[0]);
    computeJacobian(m, d);
    KDL::JntSpaceInertiaMatrix KM(static_cast<unsigned>(m.nj));
    kdyn->JntToMass(kq[0], KM);
    mjLoad(0);
    mj_kinematics(mm, md);
    mj_comPos(mm, md);
    mj_crb(mm, md);
    std::array<mjtNum, kMaxJoints * kMaxJoints> M{};
    mj_fullM(mm, M.data(), md->qM);
    std::array<mjtNum, 3 * kMaxJoints> jp{}, jr{};
    const Vec3 pt = mjTool();
    mj_jac(mm, md, jp.data(), jr.data(), pt.data(), m.nj);
    double dk = 0, dm = 0, dj = 0;
    for (int r = 0; r < m.nj; ++r) {
      for (int c = 0; c < m.nj; ++c) {
        dk = std::max(dk,
                      std::abs(KM(static_cast<unsigned>(r), static_cast<unsigned>(c)) - d.M(r, c)));
        dm = std::max(dm, std::abs(M[static_cast<std::size_t>(r * m.nj + c)] - d.M(r, c)));
      }
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < m.nj; ++c)
        dj = std::max({dj, std::abs(jp[static_cast<std::size_t>(r * m.nj + c)] - d.J(r, c)),
                       std::abs(jr[static_cast<std::size_t>(r * m.nj + c)] - d.J(r + 3, c))});
    // Exact computations of the same numbers: KDL to rounding (the cross-check test's 1e-10);
    // MuJoCo keeps each body's inertia as principal moments and a frame it finds by its own
    // eigendecomposition of the full tensor, which moves the mass matrix by up to 3e-8 kg m^2
    // (the Panda's products of inertia), against entries of 1e-3 to 1 kg m^2.
    if (dk > 1e-9 || dm > 1e-6 || dj > 1e-9) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "the peers' arm differs: |M - M_kdl| %.1e, |M - M_mujoco| %.1e, "
                    "|J - J_mujoco| %.1e",
                    dk, dm, dj);
      error = b;
      return false;
    }
    return true;
  }
  void mjLoad(int k) {
    for (int i = 0; i < m.nj; ++i) {
      md->qpos[i] = q[k][i];
      md->qvel[i] = qd[k][i];
      md->qacc[i] = qdd[k][i];
    }
  }
  /// The tool point in the world from MuJoCo's pose of the last body.
  Vec3 mjTool() const {
    const int b = m.nj;  // body 0 is the world
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(md->xmat + 9 * b);
    const Eigen::Map<const Vec3> p(md->xpos + 3 * b);
    return p + R * m.link6_to_tool.translation();
  }
};

Arm& arm(bool seven) {
  static Arm dd("dd", std::string(FORCELAB_ASSET_DIR) + "/arms/ddarm2.urdf", [] {
    VecJ q(6);
    q << 0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0;
    return q;
  }());
  static Arm panda("panda", std::string(FORCELAB_ASSET_DIR) + "/arms/panda.urdf", [] {
    VecJ q(7);
    q << 0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854;
    return q;
  }());
  return seven ? panda : dd;
}

/// Runs the benchmark's iterations on the ring of inputs, the next one each time.
template <class F>
void eachInput(benchmark::State& st, F&& f) {
  int k = 0;
  for (auto _ : st) {
    f(k);
    k = (k + 1) & (kRing - 1);
  }
}

const Mat3 kRTask = Eigen::AngleAxisd(3.141592653589793, Vec3::UnitX()).toRotationMatrix();

void fkjijForcelab(benchmark::State& st, Arm& a) {
  ArmData d = makeData(a.m);
  eachInput(st, [&](int k) {
    fkjij(a.m, d, a.q[k], kRTask);
    const VecJ qd = solveTaskTwist(d, a.v);
    benchmark::DoNotOptimize(qd.data());
  });
}
void fkjijKdl(benchmark::State& st, Arm& a) {
  KDL::Frame F;
  KDL::Jacobian J(static_cast<unsigned>(a.m.nj));
  eachInput(st, [&](int k) {
    a.kfk->JntToCart(a.kq[k], F);
    a.kjac->JntToJac(a.kq[k], J);
    Jac Jt(6, a.m.nj);
    Jt.topRows<3>() = kRTask * J.data.topRows<3>();
    Jt.bottomRows<3>() = kRTask * J.data.bottomRows<3>();
    const Eigen::LLT<Mat6> llt(Mat6(Jt * Jt.transpose()));
    const VecJ qd = Jt.transpose() * llt.solve(a.v);
    benchmark::DoNotOptimize(F.p.data);
    benchmark::DoNotOptimize(qd.data());
  });
}
void fkjijMujoco(benchmark::State& st, Arm& a) {
  const int n = a.m.nj;
  std::array<mjtNum, 6 * kMaxJoints> J{};
  std::array<mjtNum, 36> A{};
  std::array<mjtNum, 6> v{}, y{};
  std::array<mjtNum, kMaxJoints> qd{};
  eachInput(st, [&](int k) {
    a.mjLoad(k);
    mj_kinematics(a.mm, a.md);
    mj_comPos(a.mm, a.md);
    const Vec3 pt = a.mjTool();
    mj_jac(a.mm, a.md, J.data(), J.data() + 3 * n, pt.data(), n);
    // Task frame: rows R * J (mju_mulMatMat on the two 3 x n blocks).
    std::array<mjtNum, 6 * kMaxJoints> Jt{};
    std::array<mjtNum, 9> R{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R[static_cast<std::size_t>(3 * r + c)] = kRTask(r, c);
    mju_mulMatMat(Jt.data(), R.data(), J.data(), 3, 3, n);
    mju_mulMatMat(Jt.data() + 3 * n, R.data(), J.data() + 3 * n, 3, 3, n);
    mju_mulMatMatT(A.data(), Jt.data(), Jt.data(), 6, n, 6);
    mju_cholFactor(A.data(), 6, mjMINVAL);
    for (int i = 0; i < 6; ++i) v[static_cast<std::size_t>(i)] = a.v[i];
    mju_cholSolve(y.data(), A.data(), v.data(), 6);
    mju_mulMatTVec(qd.data(), Jt.data(), y.data(), 6, n);
    benchmark::DoNotOptimize(qd.data());
  });
}

void rneaForcelab(benchmark::State& st, Arm& a) {
  ArmData d = makeData(a.m);
  eachInput(st, [&](int k) {
    rnea(a.m, d, a.q[k], a.qd[k], a.qdd[k], true);
    benchmark::DoNotOptimize(d.tau.data());
  });
}
void rneaKdl(benchmark::State& st, Arm& a) {
  KDL::JntArray tau(static_cast<unsigned>(a.m.nj));
  const KDL::Wrenches f(a.chain.getNrOfSegments(), KDL::Wrench::Zero());
  eachInput(st, [&](int k) {
    a.kid->CartToJnt(a.kq[k], a.kqd[k], a.kqdd[k], f, tau);
    benchmark::DoNotOptimize(tau.data.data());
  });
}
void rneaMujoco(benchmark::State& st, Arm& a) {
  std::array<mjtNum, kMaxJoints> tau{};
  eachInput(st, [&](int k) {
    a.mjLoad(k);
    mj_kinematics(a.mm, a.md);
    mj_comPos(a.mm, a.md);
    mj_comVel(a.mm, a.md);
    mj_rne(a.mm, a.md, 1, tau.data());
    benchmark::DoNotOptimize(tau.data());
  });
}

void gravityForcelab(benchmark::State& st, Arm& a) {
  ArmData d = makeData(a.m);
  eachInput(st, [&](int k) {
    gravity(a.m, d, a.q[k]);
    benchmark::DoNotOptimize(d.g.data());
  });
}
void gravityKdl(benchmark::State& st, Arm& a) {
  KDL::JntArray g(static_cast<unsigned>(a.m.nj));
  eachInput(st, [&](int k) {
    a.kdyn->JntToGravity(a.kq[k], g);
    benchmark::DoNotOptimize(g.data.data());
  });
}
void gravityMujoco(benchmark::State& st, Arm& a) {
  std::array<mjtNum, kMaxJoints> g{};
  eachInput(st, [&](int k) {
    a.mjLoad(k);
    for (int i = 0; i < a.m.nj; ++i) a.md->qvel[i] = 0;
    mj_kinematics(a.mm, a.md);
    mj_comPos(a.mm, a.md);
    mj_comVel(a.mm, a.md);
    mj_rne(a.mm, a.md, 0, g.data());
    benchmark::DoNotOptimize(g.data());
  });
}

void massForcelab(benchmark::State& st, Arm& a) {
  ArmData d = makeData(a.m);
  eachInput(st, [&](int k) {
    massMatrix(a.m, d, a.q[k]);
    benchmark::DoNotOptimize(d.M.data());
  });
}
void massKdl(benchmark::State& st, Arm& a) {
  KDL::JntSpaceInertiaMatrix M(static_cast<unsigned>(a.m.nj));
  eachInput(st, [&](int k) {
    a.kdyn->JntToMass(a.kq[k], M);
    benchmark::DoNotOptimize(M.data.data());
  });
}
void massMujoco(benchmark::State& st, Arm& a) {
  std::array<mjtNum, kMaxJoints * kMaxJoints> M{};
  eachInput(st, [&](int k) {
    a.mjLoad(k);
    mj_kinematics(a.mm, a.md);
    mj_comPos(a.mm, a.md);
    mj_crb(a.mm, a.md);
    mj_fullM(a.mm, M.data(), a.md->qM);
    benchmark::DoNotOptimize(M.data());
  });
}

using Fn = void (*)(benchmark::State&, Arm&);
struct Routine {
  const char* name;
  Fn lib[3];
};
constexpr Routine kRoutines[] = {
    {"fkjij", {fkjijForcelab, fkjijKdl, fkjijMujoco}},
    {"rnea", {rneaForcelab, rneaKdl, rneaMujoco}},
    {"gravity", {gravityForcelab, gravityKdl, gravityMujoco}},
    {"mass", {massForcelab, massKdl, massMujoco}},
};
constexpr const char* kLibs[3] = {"forcelab", "kdl", "mujoco"};

const bool kRegistered = [] {
  for (const bool seven : {false, true}) {
    for (const Routine& r : kRoutines) {
      for (int l = 0; l < 3; ++l) {
        const std::string name =
            std::string("BM_peer_") + r.name + "_" + (seven ? "panda" : "dd") + "_" + kLibs[l];
        const Fn fn = r.lib[l];
        benchmark::RegisterBenchmark(name.c_str(), [fn, seven](benchmark::State& st) {
          Arm& a = arm(seven);
          if (!a.error.empty()) {
            st.SkipWithError(a.error.c_str());
            return;
          }
          fn(st, a);
        });
      }
    }
  }
  return true;
}();

}  // namespace
