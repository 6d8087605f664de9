#include "eval/evaluation_json.hpp"

#include <charconv>
#include <cmath>

#include "predictor/errors.hpp"

namespace trajfuse {

void JsonCursor::fail(const std::string& what) const {
  throw InputError("column " + std::to_string(pos_ + 1) + ": " + what);
}

void JsonCursor::skip_blanks() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') break;
    ++pos_;
  }
}

char JsonCursor::next_char() {
  skip_blanks();
  if (pos_ >= text_.size()) fail("malformed JSON (unexpected end of line)");
  return text_[pos_];
}

void JsonCursor::expect(char c, const char* what) {
  if (next_char() != c) fail(std::string("malformed JSON (expected ") + what + ")");
  ++pos_;
}

bool JsonCursor::peek_is(char c) { return next_char() == c; }

bool JsonCursor::peek_null() { return next_char() == 'n'; }

void JsonCursor::begin_object() {
  expect('{', "'{'");
  first_ = true;
}

bool JsonCursor::next_key(std::string& key) {
  if (next_char() == '}') {
    ++pos_;
    first_ = false;
    return false;
  }
  if (!first_) expect(',', "',' or '}'");
  first_ = false;
  if (next_char() != '"') fail("malformed JSON (expected a key)");
  key = string_value("key");
  expect(':', "':'");
  return true;
}

void JsonCursor::begin_array() {
  expect('[', "'['");
  first_ = true;
}

bool JsonCursor::next_element() {
  if (next_char() == ']') {
    ++pos_;
    first_ = false;
    return false;
  }
  if (!first_) expect(',', "',' or ']'");
  first_ = false;
  return true;
}

namespace {
void append_utf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}
}  // namespace

std::string JsonCursor::string_value(const std::string& field) {
  if (next_char() != '"') fail("field '" + field + "' must be a string");
  ++pos_;
  std::string out;
  auto hex4 = [&]() {
    if (pos_ + 4 > text_.size()) fail("malformed JSON (short \\u escape)");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = text_[pos_++];
      v <<= 4;
      if (h >= '0' && h <= '9') v |= static_cast<unsigned>(h - '0');
      else if (h >= 'a' && h <= 'f') v |= static_cast<unsigned>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F') v |= static_cast<unsigned>(h - 'A' + 10);
      else fail("malformed JSON (bad \\u escape)");
    }
    return v;
  };
  while (true) {
    if (pos_ >= text_.size()) fail("malformed JSON (unterminated string)");
    const char c = text_[pos_++];
    if (c == '"') return out;
    if (static_cast<unsigned char>(c) < 0x20) fail("malformed JSON (control character in string)");
    if (c != '\\') {
      out.push_back(c);
      continue;
    }
    if (pos_ >= text_.size()) fail("malformed JSON (unterminated string)");
    const char e = text_[pos_++];
    switch (e) {
      case '"': out.push_back('"'); break;
      case '\\': out.push_back('\\'); break;
      case '/': out.push_back('/'); break;
      case 'b': out.push_back('\b'); break;
      case 'f': out.push_back('\f'); break;
      case 'n': out.push_back('\n'); break;
      case 'r': out.push_back('\r'); break;
      case 't': out.push_back('\t'); break;
      case 'u': {
        unsigned cp = hex4();
        if (cp >= 0xD800 && cp < 0xDC00) {
          if (pos_ + 2 > text_.size() || text_[pos_] != '\\' || text_[pos_ + 1] != 'u') {
            fail("malformed JSON (unpaired surrogate)");
          }
          pos_ += 2;
          const unsigned lo = hex4();
          if (lo < 0xDC00 || lo > 0xDFFF) fail("malformed JSON (unpaired surrogate)");
          cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
        }
        append_utf8(out, cp);
        break;
      }
      default: fail("malformed JSON (bad escape)");
    }
  }
}

std::string JsonCursor::id_value(const std::string& field) {
  const char c = next_char();
  if (c == '"') return string_value(field);
  if (c == '-' || (c >= '0' && c <= '9')) {
    const std::size_t start = pos_;
    skip_number();
    std::string text(text_.substr(start, pos_ - start));
    if (text.find_first_of(".eE") != std::string::npos) fail("field '" + field + "' must be a string");
    return text;
  }
  fail("field '" + field + "' must be a string");
}

double JsonCursor::number_value(const std::string& field) {
  const char c = next_char();
  if (c != '-' && (c < '0' || c > '9')) fail("field '" + field + "' must be a number");
  const std::size_t start = pos_;
  skip_number();
  double v = 0.0;
  const char* first = text_.data() + start;
  const char* last = text_.data() + pos_;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range || !std::isfinite(v)) {
    fail("field '" + field + "' is not finite");
  }
  if (ec != std::errc() || ptr != last) fail("field '" + field + "' must be a number");
  return v;
}

void JsonCursor::skip_string() {
  ++pos_;  // opening quote
  while (true) {
    if (pos_ >= text_.size()) fail("malformed JSON (unterminated string)");
    const char c = text_[pos_++];
    if (c == '"') return;
    if (c == '\\') {
      if (pos_ >= text_.size()) fail("malformed JSON (unterminated string)");
      ++pos_;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      fail("malformed JSON (control character in string)");
    }
  }
}

void JsonCursor::skip_literal(std::string_view word) {
  if (text_.substr(pos_, word.size()) != word) fail("malformed JSON (bad literal)");
  pos_ += word.size();
}

void JsonCursor::skip_number() {
  const std::size_t start = pos_;
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E') {
      ++pos_;
    } else {
      break;
    }
  }
  if (pos_ == start) fail("malformed JSON (expected a value)");
}

void JsonCursor::skip_value() {
  // Iterative over a depth counter: brackets are matched by kind on a small stack.
  std::string stack;
  do {
    const char c = next_char();
    if (c == '{' || c == '[') {
      ++pos_;
      stack.push_back(c == '{' ? '}' : ']');
      if (next_char() == stack.back()) {
        ++pos_;
        stack.pop_back();
      } else if (c == '{') {
        if (next_char() != '"') fail("malformed JSON (expected a key)");
        skip_string();
        expect(':', "':'");
        continue;
      } else {
        continue;
      }
    } else if (c == '"') {
      skip_string();
    } else if (c == 't') {
      skip_literal("true");
    } else if (c == 'f') {
      skip_literal("false");
    } else if (c == 'n') {
      skip_literal("null");
    } else {
      skip_number();
    }
    // After a value: close containers or move to the next element.
    while (!stack.empty()) {
      const char d = next_char();
      if (d == stack.back()) {
        ++pos_;
        stack.pop_back();
        continue;
      }
      if (d != ',') fail("malformed JSON (expected ',' or a closing bracket)");
      ++pos_;
      if (stack.back() == '}') {
        if (next_char() != '"') fail("malformed JSON (expected a key)");
        skip_string();
        expect(':', "':'");
      }
      break;
    }
  } while (!stack.empty());
}

void JsonCursor::expect_end() {
  skip_blanks();
  if (pos_ != text_.size()) fail("malformed JSON (text after the object)");
}

void JsonCursor::numbers(const std::string& field, std::vector<double>& out) {
  out.clear();
  if (!peek_is('[')) fail("field '" + field + "' must be a list of numbers");
  begin_array();
  while (next_element()) out.push_back(number_value(field));
}

void JsonCursor::points(const std::string& field, std::vector<Point2>& out) {
  out.clear();
  if (!peek_is('[')) fail("field '" + field + "' must be a list of [x, y] points");
  begin_array();
  while (next_element()) {
    // The message is built only on failure: this loop is the hot path.
    auto bad_point = [&]() {
      fail("field '" + field + "' point " + std::to_string(out.size()) + " must be [x, y]");
    };
    if (!peek_is('[')) bad_point();
    begin_array();
    double xy[2] = {0.0, 0.0};
    int n = 0;
    while (next_element()) {
      if (n == 2) bad_point();
      xy[n++] = number_value(field);
    }
    if (n != 2) bad_point();
    out.emplace_back(xy[0], xy[1]);
  }
}

void JsonCursor::trajectory(const std::string& field, Trajectory& out) {
  thread_local std::vector<Point2> pts;
  points(field, pts);
  if (pts.size() > static_cast<std::size_t>(kMaxSteps)) {
    fail("field '" + field + "' has more than " + std::to_string(kMaxSteps) + " points");
  }
  out.resize(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
}

}  // namespace trajfuse
