#include "predictor/path_guard.hpp"

#include <filesystem>
#include <system_error>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace fs = std::filesystem;

namespace {

std::string what_is(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular: return "a regular file";
    case fs::file_type::directory: return "a folder";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::socket: return "a socket";
    default: return "of an unknown file type";
  }
}

fs::path normal(const std::string& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  // weakly_canonical resolves the existing part (symlinked folders included).
  fs::path c = fs::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal() : c;
}

}  // namespace

bool same_path(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec) && !ec) return true;
  return normal(a) == normal(b);
}

void check_input_file(const std::string& path, const std::string& option) {
  if (path == "-" || path.empty()) return;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(path + ": cannot open for reading (" + option + ": no such file)");
  // A folder opens and reads as empty: it would pass as a file of 0 records.
  // Pipes stay allowed (`--samples <(zcat s.jsonl.gz)`).
  if (fs::is_directory(st)) throw InputError(path + ": " + option + ": is a folder, expected a file");
}

PathGuard& PathGuard::input(const std::string& option, const std::string& path) {
  if (!path.empty() && path != "-") entries_.push_back({option, path, Entry::Kind::kInput});
  return *this;
}

PathGuard& PathGuard::output_file(const std::string& option, const std::string& path) {
  if (!path.empty() && path != "-") entries_.push_back({option, path, Entry::Kind::kFile});
  return *this;
}

PathGuard& PathGuard::output_dir(const std::string& option, const std::string& path, bool create_parents) {
  if (!path.empty()) entries_.push_back({option, path, Entry::Kind::kDir, create_parents});
  return *this;
}

void PathGuard::check() const {
  for (const Entry& e : entries_) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(e.path, ec);
    const bool exists = fs::exists(st);
    switch (e.kind) {
      case Entry::Kind::kInput:
        check_input_file(e.path, e.option);
        break;
      case Entry::Kind::kFile: {
        // Only a regular file is replaced: renaming over a FIFO, a device or
        // a symlink would silently destroy what the user pointed at.
        if (exists && !fs::is_regular_file(st)) {
          throw InputError(e.path + ": " + e.option + ": is " + what_is(st.type()) +
                           "; an output must be a new or regular file");
        }
        const fs::path parent = fs::path(e.path).parent_path();
        if (!parent.empty() && !fs::is_directory(parent, ec)) {
          throw InputError(e.path + ": " + e.option + ": output folder " + parent.string() + " does not exist");
        }
        break;
      }
      case Entry::Kind::kDir: {
        if (exists && !fs::is_directory(st)) {
          throw InputError(e.path + ": " + e.option + ": is " + what_is(st.type()) + ", expected a folder");
        }
        const fs::path parent = fs::path(e.path).lexically_normal().parent_path();
        if (!exists && !e.create_parents && !parent.empty() && !fs::is_directory(parent, ec)) {
          throw InputError(e.path + ": " + e.option + ": parent folder " + parent.string() + " does not exist");
        }
        break;
      }
    }
  }
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const Entry& a = entries_[j];
      const Entry& b = entries_[i];
      if (a.kind == Entry::Kind::kInput && b.kind == Entry::Kind::kInput) continue;
      if (same_path(a.path, b.path)) {
        const char* role = a.kind == Entry::Kind::kInput || b.kind == Entry::Kind::kInput ? "input" : "output";
        throw InputError(b.path + ": " + b.option + " is the same file as " + a.option + " (" + role +
                         "); outputs must not overwrite inputs or each other");
      }
    }
  }
}

}  // namespace trajfuse
