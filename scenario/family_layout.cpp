#include "scenario/family_layout.hpp"

#include <type_traits>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

void add_lane_flows(FamilyLayout& layout, const std::string& id, const std::string& from,
                    const std::string& to, double per_hour, int lanes) {
  if (per_hour <= 0) return;
  const double each = per_hour / lanes;
  // SUMO's flow "probability" is per second, so one flow delivers at most 3600/h.
  if (each > 3600.0) {
    throw InputError("traffic.demand: " + std::to_string(static_cast<int>(each)) +
                     " vehicles per hour per entry lane of '" + from + "' exceeds 3600");
  }
  for (int lane = 0; lane < lanes; ++lane) {
    layout.flows.push_back({lanes == 1 ? id : id + "_l" + std::to_string(lane), from, to, each,
                            lanes == 1 ? "best" : std::to_string(lane)});
  }
}

FamilyLayout layout_family(const Scenario& s) {
  return std::visit(
      [&](const auto& road) -> FamilyLayout {
        using R = std::decay_t<decltype(road)>;
        if constexpr (std::is_same_v<R, HighwayRoad>) {
          return layout_highway(road, s.traffic);
        } else if constexpr (std::is_same_v<R, StopAndGoRoad>) {
          return layout_stop_and_go(road, s.traffic);
        } else if constexpr (std::is_same_v<R, OnrampMergeRoad>) {
          return layout_onramp_merge(road, s.traffic);
        } else if constexpr (std::is_same_v<R, UrbanGridRoad>) {
          return layout_urban_grid(road, s.traffic);
        } else if constexpr (std::is_same_v<R, CurvesRoad>) {
          return layout_curves(road, s.traffic);
        } else if constexpr (std::is_same_v<R, RoundaboutRoad>) {
          return layout_roundabout(road, s.traffic);
        } else {
          throw InputError("an existing SUMO scenario has no built-in layout");
        }
      },
      s.road);
}

}  // namespace trajfuse::sim
