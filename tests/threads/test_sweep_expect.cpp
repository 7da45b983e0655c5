// A sweep classified by its base scenario's expectations (classify: expectations): a point that
// fails one is failed_expectation, results.csv has a column per expectation (the value
// measured), and a spec that asks for it on a base without expectations is invalid.
#include <gtest/gtest.h>

#include <string>

#include "app/sweep/results.hpp"
#include "common/run_forcelab.hpp"

namespace ft = forcelab::testing;

namespace {

// The default press for 3 s (settled by 2.1 s) with one expectation, 10 N within 0.5 N over the
// last 0.5 s; the axis is the force a full deflection commands: 20 N gives the expected 10 N, 30 N
// gives 15 N (the same deflection 0.5), which fails it by 5 N (far beyond the 0.1 N noise).
const std::string kBase =
    "duration: 3.0\n"
    "input:\n  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}\n"
    "expect:\n  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.5}\n";

std::string spec(const std::string& classify) {
  return "scenario: base.yaml\naxes:\n  teleop.max_force: [20, 30]\n  sensor.noise: [0.1]\n"
         "map: {x: teleop.max_force, y: sensor.noise}\n" +
         classify;
}

}  // namespace

TEST(SweepExpect, PointsAreClassifiedByTheBaseScenariosExpectations) {
  ft::TempDir d;
  ft::writeText(d.file("base.yaml"), ft::scenarioText(kBase));
  ft::writeText(d.file("spec.yaml"), spec("classify: expectations\n"));
  const auto r =
      ft::runForcelab("sweep '" + d.file("spec.yaml") + "' --out '" + d.file("o") + "' --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  forcelab::app::sweep::Results res;
  std::string err;
  const std::string text = ft::readText(d.file("o/results.csv"));
  ASSERT_TRUE(forcelab::app::sweep::parseResults(text, "results.csv", res, err)) << err;
  ASSERT_EQ(res.rows.size(), 2u);
  EXPECT_EQ(res.rows[0].cls, forcelab::app::analysis::Outcome::kSettled);
  EXPECT_EQ(res.rows[1].cls, forcelab::app::analysis::Outcome::kFailedExpectation);
  // The header has the expectation's column before `reason`; each row its measured value.
  EXPECT_NE(text.find(",z.first_contact,expect[0],reason\n"), std::string::npos) << text;
  const std::string row0 = text.substr(text.find('\n') + 1);
  const auto cells0 = forcelab::app::sweep::splitCsv(row0.substr(0, row0.find('\n')));
  const auto head = forcelab::app::sweep::splitCsv(text.substr(0, text.find('\n')));
  ASSERT_EQ(cells0.size(), head.size());
  EXPECT_NEAR(std::stod(cells0[head.size() - 2]), 10.0, 0.5);
  const std::string row1 = text.substr(text.find('\n', text.find('\n') + 1) + 1);
  const auto cells1 = forcelab::app::sweep::splitCsv(row1.substr(0, row1.find('\n')));
  EXPECT_NEAR(std::stod(cells1[head.size() - 2]), 15.0, 0.5);
  // Without classify the same points are only settled or not: the expectations are not read.
  ft::writeText(d.file("plain.yaml"), spec(""));
  const auto p =
      ft::runForcelab("sweep '" + d.file("plain.yaml") + "' --out '" + d.file("p") + "'");
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(ft::readText(d.file("p/results.csv")).find("expect["), std::string::npos);
  EXPECT_EQ(ft::readText(d.file("p/results.csv")).find("failed_expectation"), std::string::npos);
}

TEST(SweepExpect, ClassifyingByExpectationsNeedsABaseWithThem) {
  ft::TempDir d;
  ft::writeText(d.file("base.yaml"), ft::scenarioText("duration: 2.0\n"));
  ft::writeText(d.file("spec.yaml"), spec("classify: expectations\n"));
  const auto r = ft::runForcelab("sweep '" + d.file("spec.yaml") + "' --out '" + d.file("o") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(d.file("spec.yaml") + ":6: key 'classify': found expectations, but the "
                                             "base scenario"),
            std::string::npos)
      << r.err;
  ft::writeText(d.file("bad.yaml"), spec("classify: outcomes\n"));
  const auto b = ft::runForcelab("sweep '" + d.file("bad.yaml") + "' --out '" + d.file("b") + "'");
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find("key 'classify': found outcomes; allowed metrics or expectations"),
            std::string::npos)
      << b.err;
}
