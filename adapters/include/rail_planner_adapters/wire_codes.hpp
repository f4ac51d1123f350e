#pragma once

namespace rail_planner_adapters {

/**
 * The numeric codes the ROS messages and the LCM types share (RobotStatus /
 * robot_state_t, ReservedPath / reservation_t). Both adapters convert through
 * the plain *Fields structs with these codes, so each mapping to a core enum
 * exists once; each adapter checks at compile time that its message
 * constants equal them.
 */
namespace wire {

// What a robot reports (RobotStatus.status, robot_state_t.status).
inline constexpr int kConditionOk = 0;
inline constexpr int kConditionFault = 1;
inline constexpr int kConditionCleared = 2;
inline constexpr int kConditionLate = 3;

// Where it says it is (RobotStatus.location, robot_state_t.location).
inline constexpr int kLocationUnknown = 0;
inline constexpr int kLocationAtStation = 1;
inline constexpr int kLocationOnSegment = 2;

// A reservation's status (coordination::RobotStatus).
inline constexpr int kStatusPlanned = 0;
inline constexpr int kStatusHeld = 1;
inline constexpr int kStatusFaulted = 2;
inline constexpr int kStatusStranded = 3;
inline constexpr int kStatusNoRoute = 4;

// How it came about (coordination::Strategy).
inline constexpr int kStrategyInitial = 0;
inline constexpr int kStrategyDelayWaiting = 1;
inline constexpr int kStrategyReplanning = 2;
inline constexpr int kStrategyForced = 3;
inline constexpr int kStrategyHold = 4;
inline constexpr int kStrategyJoint = 5;
inline constexpr int kStrategyFollowOrder = 6;

}  // namespace wire
}  // namespace rail_planner_adapters
