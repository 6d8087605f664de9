#pragma once
// The compact samples file (`samples.jsonl.zst`, format
// trajfuse.samples-compact/1, docs/architecture.md "File formats"): one zstd
// stream of JSON lines,
//   {"format":"trajfuse.samples-compact/1","samples":"trajfuse.samples/1"}   first, once per written file
//   {"lane_shape":{"scene":S,"lane":L,"points":[[x,y],...]}}                 a lane's full centreline, once
//   a trajfuse.samples/1 sample whose map entries may be {"lane":L,"cut":[from,to,spacing]}
// A cut entry stands for the points predictor/lane_cut.hpp makes from the
// lane's stored shape, bit for bit, so reading gives back exactly the sample
// that was written. Most of a sample's bytes were map points cut anew for
// every vehicle (unique numbers that no compressor shrinks much); everything
// else (a neighbour's history is another sample's history) is repeated text
// that zstd's window finds.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>


#include "predictor/lane_cut.hpp"
#include "predictor/sample.hpp"

namespace trajfuse {

class ZstdWriter;

inline constexpr const char* kCompactSamplesFormat = "trajfuse.samples-compact/1";

// The full centreline of a lane of the network the samples were cut from, or
// null when unknown (its map entries are then written as points).
using LaneShapeLookup = std::function<const std::vector<Point2>*(const std::string& lane)>;

// For readers that parse sample lines themselves (trajfuse evaluate): true
// for the compact file's header and lane records, which carry no sample;
// throws InputError on a header of another format version. Their cut map
// entries are left as they are, so such a reader must not need the map.
bool skip_compact_record(std::string_view line);

class CompactSampleWriter {
 public:
  CompactSampleWriter(std::ostream& out, LaneShapeLookup shapes);
  ~CompactSampleWriter();
  CompactSampleWriter(const CompactSampleWriter&) = delete;
  CompactSampleWriter& operator=(const CompactSampleWriter&) = delete;

  // `cuts`: how the sample's map entries were cut (LaneCut::lane names the
  // entry's lane; entries without a matching cut, in order, keep their points).
  void write(const Sample& sample, const std::vector<LaneCut>& cuts);
  void finish();  // ends the zstd stream; call before committing the file

 private:
  struct Lane {
    std::vector<Point2> shape;
    std::vector<double> arc;
  };
  const Lane* lane(const std::string& scene, const std::string& id);
  void put(const std::string& line);

  std::unique_ptr<ZstdWriter> zstd_;
  LaneShapeLookup shapes_;
  std::map<std::string, Lane> lanes_;  // "scene\nlane" -> shape written
  std::string line_;                         // reused for every sample
  std::vector<const LaneCut*> cut_of_entry_;  // per map entry: its cut, or null (points)
};

// Reads the compact file's non-sample records and turns its cut map entries
// back into points. Fed every JSON line of a samples file in order;
// concatenated compact files are fine (each header starts a new lane table).
class CompactSampleDecoder {
 public:
  // True when `j` was a header or lane record (consumed, not a sample);
  // otherwise rewrites its cut map entries in place. Throws InputError
  // naming the field.
  bool consume(nlohmann::json& j);

 private:
  struct Lane {
    std::vector<Point2> shape;
    std::vector<double> arc;
  };
  std::map<std::string, Lane> lanes_;
};

}  // namespace trajfuse
