# One cycle of UWB TDOA measurements of one robot's tag. Published on
# `uwb/tdoa`. Pair k is the range difference d_B - d_A between the tag's
# distances to anchor anchor_b[k] and anchor anchor_a[k] (the UTIL dataset's
# idA,idB,tdoa_meas convention). Anchor ids are those of the anchor table the
# planner is configured with.

Header header         # stamp: when the cycle was measured; frame_id: the anchors' frame
int64 robot_id

int32[] anchor_a      # m pairs: the three arrays have the same length m >= 1
int32[] anchor_b      # anchor_b[k] != anchor_a[k]
float64[] range_diff_m  # d_B - d_A, metres

# The measurement covariance Q in m^2, either
#  * m values: the variances of independent pairs (Q diagonal), > 0, or
#  * m*m values: the full Q, row-major, symmetric positive definite (pairs that
#    share an anchor, or chained differences, are correlated).
float64[] covariance_m2
