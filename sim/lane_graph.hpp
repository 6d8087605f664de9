#pragma once
// The lane topology of a SUMO network as a plain value (no libsumo), and the
// map context of a sample: the centrelines of every lane reachable within
// `range` metres ahead of the vehicle, following every successor (never the
// vehicle's own route), plus the other lanes of its own road.
#include <string>
#include <unordered_map>
#include <vector>

#include "formats/windows.hpp"
#include "predictor/lane_cut.hpp"
#include "scenario/sim_config.hpp"

namespace trajfuse::sim {

// SUMO names the lanes inside a junction ":<junction>_<n>_<i>".
inline bool is_internal_lane(const std::string& lane) { return !lane.empty() && lane.front() == ':'; }

struct LaneInfo {
  std::string id;
  std::string edge;
  std::vector<Point2> shape;            // centreline, in driving direction
  std::vector<std::string> successors;  // lanes a vehicle can enter from its end
  bool internal = false;                // a lane inside a junction
};

class LaneGraph : public MapProvider {
 public:
  LaneGraph() = default;
  LaneGraph(const std::vector<LaneInfo>& lanes, const MapConfig& config);

  // Lanes ordered by the distance along which they are reached, then id;
  // each clipped to the stretch within range and resampled every
  // `point_spacing` metres (both ends kept). Empty when `now.lane` is unknown.
  std::vector<LaneCenterline> lanes_ahead(const TrackPoint& now) const override;
  // The same, and in `cuts` (one per lane returned, same order) the cut each
  // was made with, for the compact samples file.
  std::vector<LaneCenterline> lanes_ahead(const TrackPoint& now, std::vector<LaneCut>* cuts) const;

  std::size_t size() const { return lanes_.size(); }
  // The full centreline of a lane, or null for an unknown id: what the
  // compact samples format stores once per lane (predictor/sample_compact.hpp).
  const std::vector<Point2>* shape(const std::string& lane) const;

 private:
  struct Lane {
    std::string id;
    std::vector<Point2> shape;
    std::vector<double> arc;   // cumulative length at each shape point
    std::vector<int> next;     // successor lane indices
    std::vector<int> siblings; // other lanes of the same (non-internal) edge
  };
  double project(const Lane& lane, const Point2& p) const;

  std::vector<Lane> lanes_;
  std::unordered_map<std::string, int> index_;
  MapConfig config_;
};

}  // namespace trajfuse::sim
