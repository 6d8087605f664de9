#include "eval/evaluation_input.hpp"

#include <cmath>
#include <fstream>
#include <memory>

#include "eval/evaluation_json.hpp"
#include "common/hash.hpp"
#include "predictor/json_io.hpp"
#include "predictor/errors.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/validation.hpp"
#include "predictor/sample_compact.hpp"
#include "predictor/zstd_stream.hpp"

namespace trajfuse {

std::string InputFile::where(std::size_t i) const {
  if (path.empty()) return "<in-process " + role + ">";
  if (i < lines.size() && lines[i] > 0) return path + ":" + std::to_string(lines[i]);
  return path;
}

namespace {

[[noreturn]] void missing(const char* field) {
  throw InputError(std::string("missing field '") + field + "'");
}

// Calls `on_line(text, line_number)` for every non-blank line, hashing every
// byte of the file on the way. Reads in large blocks: getline on 100k long
// lines is measurably slower. A zstd-compressed file (the compact samples,
// predictor/sample_compact.hpp) is decompressed block by block; the hash is
// of the file's own bytes.
template <class OnLine>
std::string for_each_line(const std::string& path, OnLine on_line) {
  check_input_file(path, "input");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  Sha256 hash;
  std::string carry;
  std::vector<char> block(1 << 22);
  int line = 0;
  std::unique_ptr<ZstdReader> zstd;
  std::string decoded;
  // The longest line is the JSONL readers' (predictor/json_io.hpp): a file
  // without newlines is refused once that much is held, not read whole.
  auto too_long = [&](std::string_view text) {
    if (text.size() > kMaxJsonlLineBytes) {
      throw InputError(path + ":" + std::to_string(line + 1) + ": " + jsonl_line_too_long_message());
    }
  };
  auto emit = [&](std::string_view text) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string_view::npos) return;
    try {
      on_line(text, line);
    } catch (const InputError& e) {
      throw InputError(path + ":" + std::to_string(line) + ": " + e.what());
    }
  };
  auto split = [&](std::string_view chunk) {
    std::size_t start = 0;
    for (std::size_t nl = chunk.find('\n'); nl != std::string_view::npos; nl = chunk.find('\n', start)) {
      if (carry.empty()) {
        too_long(chunk.substr(start, nl - start));  // a decompressed block may hold a whole long line
        emit(chunk.substr(start, nl - start));
      } else {
        carry.append(chunk.substr(start, nl - start));
        too_long(carry);
        emit(carry);
        carry.clear();
      }
      start = nl + 1;
    }
    carry.append(chunk.substr(start));
    too_long(carry);
  };
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) break;
    std::string_view chunk(block.data(), got);
    hash.update(chunk);
    if (line == 0 && carry.empty() && !zstd && has_zstd_magic(chunk)) zstd = std::make_unique<ZstdReader>();
    if (!zstd) {
      split(chunk);
      continue;
    }
    // Decoded a step at a time (predictor/zstd_stream.hpp): a block of zstd
    // can stand for gigabytes, which the line limit then stops.
    std::size_t used = 0;
    do {
      decoded.clear();
      try {
        used += zstd->feed(chunk.substr(used), decoded);
      } catch (const InputError& e) {
        throw InputError(path + ": " + e.what() + " after line " + std::to_string(line));
      }
      split(decoded);
    } while (used < chunk.size() || zstd->more_output());
  }
  if (in.bad()) throw InputError(path + ": read failed");
  if (zstd && !zstd->at_frame_end()) {
    throw InputError(path + ": truncated zstd stream (the file ends inside a compressed frame, after line " +
                     std::to_string(line) + ")");
  }
  if (!carry.empty()) emit(carry);
  return hash.hex_digest();
}

void check_same_length(const Trajectory& a, const Trajectory& b, const char* what) {
  if (a.rows() != b.rows()) throw InputError(std::string(what));
}

}  // namespace

// The optional fields collision warnings read (eval/warnings_offline.hpp);
// false when `key` is none of them. A null value means "not given".
static bool parse_warning_field(JsonCursor& c, const std::string& key, EvalSample& s) {
  thread_local std::vector<double> pair;
  auto two_numbers = [&](const char* field) {
    c.numbers(field, pair);
    if (pair.size() != 2) c.fail(std::string("field '") + field + "' must hold 2 numbers");
  };
  if (key == "agent") {
    if (!c.peek_null()) s.agent = c.id_value("agent");
    else c.skip_value();
  } else if (key == "t") {
    s.t = c.number_value("t");
  } else if (key == "heading") {
    if (!c.peek_null()) s.heading = c.number_value("heading");
    else c.skip_value();
  } else if (key == "size") {
    if (c.peek_null()) {
      c.skip_value();
      return true;
    }
    two_numbers("size");
    check_size(pair[0], pair[1], "size");
    s.length = pair[0];
    s.width = pair[1];
  } else if (key == "ego_future") {
    if (c.peek_null()) {
      c.skip_value();
      return true;
    }
    s.ego_future.emplace();
    c.points("ego_future", *s.ego_future);
    check_points(*s.ego_future, "ego_future");
  } else if (key == "ego") {
    if (!c.peek_null()) s.ego = c.id_value("ego");
    else c.skip_value();
  } else if (key == "ego_now") {
    if (c.peek_null()) {
      c.skip_value();
      return true;
    }
    two_numbers("ego_now");
    check_coordinate(pair[0], "ego_now");
    check_coordinate(pair[1], "ego_now");
    s.ego_now = Point2(pair[0], pair[1]);
  } else if (key == "ego_heading") {
    if (!c.peek_null()) s.ego_heading = c.number_value("ego_heading");
    else c.skip_value();
  } else if (key == "ego_size") {
    if (c.peek_null()) {
      c.skip_value();
      return true;
    }
    two_numbers("ego_size");
    if (!(pair[0] > 0 && pair[1] > 0)) c.fail("field 'ego_size' must hold a positive length and width");
    s.ego_size = std::array<double, 2>{pair[0], pair[1]};
  } else {
    return false;
  }
  return true;
}

EvalSample parse_eval_sample(std::string_view line) {
  JsonCursor c(line);
  EvalSample s;
  bool has_id = false, has_history = false, has_future = false;
  std::string key;
  c.begin_object();
  while (c.next_key(key)) {
    if (key == "id") {
      s.id = c.id_value("id");
      has_id = true;
    } else if (key == "history") {
      c.points("history", s.history);
      has_history = true;
    } else if (key == "future") {
      c.points("future", s.future);
      has_future = true;
    } else if (key == "dt") {
      s.dt = c.number_value("dt");
      if (!(s.dt > 0)) c.fail("field 'dt' must be positive");
    } else if (key == "regime" && !c.peek_null()) {
      s.regime = c.string_value("regime");
    } else if (key == "source" && !c.peek_null()) {
      s.source = c.string_value("source");
    } else if (key == "scene" && !c.peek_null()) {
      s.scene = c.string_value("scene");
    } else if (parse_warning_field(c, key, s)) {
      // read into s
    } else {
      c.skip_value();
    }
  }
  c.expect_end();
  if (!has_id) missing("id");
  if (!has_history) missing("history");
  if (!has_future) missing("future");
  check_points(s.history, "history");
  check_points(s.future, "future");
  return s;
}

namespace {

// A list of [T][2] trajectories. Parsed into a reused scratch list, then the
// modes are allocated once: growing a vector of 520-byte fixed-capacity
// trajectories dominated the read time of 100k predictions.
void read_modes(JsonCursor& c, std::vector<Trajectory>& modes) {
  if (!c.peek_is('[')) c.fail("field 'modes' must be a non-empty list");
  thread_local std::vector<Trajectory> scratch;
  static const std::string modes_field = "modes";
  c.begin_array();
  std::size_t k = 0;
  while (c.next_element()) {
    if (scratch.size() <= k) scratch.emplace_back();
    c.trajectory(modes_field, scratch[k++]);
  }
  modes.assign(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k));
}

// K-mode validation shared by predictions and K-mode fused records: K >= 1,
// one probability a mode (implied 1 for a single mode), equal lengths,
// bounded coordinates.
void check_modes(const std::vector<Trajectory>& modes, std::vector<double>& probs, bool has_probs) {
  if (modes.empty()) throw InputError("field 'modes' must be a non-empty list");
  if (!has_probs) {
    if (modes.size() != 1) throw InputError("missing field 'probs' for a multi-mode prediction");
    probs = {1.0};
  }
  if (probs.size() != modes.size()) throw InputError("field 'probs' must have one number per mode");
  for (const auto& m : modes) check_same_length(m, modes.front(), "modes differ in length");
  check_probs(probs);
  for (const auto& m : modes) {
    for (Eigen::Index t = 0; t < m.rows(); ++t) {
      if (std::abs(m(t, 0)) > kMaxCoordinate || std::abs(m(t, 1)) > kMaxCoordinate) {
        check_coordinate(std::abs(m(t, 0)) > kMaxCoordinate ? m(t, 0) : m(t, 1), "modes");
      }
    }
  }
}

}  // namespace

Prediction parse_prediction(std::string_view line) {
  JsonCursor c(line);
  Prediction p;
  bool has_id = false, has_modes = false, has_probs = false;
  std::string key;
  c.begin_object();
  while (c.next_key(key)) {
    if (key == "id") {
      p.id = c.id_value("id");
      has_id = true;
    } else if (key == "modes") {
      read_modes(c, p.modes);
      has_modes = true;
    } else if (key == "probs") {
      c.numbers("probs", p.probs);
      has_probs = true;
    } else {
      c.skip_value();
    }
  }
  c.expect_end();
  if (!has_id) missing("id");
  if (!has_modes) missing("modes");
  check_modes(p.modes, p.probs, has_probs);
  return p;
}

FusedRecord parse_fused_record(std::string_view line) {
  JsonCursor c(line);
  FusedRecord r;
  bool has_id = false, has_weights = false, has_fused = false, has_baseline = false, has_modes = false,
       has_probs = false;
  std::string key;
  thread_local std::vector<double> weights;
  c.begin_object();
  while (c.next_key(key)) {
    if (key == "id") {
      r.id = c.id_value("id");
      has_id = true;
    } else if (key == "weights") {
      c.numbers("weights", weights);
      if (weights.size() < kNumFusionCandidates || weights.size() > kMaxFusionCandidates) {
        c.fail("field 'weights' must hold 6 numbers (C_0..C_5), 7 (and the follow candidate), 8 (and the two "
               "sharp turns), 9 (follow and sharp turns) or up to " + std::to_string(kMaxFusionCandidates) +
               " (and the baseline's other modes)");
      }
      r.weights.fill(0.0);
      for (std::size_t k = 0; k < weights.size(); ++k) r.weights[k] = weights[k];
      r.weight_count = static_cast<int>(weights.size());
      has_weights = true;
    } else if (key == "candidates") {
      c.begin_array();
      while (c.next_element()) r.candidates.push_back(c.string_value("candidates"));
    } else if (key == "fused") {
      c.trajectory("fused", r.fused);
      has_fused = true;
    } else if (key == "baseline") {
      c.trajectory("baseline", r.baseline);
      has_baseline = true;
    } else if (key == "modes") {  // K-mode fusion (fuse --all-modes)
      read_modes(c, r.modes);
      has_modes = true;
    } else if (key == "probs") {
      c.numbers("probs", r.probs);
      has_probs = true;
    } else {
      c.skip_value();
    }
  }
  c.expect_end();
  if (!has_id) missing("id");
  if (!has_weights) missing("weights");
  if (!has_fused) missing("fused");
  if (!has_baseline) missing("baseline");
  if (!r.candidates.empty() && static_cast<int>(r.candidates.size()) != r.weight_count) {
    throw InputError("field 'candidates' names " + std::to_string(r.candidates.size()) + " candidates for " +
                     std::to_string(r.weight_count) + " weights");
  }
  check_same_length(r.fused, r.baseline, "fields 'fused' and 'baseline' differ in length");
  if (has_probs && !has_modes) throw InputError("field 'probs' without 'modes'");
  if (has_modes) {
    check_modes(r.modes, r.probs, has_probs);
    check_same_length(r.modes.front(), r.fused, "fields 'modes' and 'fused' differ in length");
  }
  return r;
}

SampleSet read_eval_samples(const std::string& path) {
  SampleSet set;
  set.file.role = "samples";
  set.file.path = path;
  // One history length, horizon and dt for the whole file: a record of
  // another shape would be scored against a different question.
  ShapeCheck shape;
  set.file.sha256 = for_each_line(path, [&](std::string_view text, int line) {
    if (skip_compact_record(text)) return;  // the compact file's header and lane shapes
    set.records.push_back(parse_eval_sample(text));
    set.file.lines.push_back(line);
    shape.history(set.records.back().history.size());
    shape.future(set.records.back().future.size());
    shape.dt(set.records.back().dt);
  });
  return set;
}

PredictionSet read_prediction_set(const std::string& name, const std::string& path) {
  PredictionSet set;
  set.name = name;
  set.file.role = name == "baseline" ? "baseline" : "predictions:" + name;
  set.file.path = path;
  ShapeCheck shape;
  set.file.sha256 = for_each_line(path, [&](std::string_view text, int line) {
    set.records.push_back(parse_prediction(text));
    set.file.lines.push_back(line);
    shape.prediction(static_cast<std::size_t>(set.records.back().modes.front().rows()));
  });
  return set;
}

FusedSet read_fused_set(const std::string& path) {
  FusedSet set;
  set.file.role = "fused";
  set.file.path = path;
  set.file.sha256 = for_each_line(path, [&](std::string_view text, int line) {
    set.records.push_back(parse_fused_record(text));
    set.file.lines.push_back(line);
  });
  return set;
}

EvalSample eval_sample_from(const Sample& s) {
  EvalSample e;
  e.id = s.id;
  e.dt = s.dt;
  e.history = s.history;
  e.future = s.future;
  e.regime = s.regime;
  e.source = s.source;
  e.scene = s.scene;
  e.agent = s.agent;
  e.t = s.t;
  e.heading = s.heading;
  e.length = s.length;
  e.width = s.width;
  e.ego_future = s.ego_future;
  return e;
}

}  // namespace trajfuse
