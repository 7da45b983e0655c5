// The C++ side of forcelab.Model's calls (app/python/model_calls.hpp: exactly what each Python
// method runs between its argument checks and its result), on the arms the Python benchmark
// loads: the DD Arm II and the Panda (assets/arms), and a one-joint pendulum
// (tests/bench/one_joint.urdf) whose calls cost least. app/python/bench/model_overhead.py times
// the same calls from Python and subtracts these: the difference is the binding's overhead.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "app/config/urdf_loader.hpp"
#include "app/python/model_calls.hpp"

namespace {

using namespace forcelab;
namespace calls = forcelab::python::calls;

constexpr int kRing = 64;

struct Arm {
  control::ArmModel m;
  std::array<std::array<double, control::kMaxJoints>, kRing> q{}, qd{}, qdd{};
  std::array<double, 6> v{0.05, -0.02, 0.1, 0.1, 0.0, -0.2};
  std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};
  explicit Arm(const std::string& path) {
    std::string err;
    const auto d = app::loadArm(path, app::ArmRequest{}, err);
    if (!d) {
      std::fprintf(stderr, "bench: %s\n", err.c_str());
      std::abort();
    }
    m = control::buildModel(*d);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < kRing; ++k)
      for (int i = 0; i < m.nj; ++i) {
        q[k][i] = u(rng);
        qd[k][i] = u(rng);
        qdd[k][i] = 3 * u(rng);
      }
  }
};

const Arm& arm(int joints) {
  const std::string assets = FORCELAB_ASSET_DIR;
  static const Arm one(assets + "/../tests/bench/one_joint.urdf");
  static const Arm six(assets + "/arms/ddarm2.urdf"), seven(assets + "/arms/panda.urdf");
  return joints == 1 ? one : joints == 7 ? seven : six;
}

template <typename Call>
void run(benchmark::State& state, Call call) {
  const Arm& a = arm(static_cast<int>(state.range(0)));
  control::ArmData d = control::makeData(a.m);
  std::array<double, 49> out{};
  int k = 0;
  for (auto _ : state) {
    call(a, d, k, out.data());
    benchmark::DoNotOptimize(out);
    k = (k + 1) & (kRing - 1);
  }
}

void BM_py_fk(benchmark::State& s) {
  run(s, [](const Arm& a, control::ArmData& d, int k, double* out) {
    calls::fk(a.m, d, a.q[k].data(), calls::Frame{}, out);
  });
}
void BM_py_jacobian(benchmark::State& s) {
  run(s, [](const Arm& a, control::ArmData& d, int k, double* out) {
    calls::jacobian(a.m, d, a.q[k].data(), out);
  });
}
void BM_py_rnea(benchmark::State& s) {
  run(s, [](const Arm& a, control::ArmData& d, int k, double* out) {
    calls::rnea(a.m, d, a.q[k].data(), a.qd[k].data(), a.qdd[k].data(), true, out);
  });
}
void BM_py_gravity(benchmark::State& s) {
  run(s, [](const Arm& a, control::ArmData& d, int k, double* out) {
    calls::gravity(a.m, d, a.q[k].data(), out);
  });
}
void BM_py_mass_matrix(benchmark::State& s) {
  run(s, [](const Arm& a, control::ArmData& d, int k, double* out) {
    calls::massMatrix(a.m, d, a.q[k].data(), out);
  });
}
void BM_py_task_inverse(benchmark::State& s) {
  run(s, [](const Arm& a, control::ArmData& d, int k, double* out) {
    calls::taskInverse(a.m, d, a.q[k].data(), a.v.data(), a.R.data(), control::kAllAxes, out);
  });
}
// Argument: the arm's joints (1: the pendulum, 6: the DD Arm II, 7: the Panda).
BENCHMARK(BM_py_fk)->Arg(1)->Arg(6)->Arg(7);
BENCHMARK(BM_py_jacobian)->Arg(1)->Arg(6)->Arg(7);
BENCHMARK(BM_py_rnea)->Arg(1)->Arg(6)->Arg(7);
BENCHMARK(BM_py_gravity)->Arg(1)->Arg(6)->Arg(7);
BENCHMARK(BM_py_mass_matrix)->Arg(1)->Arg(6)->Arg(7);
BENCHMARK(BM_py_task_inverse)->Arg(1)->Arg(6)->Arg(7);

}  // namespace
