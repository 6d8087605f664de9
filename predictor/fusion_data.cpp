#include "predictor/fusion_data.hpp"

#include <unordered_map>
#include <unordered_set>

#include "predictor/errors.hpp"
#include "predictor/fnv1a.hpp"
#include "predictor/fusion_objective.hpp"

namespace trajfuse {

namespace {

constexpr std::size_t kIdsInMessage = 5;

std::string first_ids(const std::vector<std::string>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < kIdsInMessage; ++i) {
    out += (i ? ", '" : "'") + ids[i] + "'";
  }
  if (ids.size() > kIdsInMessage) out += ", ...";
  return out;
}

void check_unique_ids(const std::vector<std::string>& ids, const std::string& file,
                      const std::string& what) {
  std::unordered_set<std::string> seen;
  std::vector<std::string> duplicates;
  for (const auto& id : ids) {
    if (!seen.insert(id).second) duplicates.push_back(id);
  }
  if (!duplicates.empty()) {
    throw InputError(file + ": " + std::to_string(duplicates.size()) + " duplicate " + what +
                     " id(s): " + first_ids(duplicates));
  }
}

}  // namespace

std::vector<const Prediction*> match_predictions(const std::vector<Sample>& samples,
                                                 const std::string& samples_name,
                                                 const std::vector<Prediction>& predictions,
                                                 const std::string& predictions_name) {
  std::vector<std::string> sample_ids, prediction_ids;
  for (const auto& s : samples) sample_ids.push_back(s.id);
  for (const auto& p : predictions) prediction_ids.push_back(p.id);
  check_unique_ids(sample_ids, samples_name, "sample");
  check_unique_ids(prediction_ids, predictions_name, "prediction");

  std::unordered_map<std::string, const Prediction*> by_id;
  for (const auto& p : predictions) by_id.emplace(p.id, &p);
  std::vector<const Prediction*> out;
  std::vector<std::string> missing;
  for (const auto& s : samples) {
    auto it = by_id.find(s.id);
    if (it == by_id.end()) {
      missing.push_back(s.id);
      out.push_back(nullptr);
    } else {
      out.push_back(it->second);
    }
  }
  if (!missing.empty()) {
    throw InputError(predictions_name + ": no baseline prediction for " +
                     std::to_string(missing.size()) + " of " + std::to_string(samples.size()) +
                     " samples of " + samples_name + ": " + first_ids(missing));
  }
  return out;
}

std::vector<const Trajectory*> most_probable_modes(const std::vector<const Prediction*>& predictions) {
  std::vector<const Trajectory*> out;
  out.reserve(predictions.size());
  for (const Prediction* p : predictions) out.push_back(&p->most_probable());
  return out;
}

std::size_t move_heldout_share(double fit, std::vector<Sample>& heldout, std::vector<Sample>& train,
                               const std::string& heldout_name) {
  if (!(fit > 0.0)) return 0;
  std::vector<Sample> keep;
  std::size_t moved = 0;
  for (Sample& s : heldout) {
    const std::uint64_t h =
        mix64(s.scene.empty() && s.agent.empty() ? fnv1a64(s.id) : fnv1a64(s.scene + "/" + s.agent));
    // The top 53 bits as a double in [0, 1).
    if (static_cast<double>(h >> 11) * 0x1.0p-53 < fit) {
      train.push_back(std::move(s));
      ++moved;
    } else {
      keep.push_back(std::move(s));
    }
  }
  heldout = std::move(keep);
  if (heldout.empty()) {
    throw InputError(heldout_name + ": extended.heldout_fit " + std::to_string(fit) + " moves all " +
                     std::to_string(moved) + " held-out samples into training; none is left to choose the checkpoint");
  }
  return moved;
}

void check_disjoint(const std::vector<Sample>& a, const std::string& a_name,
                    const std::vector<Sample>& b, const std::string& b_name) {
  std::unordered_set<std::string> ids;
  for (const auto& s : a) ids.insert(s.id);
  std::vector<std::string> shared;
  for (const auto& s : b) {
    if (ids.count(s.id)) shared.push_back(s.id);
  }
  if (!shared.empty()) {
    throw InputError(b_name + ": " + std::to_string(shared.size()) + " sample id(s) also in " +
                     a_name + ": " + first_ids(shared));
  }
}

int regime_index(const std::string& name) {
  static const char* const names[] = {"cv", "accel", "decel", "left", "right", "stationary"};
  for (int r = 0; r < 6; ++r) {
    if (name == names[r]) return r;
  }
  return -1;
}

FusionDataset build_fusion_dataset(const FeatureBuilder& builder, const std::vector<Sample>& samples,
                                   const std::vector<const Trajectory*>& baselines,
                                   double smooth_l1_beta, const std::string& name) {
  FusionConfig paper;
  paper.objective.smooth_l1_beta = smooth_l1_beta;
  return build_fusion_dataset(builder, samples, baselines, paper, name);
}

FusionDataset build_fusion_dataset(const FeatureBuilder& builder, const std::vector<Sample>& samples,
                                   const std::vector<const Trajectory*>& baselines, const FusionConfig& config,
                                   const std::string& name, const std::vector<const Prediction*>* predictions) {
  const double smooth_l1_beta = config.training_objective().smooth_l1_beta;
  const bool extended = !config.is_paper();
  const double dt = builder.generator().config().dt;
  const FeatureLayout& layout = builder.layout();
  const int n = static_cast<int>(samples.size());
  const int traj = layout.trajectory_size();
  FusionDataset d;
  d.layout = layout;
  d.features.resize(layout.length(), n);
  const int candidates = layout.candidates();
  d.candidates.resize(traj * candidates, n);
  d.targets.resize(traj, n);
  d.baseline_loss.resize(n);
  d.oracle.resize(n);
  if (extended) {
    d.gated.assign(n, 0);
    d.regime.assign(n, -1);
  }
  FusionInputs inputs;
  for (int i = 0; i < n; ++i) {
    const Sample& s = samples[i];
    try {
      if (static_cast<int>(s.future.size()) != layout.horizon) {
        throw InputError("future has " + std::to_string(s.future.size()) + " points, expected " +
                         std::to_string(layout.horizon));
      }
      const AgentContext context = agent_context(s, predictions ? (*predictions)[i] : nullptr);
      builder.build(s.history, *baselines[i], inputs,
                    {d.features.col(i).data(), static_cast<std::size_t>(layout.length())}, &context);
    } catch (const InputError& e) {
      throw InputError(name + ": sample '" + s.id + "': " + e.what());
    }
    for (int k = 0; k < candidates; ++k) {
      for (int j = 0; j < traj; ++j) d.candidates(k * traj + j, i) = inputs.local[k].data()[j];
    }
    for (int t = 0; t < layout.horizon; ++t) {
      const Point2 y = inputs.frame.to_local(s.future[t]);
      d.targets(2 * t, i) = y.x();
      d.targets(2 * t + 1, i) = y.y();
    }
    d.baseline_loss[i] = mean_smooth_l1(d.candidates.col(i).head(traj), d.targets.col(i), smooth_l1_beta);
    d.oracle[i] = oracle_label(d.candidates.col(i), d.targets.col(i));
    if (extended) {
      d.gated[i] = config.standstill_gate() && is_standing(s.history, config.extended.standstill_gate, dt) ? 1 : 0;
      d.regime[i] = regime_index(s.regime);
    }
  }
  return d;
}

}  // namespace trajfuse
