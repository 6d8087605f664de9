#pragma once
// One CSV field, quoted as RFC 4180 asks when it holds a comma, a quote or a
// line break (quotes doubled inside); shared by every CSV trajfuse writes.
#include <string>
#include <string_view>

namespace trajfuse {

inline void append_csv_field(std::string& out, std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
    out += s;
    return;
  }
  out.push_back('"');
  for (char c : s) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

}  // namespace trajfuse
