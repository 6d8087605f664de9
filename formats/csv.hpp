#pragma once
// The one CSV reader of trajfuse (RFC 4180): fields separated by commas,
// a field in double quotes may hold commas, line breaks and doubled quotes,
// records end at CRLF or LF. Tables are read by header name, so no reader
// assumes a column order; every error names file, line and column. The
// writer's side is append_csv_field (formats/csv_field.hpp).
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "formats/csv_field.hpp"

namespace trajfuse {

// The fields of one record (a line without its line break; quotes as RFC 4180).
std::vector<std::string> split_csv_record(std::string_view record);

// One line of fields written as RFC 4180 asks (no line break).
std::string csv_record(const std::vector<std::string>& fields);

// A whole CSV file: a header, then records of as many fields. Blank lines are
// skipped. InputError naming file:line for a missing header, a missing
// required column, a record of the wrong width or an unterminated quote.
class CsvTable {
 public:
  CsvTable(const std::string& path, const std::vector<std::string>& required);
  // The same from text already read; `name` stands for the file in messages.
  static CsvTable from_text(std::string_view text, const std::string& name, const std::vector<std::string>& required);

  std::size_t size() const { return rows_.size(); }
  const std::vector<std::string>& header() const { return header_; }
  bool has_column(const std::string& column) const { return columns_.count(column) > 0; }
  int line(std::size_t row) const { return lines_[row]; }  // 1-based line the record starts on

  const std::string& text(std::size_t row, const std::string& column) const;
  // Typed fields: InputError "file:line: column 'c': 'token' is not a number" and so on.
  double number(std::size_t row, const std::string& column) const;  // finite
  int integer(std::size_t row, const std::string& column) const;
  bool flag(std::size_t row, const std::string& column) const;      // 0/1 or true/false

 private:
  CsvTable() = default;
  void parse(std::string_view text, const std::vector<std::string>& required);
  [[noreturn]] void bad(std::size_t row, const std::string& column, const std::string& token,
                        const std::string& expected) const;

  std::string path_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> columns_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
};

}  // namespace trajfuse
