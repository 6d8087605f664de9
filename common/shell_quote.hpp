#pragma once
// The one shell quoter: every command line trajfuse prints for a person or
// writes into a script (rerun commands, Slurm scripts, report commands).
#include <string>
#include <vector>

namespace trajfuse::sim {

// `word` as a POSIX shell reads it back: unchanged when it holds only
// letters, digits and _-./=:,+@%; else in single quotes, each ' as '\''.
std::string shell_quote(const std::string& word);

// The words quoted and joined by spaces.
std::string shell_command(const std::vector<std::string>& argv);

}  // namespace trajfuse::sim
