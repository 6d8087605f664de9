#include "predictor/sample_json.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <memory>

#include "predictor/json_io.hpp"

namespace trajfuse {

void append_json_string(std::string& out, const std::string& text) {
  // Ids and names are nearly always plain printable ASCII, which nlohmann
  // writes as is between quotes. Anything else (a quote, a backslash, a
  // control character, any byte >= 0x80) goes through nlohmann's own dump,
  // so its escapes and its refusal of invalid UTF-8 stay exactly the same.
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7F || c == '"' || c == '\\') {
      out += nlohmann::json(text).dump();
      return;
    }
  }
  out.push_back('"');
  out += text;
  out.push_back('"');
}

namespace {

// Printing a double with 17 significant digits (append_double, std::to_chars)
// takes 120-190 ns, and it was most of the serialiser's time. But a sample's
// numbers repeat across samples: a vehicle's position at one tick is in its
// own history 8 times, in its future 6 times and in the neighbour histories
// of every sample around it. So the text of recent values is kept in a
// direct-mapped table keyed by the bits; a hit copies the very characters
// to_chars made for those bits, so the output is unchanged.
class DoubleTextCache {
 public:
  DoubleTextCache() : slots_(std::make_unique<Slot[]>(kSlots)) {
    for (std::size_t i = 0; i < kSlots; ++i) slots_[i].bits = kEmpty;
  }
  void append(std::string& out, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    Slot& slot = slots_[(bits * 0x9E3779B97F4A7C15ULL) >> (64 - kLogSlots)];
    if (slot.bits != bits) {
      char text[32];
      const std::size_t n = format_double_chars(v, text);  // throws on non-finite, as the tree path does
      if (n > sizeof slot.text) {  // cannot happen for %.17g (24 chars at most); stay exact anyway
        out.append(text, n);
        return;
      }
      std::memcpy(slot.text, text, n);
      slot.length = static_cast<std::uint8_t>(n);
      slot.bits = bits;
    }
    out.append(slot.text, slot.length);
  }

 private:
  struct Slot {
    std::uint64_t bits;
    char text[24];
    std::uint8_t length;
  };
  static constexpr int kLogSlots = 15;  // 32768 slots, 1.3 MB: the positions of ~15 ticks of 1000 vehicles
  static constexpr std::size_t kSlots = std::size_t{1} << kLogSlots;
  // A NaN: never stored, since non-finite values are refused before.
  static constexpr std::uint64_t kEmpty = 0x7FF8000000000001ULL;
  std::unique_ptr<Slot[]> slots_;
};

void number(std::string& out, double v) {
  thread_local DoubleTextCache cache;
  cache.append(out, v);
}

// `"name":` for the fixed keys of the sample format (plain ASCII, no escapes).
void key(std::string& out, const char* name) {
  out.push_back('"');
  out += name;
  out += "\":";
}

void point(std::string& out, const Point2& p) {
  out.push_back('[');
  number(out, p.x());
  out.push_back(',');
  number(out, p.y());
  out.push_back(']');
}

void points(std::string& out, std::span<const Point2> pts) {
  out.push_back('[');
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) out.push_back(',');
    point(out, pts[i]);
  }
  out.push_back(']');
}

void pair(std::string& out, double a, double b) { point(out, Point2(a, b)); }

void neighbor(std::string& out, const Neighbor& n) {
  out.push_back('{');
  key(out, "id");
  append_json_string(out, n.id);
  out.push_back(',');
  key(out, "history");
  points(out, n.history);
  out.push_back(',');
  key(out, "heading");
  number(out, n.heading);
  out.push_back(',');
  key(out, "speed");
  number(out, n.speed);
  out.push_back(',');
  key(out, "size");
  pair(out, n.length, n.width);
  out.push_back('}');
}

void map_entry(std::string& out, const LaneCenterline& lane, const LaneCut* cut) {
  out.push_back('{');
  key(out, "lane");
  append_json_string(out, lane.lane);
  out.push_back(',');
  if (cut != nullptr) {
    key(out, "cut");
    out.push_back('[');
    number(out, cut->from);
    out.push_back(',');
    number(out, cut->to);
    out.push_back(',');
    number(out, cut->spacing);
    out.push_back(']');
  } else {
    key(out, "centerline");
    points(out, lane.points);
  }
  out.push_back('}');
}

}  // namespace

void append_sample_json(std::string& out, const Sample& s) { append_sample_json(out, s, {}); }

void append_sample_json(std::string& out, const Sample& s, std::span<const LaneCut* const> cuts) {
  // The members in sample_to_json's order (predictor/sample.cpp).
  out.push_back('{');
  key(out, "id");
  append_json_string(out, s.id);
  out += ",\"source\":";
  append_json_string(out, s.source);
  out += ",\"scene\":";
  append_json_string(out, s.scene);
  out += ",\"agent\":";
  append_json_string(out, s.agent);
  out += ",\"t\":";
  number(out, s.t);
  out += ",\"dt\":";
  number(out, s.dt);
  out += ",\"history\":";
  points(out, s.history);
  out += ",\"future\":";
  points(out, s.future);
  out += ",\"heading\":";
  number(out, s.heading);
  out += ",\"size\":";
  pair(out, s.length, s.width);
  out += ",\"neighbors\":[";
  for (std::size_t i = 0; i < s.neighbors.size(); ++i) {
    if (i) out.push_back(',');
    neighbor(out, s.neighbors[i]);
  }
  out += "],\"map\":[";
  for (std::size_t i = 0; i < s.map.size(); ++i) {
    if (i) out.push_back(',');
    map_entry(out, s.map[i], i < cuts.size() ? cuts[i] : nullptr);
  }
  out += "],\"ego_future\":";
  if (s.ego_future) {
    points(out, *s.ego_future);
  } else {
    out += "null";
  }
  out += ",\"regime\":";
  append_json_string(out, s.regime);
  out.push_back('}');
}

void write_sample_line(std::ostream& out, const Sample& s, std::string& buffer) {
  buffer.clear();
  append_sample_json(buffer, s);
  buffer.push_back('\n');
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

}  // namespace trajfuse
