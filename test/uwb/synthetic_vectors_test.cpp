// The noise-free vectors of ../shared/data/uwb/synthetic_tdoa_vectors.json
// (an independent numpy implementation) must be solved exactly.
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/crlb.hpp"
#include "rail_planner/uwb/robust_solver.hpp"
#include "rail_planner/uwb/taylor_solver.hpp"
#include "test_helpers.hpp"

namespace rail_planner::uwb {
namespace {

using nlohmann::json;

Eigen::MatrixXd anchorsOf(const json& c) {
  const auto& list = c.at("anchors");
  const auto dims = static_cast<Eigen::Index>(list.at(0).size());
  Eigen::MatrixXd anchors(dims, static_cast<Eigen::Index>(list.size()));
  for (std::size_t i = 0; i < list.size(); ++i) {
    for (Eigen::Index d = 0; d < dims; ++d) anchors(d, static_cast<Eigen::Index>(i)) = list[i][d].get<double>();
  }
  return anchors;
}

Eigen::VectorXd vectorOf(const json& v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
  return out;
}

Eigen::MatrixXd matrixOf(const json& m) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(m.size()), static_cast<Eigen::Index>(m.at(0).size()));
  for (std::size_t i = 0; i < m.size(); ++i) {
    for (std::size_t j = 0; j < m[i].size(); ++j) {
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m[i][j].get<double>();
    }
  }
  return out;
}

// Python's json writes Infinity / NaN (e.g. cond_G1 at the centre), which is not
// JSON; read those values as null.
json loadVectors(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::regex non_finite(R"((:\s*)-?(Infinity|NaN)\b)");
  return json::parse(std::regex_replace(buffer.str(), non_finite, "$1null"));
}

class SyntheticVectorsTest : public ::testing::Test {
 protected:
  void forEachTarget(const std::function<void(const std::string&, const Eigen::MatrixXd&,
                                              const TdoaMeasurement&, const json&)>& body) {
    RAIL_PLANNER_REQUIRE_SHARED(path, "uwb/synthetic_tdoa_vectors.json");
    const json vectors = loadVectors(path);
    int count = 0;
    for (const json& c : vectors.at("cases")) {
      const Eigen::MatrixXd anchors = anchorsOf(c);
      const Eigen::MatrixXd q = matrixOf(c.at("Q"));
      for (const json& target : c.at("targets")) {
        const TdoaMeasurement m = makeReferenceMeasurement(static_cast<int>(anchors.cols()),
                                                           vectorOf(target.at("r_noiseless")), q);
        SCOPED_TRACE(c.at("name").get<std::string>() + " at " + target.at("x_true").dump());
        body(c.at("name").get<std::string>(), anchors, m, target);
        ++count;
      }
    }
    EXPECT_GE(count, 14);
  }
};

TEST_F(SyntheticVectorsTest, RangeDifferencesMatchTheGenerator) {
  forEachTarget([](const std::string&, const Eigen::MatrixXd& anchors, const TdoaMeasurement& m,
                   const json& target) {
    test::expectNear(predictRangeDifferences(anchors, m.pairs, vectorOf(target.at("x_true"))),
                     m.range_diff_m, 1e-9);
  });
}

TEST_F(SyntheticVectorsTest, CrlbMatchesTheGenerator) {
  forEachTarget([](const std::string&, const Eigen::MatrixXd& anchors, const TdoaMeasurement& m,
                   const json& target) {
    const auto bound = tdoaCrlb(anchors, m, vectorOf(target.at("x_true")));
    ASSERT_TRUE(bound.has_value());
    test::expectNear(*bound, matrixOf(target.at("crlb")), 1e-12);
    EXPECT_NEAR(std::sqrt(bound->trace()), target.at("sqrt_trace_crlb").get<double>(), 1e-12);
  });
}

TEST_F(SyntheticVectorsTest, ChanSolvesExactlyOrReportsTheSingularCentre) {
  forEachTarget([](const std::string&, const Eigen::MatrixXd& anchors, const TdoaMeasurement& m,
                   const json& target) {
    const Eigen::VectorXd truth = vectorOf(target.at("x_true"));
    ChanSolver chan;
    chan.compute(anchors, m);
    if (target.contains("chan_ho_noiseless")) {
      if (target.at("chan_ho_noiseless").is_null()) {
        // The generator's stage 1 is singular here; ours must say so, not invent a point.
        EXPECT_EQ(chan.info(), SolverStatus::DegenerateGeometry);
        EXPECT_EQ(chan.result().position_m.size(), 0);
      } else {
        ASSERT_EQ(chan.info(), SolverStatus::Success) << chan.result().detail;
        test::expectNear(chan.result().position_m, vectorOf(target.at("chan_ho_noiseless")), 1e-6);
        test::expectNear(chan.result().position_m, truth, 1e-6);
        EXPECT_TRUE(chan.result().branch == SolverBranch::ChanHo ||
                    chan.result().branch == SolverBranch::ChanStage1);
      }
    } else {
      // Minimal anchors: the closed form, every valid root of the generator found.
      ASSERT_EQ(chan.info(), SolverStatus::Success) << chan.result().detail;
      EXPECT_EQ(chan.result().branch, SolverBranch::ChanMinimal);
      const json& expected = target.at("minimal_candidates");
      ASSERT_EQ(chan.candidates().size(), expected.size());
      for (const json& root : expected) {
        const Eigen::VectorXd x = vectorOf(root);
        bool found = false;
        for (const ChanCandidate& candidate : chan.candidates()) {
          found = found || (candidate.position_m - x).norm() < 1e-6;
        }
        EXPECT_TRUE(found) << "root " << root.dump() << " missing";
      }
      // The prior (the anchors' bounding box) picks the true root.
      test::expectNear(chan.result().position_m, truth, 1e-6);
    }
  });
}

TEST_F(SyntheticVectorsTest, RobustSolvesEveryTargetExactly) {
  forEachTarget([](const std::string&, const Eigen::MatrixXd& anchors, const TdoaMeasurement& m,
                   const json& target) {
    RobustSolver robust;
    robust.compute(anchors, m);
    ASSERT_EQ(robust.info(), SolverStatus::Success) << robust.result().detail;
    const Eigen::VectorXd truth = vectorOf(target.at("x_true"));
    test::expectNear(robust.result().position_m, truth, 1e-7);
    if (target.contains("chan_robust_noiseless")) {
      test::expectNear(robust.result().position_m, vectorOf(target.at("chan_robust_noiseless")), 1e-7);
    }
    EXPECT_LT(robust.result().residual, 1e-10);
    EXPECT_TRUE(robust.result().covariance.allFinite());
  });
}

TEST_F(SyntheticVectorsTest, RobustAtTheCentreUsesTheClosedForm) {
  forEachTarget([](const std::string& name, const Eigen::MatrixXd& anchors, const TdoaMeasurement& m,
                   const json& target) {
    if (!target.contains("chan_robust_branch") || target.at("chan_ho_noiseless").is_null() == false) return;
    (void)name;
    RobustSolver robust;
    robust.compute(anchors, m);
    EXPECT_EQ(toString(robust.result().branch), target.at("chan_robust_branch").get<std::string>());
  });
}

TEST_F(SyntheticVectorsTest, TaylorFromTheCentroidConvergesToTheTruth) {
  forEachTarget([](const std::string&, const Eigen::MatrixXd& anchors, const TdoaMeasurement& m,
                   const json& target) {
    if (m.size() == anchors.rows()) return;  // minimal sets can have two exact solutions
    TaylorSolver taylor;
    taylor.compute(anchors, m);
    ASSERT_EQ(taylor.info(), SolverStatus::Success) << taylor.result().detail;
    test::expectNear(taylor.result().position_m, vectorOf(target.at("x_true")), 1e-6);
    EXPECT_GT(taylor.result().iterations, 0);
  });
}

}  // namespace
}  // namespace rail_planner::uwb
