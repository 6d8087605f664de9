#include "predictor/sample.hpp"

#include <cmath>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/validation.hpp"
#include "predictor/sample_reader.hpp"
#include "predictor/sample_json.hpp"

namespace trajfuse {

namespace {

const nlohmann::json& field(const nlohmann::json& j, const char* name) {
  auto it = j.find(name);
  if (it == j.end()) throw InputError(std::string("missing field '") + name + "'");
  return *it;
}

double number(const nlohmann::json& j, const std::string& name) {
  if (!j.is_number()) throw InputError("field '" + name + "' must be a number");
  double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError("field '" + name + "' is not finite");
  return v;
}

std::string string_field(const nlohmann::json& j, const char* name) {
  const auto& v = field(j, name);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  throw InputError(std::string("field '") + name + "' must be a string");
}

void size_from_json(const nlohmann::json& j, double& length, double& width) {
  if (!j.is_array() || j.size() != 2) throw InputError("field 'size' must be [length, width]");
  length = number(j[0], "size");
  width = number(j[1], "size");
  check_size(length, width, "size");
}

}  // namespace

std::size_t Prediction::most_probable_index() const {
  std::size_t best = 0;
  for (std::size_t k = 1; k < probs.size(); ++k) {
    if (probs[k] > probs[best]) best = k;
  }
  return best;
}

const Trajectory& Prediction::most_probable() const { return modes.at(most_probable_index()); }

std::vector<Point2> points_from_json(const nlohmann::json& j, const std::string& name) {
  if (!j.is_array()) throw InputError("field '" + name + "' must be a list of [x, y] points");
  std::vector<Point2> pts;
  pts.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& p = j[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      throw InputError("field '" + name + "' point " + std::to_string(i) + " must be [x, y]");
    }
    double x = p[0].get<double>(), y = p[1].get<double>();
    if (!std::isfinite(x) || !std::isfinite(y)) {
      throw InputError("field '" + name + "' point " + std::to_string(i) + " is not finite");
    }
    pts.emplace_back(x, y);
  }
  check_points(pts, name);
  return pts;
}

nlohmann::ordered_json points_to_json(std::span<const Point2> pts) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& p : pts) a.push_back({p.x(), p.y()});
  return a;
}

nlohmann::ordered_json trajectory_to_json(const Trajectory& t) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < t.rows(); ++i) a.push_back({t(i, 0), t(i, 1)});
  return a;
}

Trajectory trajectory_from_json(const nlohmann::json& j, const std::string& name) {
  std::vector<Point2> pts = points_from_json(j, name);
  if (pts.size() > static_cast<std::size_t>(kMaxSteps)) {
    throw InputError("field '" + name + "' has more than " + std::to_string(kMaxSteps) + " points");
  }
  Trajectory t(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) t.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return t;
}

Sample sample_from_json(const nlohmann::json& j) {
  Sample s;
  s.id = string_field(j, "id");
  s.source = j.contains("source") ? string_field(j, "source") : "";
  s.scene = j.contains("scene") ? string_field(j, "scene") : "";
  s.agent = j.contains("agent") ? string_field(j, "agent") : "";
  s.t = j.contains("t") ? number(j["t"], "t") : 0.0;
  s.dt = j.contains("dt") ? number(j["dt"], "dt") : 0.5;
  if (!(s.dt > 0)) throw InputError("field 'dt' must be positive");
  s.history = points_from_json(field(j, "history"), "history");
  s.future = j.contains("future") ? points_from_json(j["future"], "future") : std::vector<Point2>{};
  s.heading = j.contains("heading") && !j["heading"].is_null() ? number(j["heading"], "heading") : 0.0;
  if (j.contains("size") && !j["size"].is_null()) size_from_json(j["size"], s.length, s.width);
  if (j.contains("neighbors") && !j["neighbors"].is_null()) {
    const auto& ns = j["neighbors"];
    if (!ns.is_array()) throw InputError("field 'neighbors' must be a list");
    for (const auto& n : ns) {
      Neighbor nb;
      nb.id = string_field(n, "id");
      nb.history = points_from_json(field(n, "history"), "neighbors.history");
      nb.heading = n.contains("heading") ? number(n["heading"], "neighbors.heading") : 0.0;
      nb.speed = n.contains("speed") ? number(n["speed"], "neighbors.speed") : 0.0;
      if (n.contains("size")) size_from_json(n["size"], nb.length, nb.width);
      s.neighbors.push_back(std::move(nb));
    }
  }
  if (j.contains("map") && !j["map"].is_null()) {
    const auto& m = j["map"];
    if (!m.is_array()) throw InputError("field 'map' must be a list of lanes");
    for (const auto& lane : m) {
      if (!lane.is_object()) throw InputError("field 'map' entries must be objects");
      LaneCenterline c;
      c.lane = lane.contains("lane") ? string_field(lane, "lane") : "";
      c.points = points_from_json(field(lane, "centerline"), "map.centerline");
      s.map.push_back(std::move(c));
    }
  }
  if (j.contains("ego_future") && !j["ego_future"].is_null()) {
    s.ego_future = points_from_json(j["ego_future"], "ego_future");
  }
  if (j.contains("regime") && j["regime"].is_string()) s.regime = j["regime"].get<std::string>();
  return s;
}

nlohmann::ordered_json sample_to_json(const Sample& s) {
  nlohmann::ordered_json j;
  j["id"] = s.id;
  j["source"] = s.source;
  j["scene"] = s.scene;
  j["agent"] = s.agent;
  j["t"] = s.t;
  j["dt"] = s.dt;
  j["history"] = points_to_json(s.history);
  j["future"] = points_to_json(s.future);
  j["heading"] = s.heading;
  j["size"] = {s.length, s.width};
  nlohmann::ordered_json ns = nlohmann::ordered_json::array();
  for (const auto& n : s.neighbors) {
    nlohmann::ordered_json nj;
    nj["id"] = n.id;
    nj["history"] = points_to_json(n.history);
    nj["heading"] = n.heading;
    nj["speed"] = n.speed;
    nj["size"] = {n.length, n.width};
    ns.push_back(std::move(nj));
  }
  j["neighbors"] = std::move(ns);
  nlohmann::ordered_json m = nlohmann::ordered_json::array();
  for (const auto& lane : s.map) {
    nlohmann::ordered_json lj;
    lj["lane"] = lane.lane;
    lj["centerline"] = points_to_json(lane.points);
    m.push_back(std::move(lj));
  }
  j["map"] = std::move(m);
  j["ego_future"] = s.ego_future ? points_to_json(*s.ego_future) : nlohmann::ordered_json(nullptr);
  j["regime"] = s.regime;
  return j;
}

Prediction prediction_from_json(const nlohmann::json& j) {
  Prediction p;
  p.id = string_field(j, "id");
  const auto& modes = field(j, "modes");
  if (!modes.is_array() || modes.empty()) throw InputError("field 'modes' must be a non-empty list");
  for (const auto& m : modes) p.modes.push_back(trajectory_from_json(m, "modes"));
  if (j.contains("probs")) {
    const auto& probs = j["probs"];
    if (!probs.is_array() || probs.size() != p.modes.size()) {
      throw InputError("field 'probs' must have one number per mode");
    }
    for (const auto& v : probs) p.probs.push_back(number(v, "probs"));
    check_probs(p.probs);
  } else if (p.modes.size() == 1) {
    p.probs = {1.0};
  } else {
    throw InputError("missing field 'probs' for a multi-mode prediction");
  }
  for (const auto& m : p.modes) {
    if (m.rows() != p.modes.front().rows()) throw InputError("modes differ in length");
  }
  return p;
}

nlohmann::ordered_json prediction_to_json(const Prediction& p) {
  nlohmann::ordered_json j;
  j["id"] = p.id;
  nlohmann::ordered_json modes = nlohmann::ordered_json::array();
  for (const auto& m : p.modes) modes.push_back(trajectory_to_json(m));
  j["modes"] = std::move(modes);
  j["probs"] = p.probs;
  return j;
}

namespace {
// `check(record, shape)` applies the shape of the file (configured or taken
// from its first record); ids must be unique within the file.
template <class T, class Parse, class Check>
std::vector<T> read_jsonl(const std::string& path, const SampleShape& shape, Parse parse, Check check) {
  JsonlReader reader(path);
  std::vector<T> out;
  ShapeCheck shape_check(shape);
  UniqueIds ids;
  nlohmann::json j;
  while (reader.next(j)) {
    try {
      out.push_back(parse(j));
      check(out.back(), shape_check);
      ids.add(out.back().id, reader.line_number());
    } catch (const InputError& e) {
      throw InputError(reader.where() + ": " + e.what());
    }
  }
  return out;
}
}  // namespace

std::vector<Sample> read_samples(const std::string& path, const SampleShape& shape) {
  // Any samples file: JSONL, zstd-compressed, or compact (predictor/sample_reader.hpp),
  // every record checked against the file's shape (predictor/validation.hpp), ids unique.
  SampleReader reader(path);
  std::vector<Sample> out;
  ShapeCheck check(shape);
  UniqueIds ids;
  Sample s;
  while (reader.next(s)) {
    try {
      check.history(s.history.size());
      check.future(s.future.size());
      check.dt(s.dt);
      ids.add(s.id, reader.line_number());
    } catch (const InputError& e) {
      throw InputError(reader.where() + ": " + e.what());
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Prediction> read_predictions(const std::string& path, const SampleShape& shape) {
  return read_jsonl<Prediction>(path, shape, prediction_from_json, [](const Prediction& p, ShapeCheck& c) {
    for (const auto& m : p.modes) c.prediction(static_cast<std::size_t>(m.rows()));
  });
}

void write_samples(const std::string& path, const std::vector<Sample>& samples) {
  AtomicFileWriter w(path);
  std::string line;
  for (const auto& s : samples) write_sample_line(w.stream(), s, line);
  w.commit();
}

void write_predictions(const std::string& path, const std::vector<Prediction>& predictions) {
  AtomicFileWriter w(path);
  for (const auto& p : predictions) w.stream() << dump_json(prediction_to_json(p)) << '\n';
  w.commit();
}

}  // namespace trajfuse
