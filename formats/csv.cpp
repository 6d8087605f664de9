#include "formats/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

// One record from `text` at `pos` (advanced past its line break); the number
// of line breaks consumed goes to `lines`. False on an unterminated quote.
bool next_record(std::string_view text, std::size_t& pos, std::vector<std::string>& fields, int& lines) {
  fields.assign(1, std::string());
  lines = 0;
  bool quoted = false;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"' && pos < text.size() && text[pos] == '"') {
        fields.back().push_back('"');
        ++pos;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++lines;
        fields.back().push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      ++lines;
      break;
    } else if (c == '\r' && (pos == text.size() || text[pos] == '\n')) {
      // CRLF (or a final CR) ends the record; the LF is taken next round.
    } else {
      fields.back().push_back(c);
    }
  }
  return !quoted;
}

}  // namespace

std::vector<std::string> split_csv_record(std::string_view record) {
  std::vector<std::string> fields;
  std::size_t pos = 0;
  int lines = 0;
  next_record(record, pos, fields, lines);
  return fields;
}

std::string csv_record(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out.push_back(',');
    append_csv_field(out, fields[i]);
  }
  return out;
}

CsvTable::CsvTable(const std::string& path, const std::vector<std::string>& required) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  parse(ss.str(), required);
}

CsvTable CsvTable::from_text(std::string_view text, const std::string& name,
                             const std::vector<std::string>& required) {
  CsvTable t;
  t.path_ = name;
  t.parse(text, required);
  return t;
}

void CsvTable::parse(std::string_view text, const std::vector<std::string>& required) {
  std::size_t pos = 0;
  int line = 1, used = 0;
  if (text.empty()) throw InputError(path_ + ":1: missing the header line");
  if (!next_record(text, pos, header_, used)) throw InputError(path_ + ":1: unterminated quoted field");
  for (std::size_t i = 0; i < header_.size(); ++i) columns_.emplace(header_[i], i);
  for (const auto& name : required) {
    if (!columns_.count(name)) throw InputError(path_ + ":1: the header has no column '" + name + "'");
  }
  line += used;
  std::vector<std::string> fields;
  while (pos < text.size()) {
    const int start = line;
    const bool closed = next_record(text, pos, fields, used);
    line += used;
    if (!closed) throw InputError(path_ + ":" + std::to_string(start) + ": unterminated quoted field");
    if (fields.size() == 1 && fields[0].empty()) continue;  // a blank line
    if (fields.size() != header_.size()) {
      throw InputError(path_ + ":" + std::to_string(start) + ": " + std::to_string(fields.size()) +
                       " fields, the header has " + std::to_string(header_.size()));
    }
    rows_.push_back(std::move(fields));
    lines_.push_back(start);
  }
}

const std::string& CsvTable::text(std::size_t row, const std::string& column) const {
  const auto it = columns_.find(column);
  if (it == columns_.end()) throw InputError(path_ + ":1: the header has no column '" + column + "'");
  return rows_[row][it->second];
}

double CsvTable::number(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    bad(row, column, s, "a number");
  }
  return v;
}

int CsvTable::integer(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) bad(row, column, s, "an integer");
  return v;
}

bool CsvTable::flag(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  if (s == "1" || s == "true") return true;
  if (s == "0" || s == "false") return false;
  bad(row, column, s, "0/1 or true/false");
}

void CsvTable::bad(std::size_t row, const std::string& column, const std::string& token,
                   const std::string& expected) const {
  throw InputError(path_ + ":" + std::to_string(lines_[row]) + ": column '" + column + "': '" + token + "' is not " +
                   expected);
}

}  // namespace trajfuse
