#pragma once
// K-mode fusion policies (docs/fusion.md "K-mode fusion"): how the K output
// modes are made from the baseline's K modes and each mode's own fusion (mode
// k fused as C_0 with the shared EKF candidates).
//   all      every mode fused (the original --all-modes output).
//   diverse  the most probable mode fused (the top-1 fusion, bit for bit);
//            every other mode k pulled back toward its baseline mode,
//            m_k = 0.75 b_k + 0.25 f_k (the fusion's w_0 raised to
//            0.75 + 0.25 w_0, the EKF weights scaled by 0.25); then the
//            unfused most probable mode b_top joins the set and the most
//            redundant member other than the fused top (smallest mean
//            distance to its nearest other member) leaves it. When that is
//            not b_top, b_top takes the leaver's slot and its probability.
// Probabilities stay the baseline's, slot by slot, so they remain a
// distribution and the most probable slot is the top-1 fusion.
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse {

enum class ModePolicy { kAll, kDiverse };

// "all" or "diverse"; anything else throws InputError naming the value.
ModePolicy parse_mode_policy(std::string_view name);
const char* mode_policy_name(ModePolicy policy);
// parse_mode_policy for the command line: the error names --mode-policy.
ModePolicy parse_mode_policy_option(std::string_view value);

// Under "diverse", a lower-ranked mode keeps this share of its baseline mode.
inline constexpr double kDiverseRetain = 0.75;

// baseline[k]: the baseline's mode k; fused[k]: mode k fused as C_0; top: the
// most probable mode's index. Returns K modes in the baseline's slot order.
// Throws InputError on counts that differ, top out of range, or modes whose
// lengths differ.
std::vector<Trajectory> apply_mode_policy(ModePolicy policy, std::span<const Trajectory> baseline,
                                          std::span<const Trajectory> fused, std::size_t top);

}  // namespace trajfuse
