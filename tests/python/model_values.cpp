// The C++ side of tests/python/test_model.py: the arm model's values computed straight from
// control/model (through the program's URDF loader), printed as JSON for Python to compare with
// forcelab.Model's. Independent of the binding's code (app/python/model_calls.hpp).
//   forcelab_model_values URDF q[0..n-1] qd[0..n-1] qdd[0..n-1] v[0..5]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/config/urdf_loader.hpp"
#include "control/model/arm_model.hpp"

namespace {

using namespace forcelab::control;

void matrix(const char* name, const Eigen::MatrixXd& a, bool last = false) {
  std::printf("\"%s\": [", name);
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    std::printf(r ? ", [" : "[");
    for (Eigen::Index c = 0; c < a.cols(); ++c) std::printf(c ? ", %.17g" : "%.17g", a(r, c));
    std::printf("]");
  }
  std::printf(last ? "]\n" : "],\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  std::string err;
  const auto desc = forcelab::app::loadArm(argv[1], forcelab::app::ArmRequest{}, err);
  if (!desc) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  const ArmModel m = buildModel(*desc);
  const int n = m.nj;
  if (argc != 2 + 3 * n + 6) {
    std::fprintf(stderr, "needs q, qd, qdd (%d each) and v (6)\n", n);
    return 2;
  }
  auto vec = [&](int first, int count) {
    Eigen::VectorXd v(count);
    for (int i = 0; i < count; ++i) v[i] = std::strtod(argv[first + i], nullptr);
    return v;
  };
  const VecJ q = vec(2, n), qd = vec(2 + n, n), qdd = vec(2 + 2 * n, n);
  const Vec6 v = vec(2 + 3 * n, 6);
  ArmData d = makeData(m);
  std::printf("{\n");
  fkj(m, d, q);
  matrix("fk_tool", d.tool_pose.matrix());
  matrix("fk_sensor", d.sensor_pose.matrix());
  matrix("fk_link0", d.link_pose[0].matrix());
  matrix("jacobian", d.J);
  rnea(m, d, q, qd, qdd, true);
  matrix("rnea", d.tau.transpose());
  rnea(m, d, q, qd, qdd, false);
  matrix("rnea_no_gravity", d.tau.transpose());
  gravity(m, d, q);
  matrix("gravity", d.g.transpose());
  massMatrix(m, d, q);
  matrix("mass_matrix", d.M);
  fkjij(m, d, q, Mat3::Identity());
  matrix("task_inverse", solveTaskTwist(d, v).transpose(), true);
  std::printf("}\n");
  return 0;
}
