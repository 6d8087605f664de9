#pragma once
// ego.sample_radius (docs/scenarios.md): keep only the samples whose target
// is within a radius of the ego at the sample's time, so a data set is about
// the vehicles that interact with it (the ego-future ablation,
// docs/baselines.md). The ego's own samples are always left out: their
// ego_future is their own future.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "formats/tracks_csv.hpp"
#include "predictor/sample.hpp"

namespace trajfuse::sim {

class EgoSampleFilter {
 public:
  // `tracks` (of one run, one scene) must outlive the filter. Agents "<ego>"
  // and "<ego>~k" are the ego.
  EgoSampleFilter(const TrackSet& tracks, std::string ego_id, double radius);

  // True when the target's recorded centre at the sample's time is within
  // the radius (inclusive) of the ego's; false when either has no point then.
  bool keep(const Sample& s) const;

 private:
  bool is_ego(const std::string& agent) const;

  const TrackSet& tracks_;
  std::string ego_id_;
  double radius_;
  std::unordered_map<std::string, std::size_t> by_agent_;
  std::vector<std::size_t> ego_tracks_;
};

}  // namespace trajfuse::sim
