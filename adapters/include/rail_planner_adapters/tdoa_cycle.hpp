#pragma once

#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"
#include "rail_planner_adapters/expected.hpp"

namespace rail_planner_adapters {

/// One robot's TDOA cycle on the core's side: the measurement the solvers take
/// (pair indices are columns of the anchor table), whose it is and when.
struct RobotTdoaCycle {
  rail_planner::common::RobotId robot = 0;
  rail_planner::common::Time time = 0.0;  ///< plan time, >= 0
  rail_planner::uwb::TdoaMeasurement measurement;
};

/**
 * A cycle as the messages carry it (TdoaCycle, tdoa_cycle_t): anchor ids, and
 * the covariance either as m variances (independent pairs) or as the full
 * m×m matrix, row-major.
 */
struct TdoaCycleFields {
  rail_planner::common::RobotId robot = 0;
  rail_planner::common::Time time = 0.0;
  std::vector<int> anchor_a;
  std::vector<int> anchor_b;
  std::vector<double> range_diff_m;   ///< d_B − d_A
  std::vector<double> covariance_m2;  ///< m variances or m*m entries
};

/**
 * Checks a message's cycle and maps its anchor ids to the table's columns.
 * @param fields the message's content
 * @param anchors the anchors the planner is configured with
 * @return the cycle, or why not: no pairs, arrays of different lengths, an
 *         anchor id that is not in the table, a pair of one anchor with itself,
 *         a range difference or covariance entry that is not finite, a
 *         covariance of neither m nor m*m values, a variance <= 0, a full
 *         covariance that is not symmetric positive definite, a time that is
 *         not finite or before the plan epoch
 */
Expected<RobotTdoaCycle> toTdoaCycle(const TdoaCycleFields& fields, const rail_planner::uwb::AnchorTable& anchors);

/**
 * The message form of a cycle: anchor ids from the table; the covariance as m
 * variances when it is diagonal, else all m*m entries.
 * @param cycle the cycle (pair indices are columns of `anchors`)
 * @param anchors the anchor table
 * @return the fields, or why not: a column outside the table, sizes that do
 *         not match, and the content checks of toTdoaCycle
 */
Expected<TdoaCycleFields> toFields(const RobotTdoaCycle& cycle, const rail_planner::uwb::AnchorTable& anchors);

}  // namespace rail_planner_adapters
