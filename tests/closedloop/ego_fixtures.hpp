#pragma once
// The ego of the controller and tick tests: a 4.5 m x 1.8 m car at the
// origin, heading +x, at speed `v`.
#include "closedloop/ego_controller.hpp"

namespace trajfuse::sim::test_fixtures {

inline EgoSituation ego_at_origin(double v) {
  EgoSituation s;
  s.speed = v;
  s.length = 4.5;
  s.width = 1.8;
  return s;
}

}  // namespace trajfuse::sim::test_fixtures
