#pragma once

// The configuration generator of the config-space solver: one PIBT step
// (priority inheritance with backtracking) under LaCAM's constraints, on a
// compact copy of the track graph. Internal to planning/.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning::internal {

inline constexpr std::uint32_t kNoRobot = std::numeric_limits<std::uint32_t>::max();
inline constexpr std::uint32_t kUnreachable = std::numeric_limits<std::uint32_t>::max();

/// The track as steps see it: compressed adjacency, parked stations cut out.
/// begin()/end() list the stations a robot may step to (a one-way segment
/// only its way: track::Adjacent::drivable); distancesTo() searches the
/// reverse of those steps.
class StepGraph {
 public:
  /// @param map the track
  /// @param parked per station, 1 when a parked robot holds it (empty: none)
  /// @param closed per segment, 1 when closed track (empty: none)
  StepGraph(const track::TrackMap& map, const std::vector<std::uint8_t>& parked,
            const std::vector<std::uint8_t>& closed = {});

  std::size_t size() const { return offsets_.size() - 1; }
  bool blocked(common::StationIndex v) const { return blocked_[v] != 0; }
  const common::StationIndex* begin(common::StationIndex v) const { return &neighbours_[offsets_[v]]; }
  const common::StationIndex* end(common::StationIndex v) const { return &neighbours_[offsets_[v + 1]]; }
  std::size_t degree(common::StationIndex v) const { return offsets_[v + 1] - offsets_[v]; }
  /// True when a robot may step from → to (joined, that way allowed, neither parked).
  bool canStep(common::StationIndex from, common::StationIndex to) const {
    for (const common::StationIndex* u = begin(from); u != end(from); ++u) {
      if (*u == to) return true;
    }
    return false;
  }

  /// Breadth-first step counts to `goal` (kUnreachable where none).
  std::vector<std::uint32_t> distancesTo(common::StationIndex goal) const;

 private:
  std::vector<std::uint32_t> offsets_;
  std::vector<common::StationIndex> neighbours_;
  /// The reverse steps (who may step to v), for distancesTo(); only filled when
  /// the map has one-way segments (otherwise they are the steps themselves).
  std::vector<std::uint32_t> in_offsets_;
  std::vector<common::StationIndex> in_neighbours_;
  std::vector<std::uint8_t> blocked_;
};

/// "Robot `robot` goes to `station` in this step": one LaCAM constraint.
struct StepConstraint {
  std::uint32_t robot = 0;
  common::StationIndex station = common::kNoStation;
};

/**
 * PIBT with constraints. generate() fills the next configuration: the
 * constrained robots first (any clash: failure), then each robot in priority
 * order that is not yet placed, pushing the robots in its way recursively.
 * Rules: one robot per station, no swap over a segment, following allowed,
 * no ring of robots all moving at once.
 */
class PibtGenerator {
 public:
  /// @param graph the steps' graph; referenced
  /// @param distances per robot, the step distances to its goal; referenced
  /// @param goals per robot; referenced
  /// @param swap the swap rule (LaCAM2, Okumura IJCAI 2023): a robot that
  ///        meets another head-on in a lane backs out with it to a branch
  PibtGenerator(const StepGraph& graph, const std::vector<std::vector<std::uint32_t>>& distances,
                const std::vector<common::StationIndex>& goals, bool swap = true);

  /// @return false when the constraints cannot be met (then `to` is garbage)
  bool generate(const std::vector<common::StationIndex>& from, const std::vector<std::uint32_t>& order,
                const std::vector<StepConstraint>& constraints, std::mt19937_64& random,
                std::vector<common::StationIndex>& to);

 private:
  bool place(std::uint32_t robot, std::uint32_t pusher);
  bool closesRing(std::uint32_t robot, common::StationIndex target) const;
  bool assign(std::uint32_t robot, common::StationIndex target);
  std::uint64_t nextTie();
  bool deadEndForSwap(common::StationIndex u, common::StationIndex previous) const;
  bool swapRequired(std::uint32_t pusher, std::uint32_t puller, common::StationIndex v_pusher,
                    common::StationIndex v_puller) const;
  bool swapPossible(common::StationIndex v_pusher, common::StationIndex v_puller) const;
  std::uint32_t swapPartner(std::uint32_t robot, common::StationIndex best) const;

  const StepGraph& graph_;
  const std::vector<std::vector<std::uint32_t>>& distances_;
  const std::vector<common::StationIndex>* goals_;
  bool swap_;
  std::vector<std::uint32_t> occupied_now_;   ///< per station: robot there before the step
  std::vector<std::uint32_t> occupied_next_;  ///< per station: robot there after the step
  std::vector<common::StationIndex> touched_;  ///< stations of occupied_next_ to clear
  const std::vector<common::StationIndex>* from_ = nullptr;
  std::vector<common::StationIndex>* to_ = nullptr;
  std::uint64_t tie_state_ = 0;  ///< random tie-breaks among equally good stations
  bool failed_ = false;
};

}  // namespace rail_planner::planning::internal
