#pragma once
// A small pull parser over one JSON text, for the evaluation inputs. Samples
// may carry neighbours and map polylines that evaluation never reads; building
// a full nlohmann DOM for them dominates the run time on 100k samples, so the
// readers walk the text, keep the fields they need and skip the rest. Skipped
// values are still checked for well-formed structure (brackets, strings,
// literals, number characters). Errors are InputError naming the column.
#include <string>
#include <string_view>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse {

class JsonCursor {
 public:
  explicit JsonCursor(std::string_view text) : text_(text) {}

  // Objects: begin_object(), then next_key(key) until it returns false ('}').
  void begin_object();
  bool next_key(std::string& key);
  // Arrays: begin_array(), then next_element() until it returns false (']').
  void begin_array();
  bool next_element();

  bool peek_is(char c);   // next non-blank character is c
  bool peek_null();       // next value is the literal null (not consumed)
  std::string string_value(const std::string& field);
  // A string, or an integer written as a number (ids), as text.
  std::string id_value(const std::string& field);
  double number_value(const std::string& field);  // finite numbers only
  void skip_value();
  // Throws unless only blanks remain.
  void expect_end();

  // [[x, y], ...] into `out` (cleared first); `field` names it in errors.
  void points(const std::string& field, std::vector<Point2>& out);
  void trajectory(const std::string& field, Trajectory& out);
  void numbers(const std::string& field, std::vector<double>& out);

  [[noreturn]] void fail(const std::string& what) const;

 private:
  void skip_blanks();
  char next_char();  // after blanks; throws at end of text
  void expect(char c, const char* what);
  void skip_string();
  void skip_literal(std::string_view word);
  void skip_number();
  std::string_view text_;
  std::size_t pos_ = 0;
  // After begin_* the first element needs no comma.
  bool first_ = false;
};

}  // namespace trajfuse
