// K-mode fusion policies; the rules and why are in mode_policy.hpp and
// docs/fusion.md "K-mode fusion" (chosen on held-out data there).
#include "predictor/mode_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "predictor/errors.hpp"

namespace trajfuse {

ModePolicy parse_mode_policy(std::string_view name) {
  if (name == "all") return ModePolicy::kAll;
  if (name == "diverse") return ModePolicy::kDiverse;
  throw InputError("unknown mode policy '" + std::string(name) + "' (known: all, diverse)");
}

ModePolicy parse_mode_policy_option(std::string_view value) {
  try {
    return parse_mode_policy(value);
  } catch (const InputError& e) {
    throw InputError(std::string("--mode-policy: ") + e.what());
  }
}

const char* mode_policy_name(ModePolicy policy) { return policy == ModePolicy::kAll ? "all" : "diverse"; }

namespace {

// Mean over the horizon of the point-to-point distance (an ADE between modes).
double mode_distance(const Trajectory& a, const Trajectory& b) {
  double sum = 0.0;
  for (Eigen::Index t = 0; t < a.rows(); ++t) {
    const double dx = a(t, 0) - b(t, 0), dy = a(t, 1) - b(t, 1);
    sum += std::sqrt(dx * dx + dy * dy);
  }
  return sum / static_cast<double>(a.rows());
}

}  // namespace

std::vector<Trajectory> apply_mode_policy(ModePolicy policy, std::span<const Trajectory> baseline,
                                          std::span<const Trajectory> fused, std::size_t top) {
  const std::size_t k_modes = baseline.size();
  if (fused.size() != k_modes) throw InputError("mode policy: baseline and fused modes differ in count");
  if (top >= k_modes) throw InputError("mode policy: the most probable mode's index is out of range");
  for (std::size_t k = 0; k < k_modes; ++k) {
    if (baseline[k].rows() != baseline[top].rows() || fused[k].rows() != baseline[top].rows()) {
      throw InputError("mode policy: modes differ in length");
    }
  }
  std::vector<Trajectory> out(fused.begin(), fused.end());
  if (policy == ModePolicy::kAll) return out;
  for (std::size_t k = 0; k < k_modes; ++k) {
    if (k != top) out[k] = kDiverseRetain * baseline[k] + (1.0 - kDiverseRetain) * fused[k];
  }
  // Members 0..K-1 are the slots, member K the unfused top mode. The fused
  // top (slot top) never leaves: it must stay the top-1 fusion.
  const auto member = [&](std::size_t m) -> const Trajectory& { return m == k_modes ? baseline[top] : out[m]; };
  std::size_t leaver = k_modes;
  double leaver_nn = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m <= k_modes; ++m) {
    if (m == top) continue;
    double nn = std::numeric_limits<double>::infinity();
    for (std::size_t o = 0; o <= k_modes; ++o) {
      if (o != m) nn = std::min(nn, mode_distance(member(m), member(o)));
    }
    if (nn < leaver_nn) {  // strict: the first of equal candidates leaves, slot order then b_top
      leaver_nn = nn;
      leaver = m;
    }
  }
  if (leaver != k_modes) out[leaver] = baseline[top];
  return out;
}

}  // namespace trajfuse
