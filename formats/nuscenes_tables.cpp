#include "formats/nuscenes_tables.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <streambuf>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Characters of a JSON file with Python's bare NaN / Infinity / -Infinity
// (outside strings) replaced by null; everything else passes through.
class NonFiniteFilter {
 public:
  explicit NonFiniteFilter(std::streambuf* in) : in_(in) {}

  int get() {
    if (pending_pos_ < pending_.size()) return static_cast<unsigned char>(pending_[pending_pos_++]);
    // Counted one character late: the parser reads one ahead of what it has
    // taken, so the line of its error is that of the character before.
    if (newline_) ++line_;
    newline_ = false;
    const int c = in_->sbumpc();
    if (c == EOF) return EOF;
    newline_ = c == '\n';
    if (in_string_) {
      if (escape_) escape_ = false;
      else if (c == '\\') escape_ = true;
      else if (c == '"') in_string_ = false;
      return c;
    }
    if (c == '"') {
      in_string_ = true;
      return c;
    }
    if (c == 'N' && consume("aN")) return replace();
    if (c == 'I' && consume("nfinity")) return replace();
    if (c == '-' && in_->sgetc() == 'I') {
      in_->sbumpc();
      if (consume("nfinity")) return replace();
      pending_ = "I";  // not a literal we know: let the parser report it
      pending_pos_ = 0;
    }
    return c;
  }

 private:
  // Consumes `rest` if the stream continues with it; otherwise queues what
  // was read so the parser sees the original text.
  bool consume(const char* rest) {
    std::string read;
    for (const char* p = rest; *p != '\0'; ++p) {
      if (in_->sgetc() != *p) {
        pending_ = read;
        pending_pos_ = 0;
        return false;
      }
      read.push_back(static_cast<char>(in_->sbumpc()));
    }
    return true;
  }
  int replace() {
    pending_ = "ull";
    pending_pos_ = 0;
    return 'n';
  }


 public:
  // The line being read, 1-based: messages name it.
  int line() const { return line_; }

 private:
  std::streambuf* in_;
  int line_ = 1;
  bool newline_ = false;
  std::string pending_;
  std::size_t pending_pos_ = 0;
  bool in_string_ = false;
  bool escape_ = false;
};

// An input iterator over the filter, the shape nlohmann::json::parse takes.
class FilterIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  FilterIterator() = default;
  explicit FilterIterator(NonFiniteFilter* f) : f_(f) { advance(); }
  const char& operator*() const { return c_; }
  FilterIterator& operator++() {
    advance();
    return *this;
  }
  FilterIterator operator++(int) {
    FilterIterator old = *this;
    advance();
    return old;
  }
  friend bool operator==(const FilterIterator& a, const FilterIterator& b) { return a.f_ == b.f_; }
  friend bool operator!=(const FilterIterator& a, const FilterIterator& b) { return !(a == b); }

 private:
  void advance() {
    const int c = f_->get();
    if (c == EOF) f_ = nullptr;
    else c_ = static_cast<char>(c);
  }
  NonFiniteFilter* f_ = nullptr;
  char c_ = 0;
};

}  // namespace

std::string Token::hex() const {
  if (null()) return "";
  static const char* digits = "0123456789abcdef";
  std::string s(32, '0');
  for (int i = 0; i < 16; ++i) {
    s[static_cast<std::size_t>(i)] = digits[(hi >> (60 - 4 * i)) & 0xF];
    s[static_cast<std::size_t>(16 + i)] = digits[(lo >> (60 - 4 * i)) & 0xF];
  }
  return s;
}

bool parse_token(std::string_view text, Token& out) {
  out = Token{};
  if (text.empty()) return true;
  if (text.size() != 32) return false;
  for (std::size_t i = 0; i < 32; ++i) {
    const int v = hex_value(text[i]);
    if (v < 0) return false;
    std::uint64_t& half = i < 16 ? out.hi : out.lo;
    half = (half << 4) | static_cast<std::uint64_t>(v);
  }
  // An all-zero hex token would read as null; nuScenes never has one.
  return !out.null();
}

TableRecord::TableRecord(const nlohmann::json& j, const std::string& file, const std::string& table,
                         std::size_t index)
    : j_(j), file_(file), table_(table), index_(index) {
  if (!j_.is_object()) {
    throw InputError(file_ + ": table '" + table_ + "' record " + std::to_string(index_) + " is not an object");
  }
  const auto it = j_.find("token");
  if (it == j_.end() || !it->is_string() || !parse_token(it->get_ref<const std::string&>(), token_) ||
      token_.null()) {
    throw InputError(file_ + ": table '" + table_ + "' record " + std::to_string(index_) +
                     ": field 'token' must be 32 hex digits");
  }
}

std::string TableRecord::where() const { return file_ + ": table '" + table_ + "', token " + token_.hex(); }

void TableRecord::fail(const std::string& field, const std::string& what) const {
  throw InputError(where() + ": field '" + field + "' " + what);
}

const nlohmann::json& TableRecord::get(const char* field) const {
  const auto it = j_.find(field);
  if (it == j_.end()) fail(field, "is missing");
  return *it;
}

double TableRecord::finite(const nlohmann::json& v, const char* field) const {
  if (v.is_null()) fail(field, "holds a non-finite number (NaN or Infinity)");
  if (!v.is_number()) fail(field, "must hold numbers");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(field, "holds a non-finite number");
  return d;
}

Token TableRecord::token_field(const char* field) const {
  const Token t = optional_token_field(field);
  if (t.null()) fail(field, "must not be empty");
  return t;
}

Token TableRecord::optional_token_field(const char* field) const {
  const nlohmann::json& v = get(field);
  Token t;
  if (!v.is_string() || !parse_token(v.get_ref<const std::string&>(), t)) {
    fail(field, "must be a token (32 hex digits) or \"\"");
  }
  return t;
}

std::vector<Token> TableRecord::token_list(const char* field) const {
  const nlohmann::json& v = get(field);
  if (!v.is_array()) fail(field, "must be a list of tokens");
  std::vector<Token> out;
  for (const auto& e : v) {
    Token t;
    if (!e.is_string() || !parse_token(e.get_ref<const std::string&>(), t) || t.null()) {
      fail(field, "must be a list of tokens (32 hex digits)");
    }
    out.push_back(t);
  }
  return out;
}

std::string TableRecord::string_field(const char* field) const {
  const nlohmann::json& v = get(field);
  if (!v.is_string()) fail(field, "must be a string");
  return v.get<std::string>();
}

double TableRecord::number(const char* field) const { return finite(get(field), field); }

std::int64_t TableRecord::integer(const char* field) const {
  const nlohmann::json& v = get(field);
  if (!v.is_number_integer()) fail(field, "must be an integer");
  return v.get<std::int64_t>();
}

bool TableRecord::boolean(const char* field) const {
  const nlohmann::json& v = get(field);
  if (!v.is_boolean()) fail(field, "must be true or false");
  return v.get<bool>();
}

std::string table_path(const std::string& version_dir, const std::string& table) {
  return (std::filesystem::path(version_dir) / (table + ".json")).string();
}

void for_each_record(const std::string& version_dir, const std::string& table,
                     const std::function<void(const TableRecord&)>& each) {
  const std::string path = table_path(version_dir, table);
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !in) {
    throw InputError(path + ": table '" + table + "' is missing (expected the devkit's " + table + ".json)");
  }
  NonFiniteFilter filter(in.rdbuf());
  std::size_t index = 0;
  bool top_is_array = false;
  using Event = nlohmann::json::parse_event_t;
  // The callback parser hands over each record of the top-level array when
  // it is complete; returning false drops it, so memory holds one record.
  auto callback = [&](int depth, Event event, nlohmann::json& parsed) -> bool {
    if (depth == 0 && event == Event::array_start) top_is_array = true;
    if (depth == 0 && (event == Event::object_start || event == Event::value)) {
      throw InputError(path + ": table '" + table + "' must be a JSON array of records");
    }
    if (depth == 1 && (event == Event::object_end || event == Event::value || event == Event::array_end)) {
      each(TableRecord(parsed, path + ":" + std::to_string(filter.line()), table, index++));
      return false;
    }
    return true;
  };
  try {
    const nlohmann::json rest = nlohmann::json::parse(FilterIterator(&filter), FilterIterator(), callback);
    (void)rest;  // the (now empty) top-level array: every record went to `each`
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ":" + std::to_string(filter.line()) + ": table '" + table + "' is not valid JSON: " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // 1e400 and the like: out_of_range, not parse_error, but the file's fault.
    throw InputError(path + ":" + std::to_string(filter.line()) + ": table '" + table + "': " +
                     (e.id == 406 ? std::string("a number is out of range (overflow)") : std::string(e.what())));
  }
  if (!top_is_array) throw InputError(path + ": table '" + table + "' must be a JSON array of records");
}

}  // namespace trajfuse
