#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <Eigen/Core>

namespace rail_planner::test {

/// The shared data folder (../shared/data), or empty when it is absent.
inline std::string sharedDataDir() {
  const std::filesystem::path dir(SHARED_DATA_DIR);
  return std::filesystem::is_directory(dir) ? dir.string() : std::string();
}

/// Path of a file under ../shared/data; empty when it is absent.
inline std::string sharedDataFile(const std::string& relative) {
  const std::filesystem::path path = std::filesystem::path(SHARED_DATA_DIR) / relative;
  return std::filesystem::exists(path) ? path.string() : std::string();
}

/// A shipped config file under config/.
inline std::string configFile(const std::string& relative) {
  return (std::filesystem::path(TEST_DATA_DIR) / relative).string();
}

/// EXPECT that two Eigen objects agree element-wise within tolerance.
template <typename A, typename B>
void expectNear(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tolerance) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      EXPECT_NEAR(a(i, j), b(i, j), tolerance) << "at (" << i << ", " << j << ")";
    }
  }
}

}  // namespace rail_planner::test

/// Skip the test, visibly, when a file of ../shared/data is absent.
#define RAIL_PLANNER_REQUIRE_SHARED(path_var, relative)                                \
  const std::string path_var = ::rail_planner::test::sharedDataFile(relative);         \
  if (path_var.empty()) {                                                              \
    GTEST_SKIP() << "shared data file ../shared/data/" << (relative)                   \
                 << " is absent (clone with ../shared beside the project to run this)"; \
  }
