#pragma once
// What a built-in family compiles to before SUMO sees it: a plain network,
// the traffic flows over it, and the main route an inserted ego follows.
#include <string>
#include <vector>

#include "scenario/plain_network.hpp"
#include "scenario/scenario.hpp"

namespace trajfuse::sim {

// Vehicles entering at `from` and leaving at `to` (SUMO routes each one),
// Poisson-like with `per_hour` vehicles per hour on average.
struct Flow {
  std::string id;
  std::string from;
  std::string to;
  double per_hour = 0.0;
  std::string depart_lane = "best";
};

struct FamilyLayout {
  PlainNetwork network;
  std::vector<Flow> flows;
  std::vector<std::string> main_route;  // connected edges, entry to exit
};

// The layout of a built-in family (not Family::kSumo).
FamilyLayout layout_family(const Scenario& s);

// One family each (sim/family_*.cpp).
FamilyLayout layout_highway(const HighwayRoad& road, const Traffic& traffic);
FamilyLayout layout_stop_and_go(const StopAndGoRoad& road, const Traffic& traffic);
FamilyLayout layout_onramp_merge(const OnrampMergeRoad& road, const Traffic& traffic);
FamilyLayout layout_urban_grid(const UrbanGridRoad& road, const Traffic& traffic);
FamilyLayout layout_curves(const CurvesRoad& road, const Traffic& traffic);
FamilyLayout layout_roundabout(const RoundaboutRoad& road, const Traffic& traffic);

// Splits `per_hour` evenly over `lanes` flows, one departing on each lane,
// so that no flow asks for more than one vehicle a second.
void add_lane_flows(FamilyLayout& layout, const std::string& id, const std::string& from,
                    const std::string& to, double per_hour, int lanes);

}  // namespace trajfuse::sim
