#pragma once
// A sample's JSON line written straight into a string, without the
// nlohmann tree of sample_to_json: a city run writes hundreds of thousands
// of samples, and building then printing the tree (a few hundred small
// allocations a sample) cost 2.7x SUMO's own stepping (issue 19,
// bench/README.md "City scale"). The text is byte for byte
// dump_json(sample_to_json(s)) (tests/predictor/test_sample_json.cpp checks
// it on randomised samples), so every file written this way is the one the
// tree path wrote.
#include <ostream>
#include <span>
#include <string>

#include "predictor/lane_cut.hpp"
#include "predictor/sample.hpp"

namespace trajfuse {

// Appends dump_json(sample_to_json(s)) to `out` (no newline). Throws
// InputError on a non-finite number, like dump_json; `out` then holds a
// partial line, which the caller drops (writers clear it per sample).
void append_sample_json(std::string& out, const Sample& s);

// The compact form's sample line (predictor/sample_compact.hpp): map entry i
// is written as {"lane": L, "cut": [from, to, spacing]} when cuts[i] is not
// null, as its points otherwise. `cuts` is empty or has one entry per map entry.
void append_sample_json(std::string& out, const Sample& s, std::span<const LaneCut* const> cuts);

// One JSONL line: the sample's text and '\n' written to `out` in one call,
// built in `buffer` (kept by the caller and reused, so that a city run does
// not allocate a line per sample).
void write_sample_line(std::ostream& out, const Sample& s, std::string& buffer);

// A JSON string as nlohmann's dump() writes it (its escapes; invalid UTF-8
// throws its type_error, as the tree path did).
void append_json_string(std::string& out, const std::string& text);

}  // namespace trajfuse
