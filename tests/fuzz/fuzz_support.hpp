#pragma once
// What every fuzz target shares (tests/fuzz/README.md). The readers under
// test take file paths, as the commands give them: the input is written to a
// file of the right name in a private temporary folder, then read.
//
// The contract checked is the CLI's (docs/validation.md): bad input is an
// InputError (exit 2; yaml-cpp's own exceptions are mapped to exit 2 too).
// Any other exception would reach the user as exit 3 "internal error" and is
// a finding: the target aborts, so libFuzzer reports it with the input.
// Crashes, hangs, leaks and sanitizer reports are findings by themselves.
#include <yaml-cpp/exceptions.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

#include "predictor/errors.hpp"

namespace trajfuse::fuzz {

// A folder of this process's own under TMPDIR (default /tmp), made once.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") /
                              ("trajfuse-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `bytes` to scratch_dir()/name and returns the path.
inline std::string write_input(const std::string& name, std::string_view bytes) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// TRAJFUSE_FUZZ_VERBOSE=1: say what each input did (is a seed accepted?).
inline bool verbose() {
  static const bool v = std::getenv("TRAJFUSE_FUZZ_VERBOSE") != nullptr;
  return v;
}

// Runs `read`; returns normally for accepted input and for the exceptions
// that are the contract's bad-input kinds, aborts for any other.
template <class Read>
void expect_contract(const char* reader, Read&& read) {
  try {
    read();
    if (verbose()) std::fprintf(stderr, "%s: accepted\n", reader);
  } catch (const InputError& e) {
    if (verbose()) std::fprintf(stderr, "%s: refused: %s\n", reader, e.what());
  } catch (const YAML::Exception& e) {
    if (verbose()) std::fprintf(stderr, "%s: refused (yaml-cpp): %s\n", reader, e.what());
  } catch (const RuntimeFailure& e) {
    std::fprintf(stderr, "fuzz finding: %s: bad input reported as a runtime failure (exit 3): %s\n", reader, e.what());
    std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz finding: %s: internal error (exit 3): %s\n", reader, e.what());
    std::abort();
  }
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace trajfuse::fuzz
