#pragma once
// nuScenes tables as the devkit lays them out (<dataroot>/<version>/<table>.json,
// each a JSON array of records keyed by a 32-hex-digit "token"), streamed one
// record at a time so that a table never sits in memory twice (raw text and a
// parsed tree): each record is parsed, handed to the caller, and dropped.
// Python's json writes NaN and Infinity as bare literals; the stream turns
// them into null so that the field check names the table and token.
#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace trajfuse {

// A nuScenes token packed into 16 bytes (they are 128-bit hex ids); the
// empty string ("" ends a prev/next chain) is the null token.
struct Token {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;
  bool null() const { return hi == 0 && lo == 0; }
  std::string hex() const;  // 32 lower-case hex digits, "" for null
  friend bool operator==(const Token&, const Token&) = default;
  friend bool operator<(const Token& a, const Token& b) { return a.hi != b.hi ? a.hi < b.hi : a.lo < b.lo; }
};

struct TokenHash {
  std::size_t operator()(const Token& t) const { return static_cast<std::size_t>(t.hi ^ (t.lo * 0x9E3779B97F4A7C15ULL)); }
};

// Parses 32 hex digits (either case) or "" (null); false for anything else.
bool parse_token(std::string_view text, Token& out);

// One record of a table, with field access that validates and names the
// table, the record's token and the field in every error (InputError).
class TableRecord {
 public:
  TableRecord(const nlohmann::json& j, const std::string& file, const std::string& table, std::size_t index);
  const Token& token() const { return token_; }
  Token token_field(const char* field) const;           // a non-null token
  Token optional_token_field(const char* field) const;  // "" allowed (chain ends)
  std::vector<Token> token_list(const char* field) const;
  std::string string_field(const char* field) const;
  double number(const char* field) const;  // finite
  std::int64_t integer(const char* field) const;
  bool boolean(const char* field) const;
  template <std::size_t N>
  std::array<double, N> numbers(const char* field) const {
    std::array<double, N> out{};
    const nlohmann::json& v = get(field);
    if (!v.is_array() || v.size() != N) fail(field, "must be a list of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) out[i] = finite(v[i], field);
    return out;
  }
  [[noreturn]] void fail(const std::string& field, const std::string& what) const;
  std::string where() const;  // "file: table 'x', token t"

 private:
  const nlohmann::json& get(const char* field) const;
  double finite(const nlohmann::json& v, const char* field) const;
  const nlohmann::json& j_;
  const std::string& file_;
  const std::string& table_;
  std::size_t index_;
  Token token_;
};

// Path of one table of a version folder.
std::string table_path(const std::string& version_dir, const std::string& table);

// Streams `table` of `version_dir`, calling `each` once per record in file
// order. InputError when the file is missing ("table 'x' is missing"), is not
// a JSON array of objects, or any record lacks a valid token.
void for_each_record(const std::string& version_dir, const std::string& table,
                     const std::function<void(const TableRecord&)>& each);

}  // namespace trajfuse
