// The paper's Figure 3 routines on forcelab's model of the DD Arm II (fixture description):
// sgtoft 60 us, fkj 43 us, fkjij 151 us, invdynamics 714 us, gravcomp 130 us on the MC3200.
// Inputs vary from call to call (a ring of precomputed joint vectors / gauge sets) so the compiler
// cannot hoist the work; results go through DoNotOptimize.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <random>

// Relative: tests/bench/CMakeLists.txt puts only the project root on the include path.
#include "../common/ddarm_fixture.hpp"
#include "app/config/urdf_loader.hpp"
#include "control/model/arm_model.hpp"
#include "control/sensing/lord_sensor.hpp"
#include "control/sensing/sgtoft.hpp"

namespace {

using namespace forcelab::control;

constexpr int kRing = 64;

/// sgtoft's inputs on the DD Arm II: gauge sets and sensor poses around the start pose.
struct SensorInputs {
  ArmModel m = buildModel(forcelab::testing::ddArmDescription());
  std::array<StrainGaugeSet, kRing> gauges;
  std::array<Iso3, kRing> sensor_pose;
  GaugeVec bias;
  Iso3 world_task = Iso3::Identity();

  SensorInputs() {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Vec6 q0 = forcelab::testing::ddArmQ0();
    ArmData d = makeData(m);
    for (int k = 0; k < kRing; ++k) {
      Vec6 q;
      for (int i = 0; i < 6; ++i) q[i] = q0[i] + 0.2 * u(rng);
      for (int i = 0; i < kGauges; ++i) gauges[k].counts[i] = 200.0 * u(rng);
      forwardKinematics(m, d, q);
      sensor_pose[k] = d.sensor_pose;
    }
    for (int i = 0; i < kGauges; ++i) bias[i] = 10.0 * u(rng);
    world_task.translation() = Vec3(0.9, 0, 0.3);
    world_task.linear() = Eigen::AngleAxisd(3.141592653589793, Vec3::UnitX()).toRotationMatrix();
    // First calls initialise function-local statics (the calibration matrix).
    benchmark::DoNotOptimize(sgtoft(gauges[0], bias, m, sensor_pose[0], world_task));
  }
};

const SensorInputs& inputs() {
  static const SensorInputs in;
  return in;
}

void BM_sgtoft(benchmark::State& state) {
  const SensorInputs& in = inputs();
  int k = 0;
  for (auto _ : state) {
    Vec6 f = sgtoft(in.gauges[k], in.bias, in.m, in.sensor_pose[k], in.world_task);
    benchmark::DoNotOptimize(f);
    k = (k + 1) & (kRing - 1);
  }
}
BENCHMARK(BM_sgtoft);

// ---- the model routines, one benchmark per arm: BM_<routine> on the DD Arm II, BM_<routine>_7 on
// the seven-joint Panda (assets/arms/panda.urdf) ----

/// An arm's model and a ring of joint states around its start pose.
struct ArmInputs {
  ArmModel m;
  std::array<VecJ, kRing> q, qd, qdd;
  Mat3 R_task = Eigen::AngleAxisd(3.141592653589793, Vec3::UnitX()).toRotationMatrix();
  ArmInputs(ArmModel model, const VecJ& q0) : m(std::move(model)) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < kRing; ++k) {
      q[k].resize(m.nj);
      qd[k].resize(m.nj);
      qdd[k].resize(m.nj);
      for (int i = 0; i < m.nj; ++i) {
        q[k][i] = q0[i] + 0.2 * u(rng);
        qd[k][i] = u(rng);
        qdd[k][i] = 3.0 * u(rng);
      }
    }
  }
};

const ArmInputs& ddArm() {
  static const ArmInputs in(buildModel(forcelab::testing::ddArmDescription()),
                            forcelab::testing::ddArmQ0());
  return in;
}

const ArmInputs& panda() {
  static const ArmInputs in = [] {
    std::string err;
    const auto d = forcelab::app::loadArm(std::string(FORCELAB_ASSET_DIR) + "/arms/panda.urdf",
                                          forcelab::app::ArmRequest{}, err);
    if (!d) {
      std::fprintf(stderr, "bench: %s\n", err.c_str());
      std::abort();
    }
    VecJ q0(7);
    q0 << 0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854;
    return ArmInputs(buildModel(*d), q0);
  }();
  return in;
}

using Arm = const ArmInputs& (*)();

/// Runs `call(in, d, k)` on joint state k of the ring, k advancing every iteration.
template <class Call>
void onRing(benchmark::State& state, Arm arm, Call call) {
  const ArmInputs& in = arm();
  ArmData d = makeData(in.m);
  int k = 0;
  for (auto _ : state) {
    call(in, d, k);
    k = (k + 1) & (kRing - 1);
  }
}

void fkjBench(benchmark::State& st, Arm arm) {
  onRing(st, arm, [](const ArmInputs& in, ArmData& d, int k) {
    fkj(in.m, d, in.q[k]);
    benchmark::DoNotOptimize(d.J);
  });
}
void fkjijBench(benchmark::State& st, Arm arm) {
  onRing(st, arm, [](const ArmInputs& in, ArmData& d, int k) {
    fkjij(in.m, d, in.q[k], in.R_task);
    benchmark::DoNotOptimize(d.rcond);
    benchmark::DoNotOptimize(d.A);
  });
}
void invdynamicsBench(benchmark::State& st, Arm arm) {
  onRing(st, arm, [](const ArmInputs& in, ArmData& d, int k) {
    rnea(in.m, d, in.q[k], in.qd[k], in.qdd[k], true);
    benchmark::DoNotOptimize(d.tau);
  });
}
void gravcompBench(benchmark::State& st, Arm arm) {
  onRing(st, arm, [](const ArmInputs& in, ArmData& d, int k) {
    gravity(in.m, d, in.q[k]);
    benchmark::DoNotOptimize(d.g);
  });
}
void massMatrixBench(benchmark::State& st, Arm arm) {
  onRing(st, arm, [](const ArmInputs& in, ArmData& d, int k) {
    massMatrix(in.m, d, in.q[k]);
    benchmark::DoNotOptimize(d.M);
  });
}
/// The dynamically consistent task inverse with a null-space term (impedance and resolved
/// acceleration on seven joints): mass matrix, Cartesian inertia, u = u0 + J# (v - J u0).
void solveTaskAccelBench(benchmark::State& st, Arm arm) {
  const Vec6 v = Vec6::Constant(0.3);
  onRing(st, arm, [&v](const ArmInputs& in, ArmData& d, int k) {
    fkjij(in.m, d, in.q[k], in.R_task);
    massMatrix(in.m, d);
    const VecJ u = solveTaskAccel(d, v, in.qdd[k]);
    benchmark::DoNotOptimize(u.data());
  });
}

const bool kRegistered = [] {
  using Bench = void (*)(benchmark::State&, Arm);
  const std::pair<const char*, Bench> routines[] = {{"BM_fkj", fkjBench},
                                                    {"BM_fkjij", fkjijBench},
                                                    {"BM_invdynamics", invdynamicsBench},
                                                    {"BM_gravcomp", gravcompBench},
                                                    {"BM_massMatrix", massMatrixBench}};
  for (const auto& [suffix, arm] : {std::pair<const char*, Arm>{"", ddArm}, {"_7", panda}})
    for (const auto& [name, bench] : routines)
      benchmark::RegisterBenchmark((std::string(name) + suffix).c_str(), bench, arm);
  benchmark::RegisterBenchmark("BM_solveTaskAccel_7", solveTaskAccelBench, Arm{panda});
  return true;
}();

}  // namespace
