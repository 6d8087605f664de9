#pragma once
// SUMO "plain XML" networks (nodes, edges, connections, roundabouts) written
// by code and turned into a .net.xml by netconvert. Every built-in family
// describes its road this way; nothing generated is committed.
#include <string>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse::sim {

struct PlainNode {
  std::string id;
  Point2 pos;
  std::string type = "priority";  // or "traffic_light"
};

struct PlainEdge {
  std::string id;
  std::string from;
  std::string to;
  int lanes = 1;
  double speed = 13.89;       // m/s
  std::vector<Point2> shape;  // full geometry from `from` to `to`; empty = straight
  std::string spread = "right";  // "center": lanes centred on the shape
};

struct PlainConnection {
  std::string from;
  std::string to;
  int from_lane = 0;
  int to_lane = 0;
};

struct PlainRoundabout {
  std::vector<std::string> nodes;
  std::vector<std::string> edges;
};

struct PlainNetwork {
  std::vector<PlainNode> nodes;
  std::vector<PlainEdge> edges;
  std::vector<PlainConnection> connections;  // when given for an edge, the only ones it has
  std::vector<PlainRoundabout> roundabouts;
  std::vector<std::string> netconvert_options;  // family-specific, e.g. signal timing
};

// Writes <dir>/network.nod.xml, network.edg.xml and (when there are
// connections) network.con.xml.
void write_plain_network(const PlainNetwork& net, const std::string& dir);

// The netconvert command line that turns those files into `net_file`.
std::vector<std::string> netconvert_command(const PlainNetwork& net, const std::string& dir,
                                            const std::string& net_file);

// Points along a circular arc: from `start` with heading `heading` (rad),
// turning by `angle` (rad, > 0 left, < 0 right) on radius `radius`, spaced at
// most `step` apart, both ends included. `end_heading` receives the heading
// at the end.
std::vector<Point2> arc_points(const Point2& start, double heading, double radius, double angle,
                               double step, double* end_heading = nullptr);

}  // namespace trajfuse::sim
