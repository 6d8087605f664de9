#pragma once
// The .rou.xml of a built-in family: vehicle types (cars, assertive cars,
// trucks, with the scenario's driver imperfection) in one distribution, and
// the family's flows drawing from it.
#include <string>

#include "scenario/family_layout.hpp"
#include "scenario/scenario.hpp"

namespace trajfuse::sim {

// The vehicle type id an inserted ego uses in built-in families.
inline constexpr const char* kCarType = "car";

std::string routes_xml(const Scenario& s, const FamilyLayout& layout);

}  // namespace trajfuse::sim
