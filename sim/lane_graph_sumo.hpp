#pragma once
// Reads the lane topology of the running SUMO network through libsumo.
#include <vector>

#include "sim/lane_graph.hpp"
#include "sim/session.hpp"

namespace trajfuse::sim {

// Every lane that passenger cars may use, with its shape and its successors
// (through junction-internal lanes where the network has them).
std::vector<LaneInfo> read_sumo_lanes(const SumoSession& session);

}  // namespace trajfuse::sim
