#pragma once
// Helpers of the hostile-input suite (issue 17): small valid inputs to spoil
// one field at a time, and the checks every case makes of a refused run
// (exit 2, a message naming file, line and field, no output, earlier output
// intact).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/test_support.hpp"

namespace trajfuse::hostile {

// Runs the CLI under `timeout 20`: a hang fails the test (exit 124) instead
// of stalling the suite.
inline test::CommandResult run(const std::string& args) {
  return test::run_command("timeout 20 " + test::cli_path() + " " + args);
}

// A straight-line history of `history` points and a future of `future`
// points at 10 m/s; `extra` is spliced in as further JSON members.
inline std::string sample_line(const std::string& id, int history = 8, int future = 6, double dt = 0.5,
                               const std::string& extra = "") {
  std::string h, f;
  for (int i = 0; i < history; ++i) h += (i ? "," : "") + std::string("[") + std::to_string(5 * i) + ",0]";
  for (int i = 0; i < future; ++i) f += (i ? "," : "") + std::string("[") + std::to_string(5 * (history + i)) + ",0]";
  std::string dt_text = std::to_string(dt);
  return "{\"id\":\"" + id + "\",\"dt\":" + dt_text + ",\"history\":[" + h + "],\"future\":[" + f +
         "],\"size\":[4.5,1.8]" + extra + "}";
}

// Three valid samples, one a line.
inline std::string good_samples() { return sample_line("a") + "\n" + sample_line("b") + "\n" + sample_line("c") + "\n"; }

// One prediction of 6 points; `probs` and `modes` as JSON text.
inline std::string prediction_line(const std::string& id, const std::string& probs = "[1]",
                                   const std::string& modes = "[[[40,0],[45,0],[50,0],[55,0],[60,0],[65,0]]]") {
  return "{\"id\":\"" + id + "\",\"modes\":" + modes + ",\"probs\":" + probs + "}";
}

inline bool exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::symlink_status(path, ec));
}

// The checks of a refused run: exit 2, one stderr line holding each of
// `needles` (file:line, field), and `out` not written.
inline void expect_refused(const test::CommandResult& r, std::initializer_list<std::string> needles,
                           const std::string& out = "") {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  for (const auto& n : needles) {
    EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
  }
  if (!out.empty()) {
    EXPECT_FALSE(exists(out)) << out << " was written";
  }
}

}  // namespace trajfuse::hostile
