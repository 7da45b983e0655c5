// The registry holds every strategy the contract names; every default is inside its range; every
// update is finite for random (also singular) states and touches no heap.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "common/alloc_counter.hpp"
#include "control/stack/control_stack.hpp"
#include "control/strategies/free_axis.hpp"
#include "control/strategies/strategy.hpp"
#include "strategy_fixture.hpp"

namespace forcelab::testing {
namespace {

const char* const kContractTypes[] = {
    "proportional", "integral",       "pi",           "pd",        "pd_filtered",
    "lowpass2",     "impedance",      "impedance_ss", "joint_pid", "joint_computed_torque",
    "cartesian_pd", "resolved_accel", "impact"};

TEST(StrategyRegistry, EveryContractTypeIsRegistered) {
  for (const char* t : kContractTypes) {
    const control::StrategyInfo* info = control::findStrategy(t);
    ASSERT_NE(info, nullptr) << t;
    EXPECT_EQ(info->type, t);
    EXPECT_NE(info->make, nullptr) << t;
    EXPECT_FALSE(info->equation.empty()) << t;
    EXPECT_LE(info->params.size(), static_cast<size_t>(control::kMaxParams)) << t;
  }
  EXPECT_EQ(control::findStrategy("no_such_law"), nullptr);
  EXPECT_TRUE(control::findStrategy("joint_pid")->joint_space);
  EXPECT_TRUE(control::findStrategy("joint_computed_torque")->joint_space);
  EXPECT_FALSE(control::findStrategy("impedance")->hybrid);
  // The flags come from the types: every explicit law and impact run in the hybrid framework.
  for (const char* t :
       {"proportional", "integral", "pi", "pd", "pd_filtered", "lowpass2", "impact"})
    EXPECT_TRUE(control::findStrategy(t)->hybrid) << t;
  for (const char* t : {"impedance", "impedance_ss", "cartesian_pd", "resolved_accel"})
    EXPECT_FALSE(control::findStrategy(t)->joint_space) << t;
}

TEST(StrategyRegistry, EveryDefaultLiesInsideItsRange) {
  for (const auto& info : control::strategies()) {
    for (const auto& spec : info.params) {
      std::string msg;
      EXPECT_TRUE(control::validateParam(spec, control::defaultValue(spec, 6), 6, msg))
          << info.type << "." << spec.name << ": " << msg;
      EXPECT_LT(spec.min, spec.max) << info.type << "." << spec.name;
      EXPECT_FALSE(spec.doc.empty()) << info.type << "." << spec.name;
    }
  }
}

TEST(StrategyRegistry, ParameterNamesFollowThePaper) {
  auto has = [](const char* t, const char* p) {
    return control::paramIndex(*control::findStrategy(t), p) >= 0;
  };
  for (const char* p : {"M", "C", "K"}) {
    EXPECT_TRUE(has("impedance", p));
    EXPECT_TRUE(has("impedance_ss", p));
  }
  for (const char* p : {"Ktheta", "Komega", "Ki", "gravcomp"}) EXPECT_TRUE(has("joint_pid", p));
  for (const char* p : {"Ktheta", "Komega"}) EXPECT_TRUE(has("joint_computed_torque", p));
  for (const char* p : {"Kp", "Kv", "obstacle", "rho0", "eta"})
    EXPECT_TRUE(has("resolved_accel", p));
}

void randomise(StrategyBench& b, std::mt19937& rng, bool singular) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vec6 q, qd, e;
  for (int i = 0; i < 6; ++i) {
    q[i] = 3 * u(rng);
    qd[i] = 2 * u(rng);
    e[i] = 0.05 * u(rng);
  }
  if (singular) q[4] = 0;  // wrist singularity
  b.setJoints(q, qd);
  b.holdCommands();
  b.s.pose_c.translation() += e.head<3>();
  b.s.pose_c.linear() = control::expRotation(e.tail<3>()) * b.s.pose.linear();
  for (int i = 0; i < 6; ++i) {
    b.s.xd_c[i] = 0.2 * u(rng);
    b.s.sig.mez_forc[i] = 20 * u(rng);
    b.s.sig.filter_forc[i] = 20 * u(rng);
    b.s.sig.fdot[i] = 100 * u(rng);
    b.s.sig.ref_forc[i] = 10 * u(rng);
    b.s.q_c[i] = q[i] + 0.05 * u(rng);
    b.s.qd_c[i] = u(rng);
    b.s.sig.shybrid.set(i, u(rng) > 0 ? control::AxisMode::kForce : control::AxisMode::kPosition);
  }
  b.s.tau_last = b.gravityTorque();
  b.s.t += b.s.dt;
}

TEST(StrategyRegistry, EveryUpdateIsFiniteAndAllocatesNothing) {
#if FORCELAB_COUNT_MALLOC
  // The counter must see a heap allocation inside its region (else this test could not fail).
  ASSERT_EQ(countAllocations([] {
              void* p = std::malloc(16);
              asm volatile("" : : "g"(p) : "memory");  // keep the pair from being elided
              std::free(p);
            }),
            1);
#endif
  for (const auto& info : control::strategies()) {
    StrategyBench b;
    // As the control stack sets it, so the free-axis law's mode-damping limit (a Cholesky factor
    // and an eigendecomposition each cycle) runs under the counter too.
    b.s.mode_damping_limit = 0.5 * control::sampledDampingBound(5) * 300;
    std::mt19937 rng(17);
    const control::ParamValues p = control::defaultParams(info, 6);
    auto st = info.make();  // construction and configure() may allocate
    st->configure(p, b.model);
    int bad = 0;
    const long n = countAllocations([&] {
      for (int k = 0; k < 200; ++k) {
        randomise(b, rng, k % 10 == 0);
        if (k % 50 == 0) st->reset(b.s, b.d);
        if (k % 37 == 0) st->setParams(p);
        VecJ tau = Vec6::Zero();
        st->update(b.s, b.d, tau);
        if (!tau.allFinite()) ++bad;
        control::InternalValues iv{};
        st->internals(iv);
      }
    });
    EXPECT_EQ(bad, 0) << info.type;
    EXPECT_EQ(n, 0) << info.type << " allocated in the control cycle";
  }
}

// makeStrategy validates against the law's gains table (a size, a range, a NaN) and says which
// gain; the control stack's live setParams refuses what the running law would not take, without
// allocating, and keeps the gains it had. The registry fits the run's fixed tables
// (kMaxStrategies; registry.cpp also checks it at compile time).
TEST(StrategyRegistry, InvalidGainsAreRefusedWhereTheyAreMadeAndInTheCycle) {
  StrategyBench b;
  const control::StrategyInfo& info = *control::findStrategy("integral");
  const int kfi = control::paramIndex(info, "Kfi");
  control::ParamValues p = control::defaultParams(info, 6);
  std::string err;
  EXPECT_TRUE(control::makeStrategy(info, p, b.model, err)) << err;
  control::ParamValues bad = p;
  bad.v[static_cast<std::size_t>(kfi)][2] = 5000;  // range [0, 1000]
  EXPECT_FALSE(control::makeStrategy(info, bad, b.model, err));
  EXPECT_EQ(err, "integral gain Kfi: found 5000; allowed a number in [0, 1000] 1/s");
  bad = p;
  bad.v[static_cast<std::size_t>(kfi)].resize(3);
  EXPECT_FALSE(control::makeStrategy(info, bad, b.model, err));
  EXPECT_EQ(err, "integral gain Kfi: found 3 values; allowed 6");
  bad = p;
  bad.n = 2;
  EXPECT_FALSE(control::makeStrategy(info, bad, b.model, err));
  EXPECT_NE(err.find("found 2 gains"), std::string::npos) << err;

  control::ControlStack st;
  control::StackConfig cfg;
  cfg.safety.torque_limit = b.model.torque_limit;
  ASSERT_EQ(st.configure(&b.model, cfg), "");
  st.swapStrategy(control::makeStrategy(info, p, b.model, err), &info, p);
  control::ParamValues nan = p;
  nan.v[static_cast<std::size_t>(kfi)][0] = std::nan("");
  bool applied = true;
  EXPECT_EQ(countAllocations([&] { applied = st.setParams(nan); }), 0);  // 0 when not counted
  EXPECT_FALSE(applied);
  EXPECT_EQ(st.params().v[static_cast<std::size_t>(kfi)], p.v[static_cast<std::size_t>(kfi)]);
  control::ParamValues more = p;
  more.v[static_cast<std::size_t>(kfi)].setConstant(7);
  EXPECT_TRUE(st.setParams(more));
  EXPECT_EQ(st.params().v[static_cast<std::size_t>(kfi)][4], 7);
  EXPECT_LE(control::strategies().size(), static_cast<std::size_t>(control::kMaxStrategies));
}

}  // namespace
}  // namespace forcelab::testing
