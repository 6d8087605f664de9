#include "predictor/json_io.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "predictor/errors.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/zstd_stream.hpp"

namespace trajfuse {

std::size_t format_double_chars(double value, char (&buf)[32]) {
  if (!std::isfinite(value)) throw InputError("cannot write a non-finite number to JSON");
  // to_chars with a precision is defined as printf's "%.17g" in the C locale,
  // without printf's format parsing and locale look-ups (a third of the time
  // of writing samples went there).
  const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, 17);
  return static_cast<std::size_t>(r.ptr - buf);
}

void append_double(std::string& out, double value) {
  char buf[32];
  out.append(buf, format_double_chars(value, buf));
}

std::string format_double(double value) {
  std::string s;
  append_double(s, value);
  return s;
}

namespace {

// Where in the document a non-finite number sits ("network.layers[0].bias[3]"),
// built only on the way out of a failed dump, so that the common path pays
// nothing for it.
struct NonFiniteAt {
  std::string path;
};

std::string join_path(const std::string& head, const std::string& rest) {
  if (rest.empty()) return head;
  return rest.front() == '[' ? head + rest : head + "." + rest;
}

template <class Json>
void dump_into(const Json& v, std::string& out) {
  switch (v.type()) {
    case nlohmann::json::value_t::object: {
      out.push_back('{');
      bool first = true;
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (!first) out.push_back(',');
        first = false;
        out += Json(it.key()).dump();
        out.push_back(':');
        try {
          dump_into(it.value(), out);
        } catch (const NonFiniteAt& e) {
          throw NonFiniteAt{join_path(it.key(), e.path)};
        }
      }
      out.push_back('}');
      break;
    }
    case nlohmann::json::value_t::array: {
      out.push_back('[');
      std::size_t i = 0;
      for (const auto& e : v) {
        if (i > 0) out.push_back(',');
        try {
          dump_into(e, out);
        } catch (const NonFiniteAt& inner) {
          throw NonFiniteAt{join_path("[" + std::to_string(i) + "]", inner.path)};
        }
        ++i;
      }
      out.push_back(']');
      break;
    }
    case nlohmann::json::value_t::number_float: {
      const double x = v.template get<double>();
      if (!std::isfinite(x)) throw NonFiniteAt{};
      append_double(out, x);
      break;
    }
    default:
      out += v.dump();
  }
}

template <class Json>
std::string dump_checked(const Json& value) {
  std::string out;
  try {
    dump_into(value, out);
  } catch (const NonFiniteAt& e) {
    throw InputError("cannot write a non-finite number to JSON (at '" + (e.path.empty() ? "." : e.path) + "')");
  }
  return out;
}

}  // namespace

std::string dump_json(const nlohmann::json& value) { return dump_checked(value); }

std::string dump_json(const nlohmann::ordered_json& value) { return dump_checked(value); }

namespace {
// Python's json module writes NaN and Infinity, which JSON does not allow, and
// huge exponents overflow: name those plainly instead of a parser message.
std::string describe_parse_failure(const std::string& line, const nlohmann::json::exception& e) {
  if (e.id == 406) return "a number is not finite (overflow): " + std::string(e.what());
  for (const char* token : {"NaN", "Infinity"}) {
    if (line.find(token) != std::string::npos) {
      return std::string("a number is not finite (") + token + " is not valid JSON)";
    }
  }
  return "malformed JSON (" + std::string(e.what()) + ")";
}
}  // namespace

JsonlReader::JsonlReader(const std::string& path) : path_(path) {
  if (path == "-") {
    in_ = &std::cin;
    path_ = "<stdin>";
  } else {
    check_input_file(path, "input");
    // A zstd-compressed file (the compact samples) reads as its content.
    file_ = open_input_file(path);
    if (!file_ || !*file_) throw InputError(path + ": cannot open for reading");
    in_ = file_.get();
  }
}

std::string JsonlReader::where() const { return path_ + ":" + std::to_string(line_); }

std::string jsonl_line_too_long_message() {
  return "longer than " + std::to_string(kMaxJsonlLineBytes >> 20) +
         " MiB (kMaxJsonlLineBytes): not one JSON record a line";
}

bool read_bounded_line(std::istream& in, std::string& line) {
  // std::getline would hold a 2 GB line without a newline whole; this reads
  // it in pieces and stops at the limit.
  line.clear();
  char piece[1 << 16];
  for (;;) {
    in.getline(piece, sizeof piece);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (in.bad()) return false;
    if (in.eof()) {  // the last line, without a newline (or nothing at all)
      line.append(piece, got);
      if (line.size() > kMaxJsonlLineBytes) throw InputError(jsonl_line_too_long_message());
      return !line.empty() || got > 0;
    }
    if (!in.fail()) {  // the newline was read (gcount counts it)
      line.append(piece, got - 1);
      if (line.size() > kMaxJsonlLineBytes) throw InputError(jsonl_line_too_long_message());
      return true;
    }
    in.clear();  // the piece is full and the line goes on
    line.append(piece, got);
    if (line.size() > kMaxJsonlLineBytes) throw InputError(jsonl_line_too_long_message());
  }
}

bool JsonlReader::next(nlohmann::json& value, std::string* error) {
  for (;;) {
    try {
      if (!read_bounded_line(*in_, buffer_)) break;
    } catch (const InputError& e) {
      throw InputError(path_ + ":" + std::to_string(line_ + 1) + ": " + e.what());
    }
    ++line_;
    if (buffer_.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      value = nlohmann::json::parse(buffer_);
    } catch (const nlohmann::json::exception& e) {
      std::string msg = describe_parse_failure(buffer_, e);
      if (error == nullptr) throw InputError(where() + ": " + msg);
      *error = msg;
      value = nullptr;
      return true;
    }
    if (!value.is_object()) {
      std::string msg = "expected a JSON object";
      if (error == nullptr) throw InputError(where() + ": " + msg);
      *error = msg;
      value = nullptr;
    }
    return true;
  }
  return false;
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  if (path_ == "-") return;
  temp_path_ = path_ + ".tmp-" + std::to_string(::getpid());
  std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent)) {
    throw InputError(path_ + ": output folder does not exist");
  }
  // The rename in commit() would replace a FIFO, a device or a symlink with
  // a regular file: refuse anything but a regular file (or nothing).
  PathGuard().output_file("output", path_).check();
  file_ = std::make_unique<std::ofstream>(temp_path_, std::ios::binary | std::ios::trunc);
  if (!*file_) throw InputError(path_ + ": cannot open for writing");
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_ && file_) {
    file_.reset();
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

std::ostream& AtomicFileWriter::stream() { return file_ ? *file_ : std::cout; }

void AtomicFileWriter::commit() {
  if (committed_) return;
  if (!file_) {
    std::cout.flush();
    committed_ = true;
    return;
  }
  file_->flush();
  if (!*file_) throw RuntimeFailure(path_ + ": write failed");
  file_->close();
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) throw RuntimeFailure(path_ + ": cannot rename temporary file: " + ec.message());
  committed_ = true;
}

std::string read_text_file(const std::string& path) {
  check_input_file(path, "input");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  AtomicFileWriter w(path);
  w.stream() << text;
  w.commit();
}

nlohmann::json read_json_file(const std::string& path) {
  std::string text = read_text_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": malformed JSON (" + std::string(e.what()) + ")");
  }
}

}  // namespace trajfuse
