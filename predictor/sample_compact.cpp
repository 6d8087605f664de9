#include "predictor/sample_compact.hpp"

#include <cmath>
#include <cstring>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/lane_cut.hpp"
#include "predictor/sample_json.hpp"
#include "predictor/zstd_stream.hpp"

namespace trajfuse {

namespace {

// zstd level 3 (its default) with a 2^24-byte (16 MB) window: a city tick
// of hundreds of vehicles is several MB of text, and the window must reach
// the previous tick, where most of a sample's histories were written already
// (on acosta, 2^24 gives 19 % less than zstd's default 2^21 and as much as
// 2^27, which would cost every reader 128 MB).
constexpr int kLevel = 3;
constexpr int kWindowLog = 24;

std::string lane_key(const std::string& scene, const std::string& lane) { return scene + '\n' + lane; }

bool same_bits(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Point2)) == 0);
}

double finite_number(const nlohmann::json& j, const char* field) {
  if (!j.is_number()) throw InputError(std::string("field '") + field + "' must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(std::string("field '") + field + "' is not finite");
  return v;
}

}  // namespace

bool skip_compact_record(std::string_view line) {
  const auto start = line.find_first_not_of(" \t");
  if (start == std::string_view::npos) return false;
  line.remove_prefix(start);
  if (line.starts_with("{\"lane_shape\":")) return true;
  if (!line.starts_with("{\"format\":")) return false;
  if (line.find(std::string("\"") + kCompactSamplesFormat + "\"") == std::string_view::npos) {
    throw InputError("field 'format' is not " + std::string(kCompactSamplesFormat) + ", the format this trajfuse reads");
  }
  return true;
}

CompactSampleWriter::CompactSampleWriter(std::ostream& out, LaneShapeLookup shapes)
    : zstd_(std::make_unique<ZstdWriter>(out, kLevel, kWindowLog)), shapes_(std::move(shapes)) {
  nlohmann::ordered_json header;
  header["format"] = kCompactSamplesFormat;
  header["samples"] = "trajfuse.samples/1";
  put(dump_json(header));
}

CompactSampleWriter::~CompactSampleWriter() = default;

void CompactSampleWriter::put(const std::string& line) {
  zstd_->write(line);
  zstd_->write("\n");
}

const CompactSampleWriter::Lane* CompactSampleWriter::lane(const std::string& scene, const std::string& id) {
  const std::string key = lane_key(scene, id);
  const auto it = lanes_.find(key);
  if (it != lanes_.end()) return &it->second;
  const std::vector<Point2>* shape = shapes_ ? shapes_(id) : nullptr;
  if (shape == nullptr || shape->size() < 2) return nullptr;
  nlohmann::ordered_json j;
  j["lane_shape"] = {{"scene", scene}, {"lane", id}, {"points", points_to_json(*shape)}};
  put(dump_json(j));
  Lane& l = lanes_[key];
  l.shape = *shape;
  l.arc = arc_lengths(l.shape);
  return &l;
}

void CompactSampleWriter::write(const Sample& s, const std::vector<LaneCut>& cuts) {
  cut_of_entry_.assign(s.map.size(), nullptr);
  for (std::size_t i = 0; i < s.map.size() && i < cuts.size(); ++i) {
    const LaneCenterline& c = s.map[i];
    const LaneCut& cut = cuts[i];
    // JSON has no negative zero that reads back as one (nlohmann reads "-0"
    // as the integer 0): such a cut keeps its points.
    if (cut.lane != c.lane || std::signbit(cut.from) || std::signbit(cut.to) || std::signbit(cut.spacing)) continue;
    const Lane* l = lane(s.scene, c.lane);
    if (l == nullptr) continue;
    // Store the cut only when the reader's recomputation gives these very
    // bits; anything else keeps its points, so reading is always exact.
    if (!same_bits(cut_polyline(l->shape, l->arc, cut.from, cut.to, cut.spacing), c.points)) continue;
    cut_of_entry_[i] = &cut;
  }
  // Straight into one reused string (predictor/sample_json.hpp): the JSON
  // tree cost more than SUMO's whole stepping.
  line_.clear();
  append_sample_json(line_, s, cut_of_entry_);
  line_.push_back('\n');
  zstd_->write(line_);
}

void CompactSampleWriter::finish() { zstd_->finish(); }

bool CompactSampleDecoder::consume(nlohmann::json& j) {
  if (const auto f = j.find("format"); f != j.end()) {
    if (!f->is_string() || f->get<std::string>() != kCompactSamplesFormat) {
      throw InputError("field 'format' is " + f->dump() + "; this trajfuse reads " + kCompactSamplesFormat);
    }
    lanes_.clear();
    return true;
  }
  if (const auto l = j.find("lane_shape"); l != j.end()) {
    if (!l->is_object() || !l->contains("lane") || !(*l)["lane"].is_string() || !l->contains("points")) {
      throw InputError("field 'lane_shape' must be {\"scene\", \"lane\", \"points\"}");
    }
    const std::string scene = l->contains("scene") && (*l)["scene"].is_string() ? (*l)["scene"].get<std::string>() : "";
    Lane lane;
    lane.shape = points_from_json((*l)["points"], "lane_shape.points");
    if (lane.shape.size() < 2) throw InputError("field 'lane_shape.points' needs at least 2 points");
    lane.arc = arc_lengths(lane.shape);
    lanes_[lane_key(scene, (*l)["lane"].get<std::string>())] = std::move(lane);
    return true;
  }
  const auto m = j.find("map");
  if (m == j.end() || !m->is_array()) return false;
  const std::string scene = j.contains("scene") && j["scene"].is_string() ? j["scene"].get<std::string>() : "";
  for (auto& entry : *m) {
    if (!entry.is_object() || !entry.contains("cut")) continue;
    const auto& cut = entry["cut"];
    if (!cut.is_array() || cut.size() != 3) throw InputError("field 'map.cut' must be [from, to, spacing]");
    const double from = finite_number(cut[0], "map.cut"), to = finite_number(cut[1], "map.cut"),
                 spacing = finite_number(cut[2], "map.cut");
    // The point count is (to - from) / spacing: refuse a cut that would
    // allocate without bound.
    if (!(spacing > 0) || !(to >= from) || (to - from) / spacing > 1e5) {
      throw InputError("field 'map.cut' must have from <= to and a spacing > 0 giving at most 1e5 points");
    }
    if (!entry.contains("lane") || !entry["lane"].is_string()) throw InputError("field 'map.lane' must be a string");
    const auto it = lanes_.find(lane_key(scene, entry["lane"].get<std::string>()));
    if (it == lanes_.end()) {
      throw InputError("field 'map.cut' refers to lane '" + entry["lane"].get<std::string>() +
                       "' of scene '" + scene + "', whose lane_shape is not given earlier in the file");
    }
    const auto pts = cut_polyline(it->second.shape, it->second.arc, from, to, spacing);
    nlohmann::json centerline = nlohmann::json::array();
    for (const auto& p : pts) centerline.push_back({p.x(), p.y()});
    entry.erase("cut");
    entry["centerline"] = std::move(centerline);
  }
  return false;
}

}  // namespace trajfuse
