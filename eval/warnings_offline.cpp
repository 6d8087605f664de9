#include "eval/warnings_offline.hpp"

#include <cmath>
#include <memory>
#include <set>
#include <utility>

#include "eval/evaluation.hpp"
#include "predictor/errors.hpp"
#include "predictor/mode_candidates.hpp"

namespace trajfuse {

namespace {

// The ego's own sample (SUMO records the ego as an agent too): its "ego"
// field names it, or its future is the ego future itself.
bool is_self(const EvalSample& s) {
  if (!s.ego.empty() && s.ego == s.agent) return true;
  const auto& e = *s.ego_future;
  if (e.size() != s.future.size()) return false;
  for (std::size_t k = 0; k < e.size(); ++k) {
    if ((e[k] - s.future[k]).norm() > 1e-6) return false;
  }
  return true;
}

// Pairs are grouped by ids; the ego is named per scene so that two scenes'
// egos (nuScenes: every scene's ego) never form one pair.
std::string ego_id(const EvalSample& s) { return s.scene + "/" + (s.ego.empty() ? std::string("ego") : s.ego); }
std::string other_id(const EvalSample& s) { return s.agent.empty() ? s.id : s.agent; }

void constant_velocity(std::span<const Point2> history, Eigen::Index horizon, Trajectory& out) {
  out.resize(horizon, 2);
  const Point2 now = history.back();
  const Point2 v = history.size() >= 2 ? Point2(now - history[history.size() - 2]) : Point2::Zero();
  for (Eigen::Index k = 0; k < horizon; ++k) out.row(k) = (now + static_cast<double>(k + 1) * v).transpose();
}

}  // namespace

FootprintPath ego_footprint(const EvalSample& s, const WarningConfig& c, Point2& now_storage) {
  const auto& e = *s.ego_future;
  FootprintPath p;
  p.steps = e;
  if (s.ego_now) {
    now_storage = *s.ego_now;
  } else {
    // Constant velocity one step back: the sample carries no ego pose now.
    now_storage = e.size() >= 2 ? Point2(2.0 * e[0] - e[1]) : e[0];
  }
  p.now = now_storage;
  if (s.ego_heading) {
    p.heading_now = *s.ego_heading;
  } else {
    p.heading_now = 0.0;
    Point2 prev = now_storage;
    for (const Point2& q : e) {
      const Point2 d = q - prev;
      if (d.norm() >= c.min_heading_step && d.squaredNorm() > 0) {
        p.heading_now = std::atan2(d.y(), d.x());
        break;
      }
      prev = q;
    }
  }
  p.length = s.ego_size ? (*s.ego_size)[0] : c.ego_length;
  p.width = s.ego_size ? (*s.ego_size)[1] : c.ego_width;
  return p;
}

WarningEvaluation score_offline_warnings(const SampleSet& samples, std::span<const OfflineWarningVariant> variants,
                                         const WarningConfig& c) {
  WarningEvaluation w;
  w.config = c;
  w.samples = samples.records.size();
  std::set<std::pair<std::string, double>> ego_ticks;
  std::set<std::string> egos;
  std::vector<std::size_t> scored;
  std::size_t horizon = 0;
  for (std::size_t i = 0; i < samples.records.size(); ++i) {
    const EvalSample& s = samples.records[i];
    if (!s.ego_future) continue;
    ++w.with_ego_future;
    if (s.ego_future->size() != s.future.size() || s.future.empty()) {
      throw InputError(samples.file.where(i) + ": field 'ego_future' has " + std::to_string(s.ego_future->size()) +
                       " points, 'future' " + std::to_string(s.future.size()));
    }
    if (w.dt == 0.0) w.dt = s.dt;
    if (std::abs(s.dt - w.dt) > 1e-9) {
      throw InputError(samples.file.where(i) + ": field 'dt' is " + std::to_string(s.dt) +
                       ", other samples with an ego future have " + std::to_string(w.dt));
    }
    if (horizon == 0) horizon = s.future.size();
    if (s.future.size() != horizon) {
      throw InputError(samples.file.where(i) + ": field 'future' has " + std::to_string(s.future.size()) +
                       " points, other samples with an ego future " + std::to_string(horizon));
    }
    const std::string ego = ego_id(s);
    egos.insert(ego);
    ego_ticks.emplace(ego, s.t);
    if (is_self(s)) {
      ++w.self;
      continue;
    }
    Point2 ego_now;
    ego_footprint(s, c, ego_now);
    if ((s.history.back() - ego_now).norm() > c.radius) {
      ++w.out_of_radius;
      continue;
    }
    if (!s.ego_now) ++w.ego_pose_extrapolated;
    scored.push_back(i);
  }
  w.scored = scored.size();
  w.egos = egos.size();
  w.ego_hours = static_cast<double>(ego_ticks.size()) * w.dt / 3600.0;
  if (!w.any()) return w;

  // The ego footprints and true conflict steps are the same for every variant.
  std::vector<WarningTick> ticks(scored.size());
  std::vector<FootprintPath> ego_paths(scored.size());
  std::vector<Point2> ego_nows(scored.size());
  std::vector<FootprintPath> other_paths(scored.size());
  for (std::size_t j = 0; j < scored.size(); ++j) {
    const EvalSample& s = samples.records[scored[j]];
    ego_paths[j] = ego_footprint(s, c, ego_nows[j]);
    ego_paths[j].now = ego_nows[j];
    FootprintPath& o = other_paths[j];
    o.now = s.history.back();
    o.heading_now = s.heading;
    o.length = s.length > 0 ? s.length : c.other_length;
    o.width = s.width > 0 ? s.width : c.other_width;
    o.steps = s.future;
    ticks[j].ego = ego_id(s);
    ticks[j].other = other_id(s);
    ticks[j].t = s.t;
    ticks[j].true_step = first_conflict_step(ego_paths[j], o, c);
  }
  Trajectory predicted;
  std::vector<Point2> pts;
  for (const OfflineWarningVariant& v : variants) {
    for (std::size_t j = 0; j < scored.size(); ++j) {
      const std::size_t i = scored[j];
      v.predict(i, predicted);
      if (static_cast<std::size_t>(predicted.rows()) != samples.records[i].future.size()) {
        throw InputError(samples.file.where(i) + ": variant '" + v.name + "' predicts " +
                         std::to_string(predicted.rows()) + " points, the future has " +
                         std::to_string(samples.records[i].future.size()));
      }
      pts.resize(static_cast<std::size_t>(predicted.rows()));
      for (Eigen::Index k = 0; k < predicted.rows(); ++k) pts[static_cast<std::size_t>(k)] = predicted.row(k).transpose();
      FootprintPath o = other_paths[j];
      o.steps = pts;
      ticks[j].predicted_step = first_conflict_step(ego_paths[j], o, c);
    }
    try {
      w.metrics.push_back(score_warnings(ticks, c, w.dt, w.ego_hours));
    } catch (const InputError& e) {
      throw InputError(samples.file.path + ": " + e.what() + " (two samples of one agent at one time?)");
    }
    w.names.push_back(v.name);
  }
  return w;
}

OfflineWarningVariant cv_warning_variant(const SampleSet& samples) {
  return {"cv", [&samples](std::size_t i, Trajectory& out) {
            const EvalSample& s = samples.records[i];
            constant_velocity(s.history, static_cast<Eigen::Index>(s.future.size()), out);
          }};
}

OfflineWarningVariant ekf_mean_warning_variant(const SampleSet& samples, const PredictorConfig& predictor) {
  auto generator = std::make_shared<CandidateGenerator>(predictor);
  auto set = std::make_shared<CandidateSet>();
  return {"ekf_mean", [&samples, generator, set](std::size_t i, Trajectory& out) {
            const EvalSample& s = samples.records[i];
            const auto T = static_cast<Eigen::Index>(s.future.size());
            if (T != generator->horizon()) {
              throw InputError(samples.file.where(i) + ": the future has " + std::to_string(T) +
                               " points, the EKF horizon is " + std::to_string(generator->horizon()));
            }
            // Two points carry no acceleration or turn rate: constant velocity,
            // as the online chain does for short histories.
            if (s.history.size() < 3) {
              constant_velocity(s.history, T, out);
              return;
            }
            generator->generate(s.history, *set);
            out = Trajectory::Zero(T, 2);
            for (int m = 0; m < kNumModes; ++m) out += set->mode_probs[m] * set->candidates[m];
          }};
}

OfflineWarningVariant oracle_warning_variant(const SampleSet& samples) {
  return {"oracle", [&samples](std::size_t i, Trajectory& out) {
            const auto& f = samples.records[i].future;
            out.resize(static_cast<Eigen::Index>(f.size()), 2);
            for (std::size_t k = 0; k < f.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = f[k].transpose();
          }};
}

WarningEvaluation fusion_warnings(const SampleSet& samples, const PredictionSet& baseline,
                                  const std::vector<std::size_t>& base_of, const FusedSet& fused,
                                  const std::vector<std::size_t>& fused_of, const PredictorConfig& predictor,
                                  const WarningConfig& c) {
  std::vector<OfflineWarningVariant> v;
  v.push_back(cv_warning_variant(samples));
  v.push_back(ekf_mean_warning_variant(samples, predictor));
  v.push_back({"baseline", [&](std::size_t i, Trajectory& out) { out = baseline.records[base_of[i]].most_probable(); }});
  v.push_back({"fused", [&](std::size_t i, Trajectory& out) { out = fused.records[fused_of[i]].fused; }});
  v.push_back(oracle_warning_variant(samples));
  return score_offline_warnings(samples, v, c);
}

WarningEvaluation predictions_warnings(const SampleSet& samples, const std::vector<PredictionSet>& sets,
                                       const WarningConfig& c) {
  std::vector<OfflineWarningVariant> v;
  v.push_back(cv_warning_variant(samples));
  // The EKF runs with the method's constants on the samples' own dt and horizon.
  PredictorConfig predictor;
  for (const auto& s : samples.records) {
    if (!s.ego_future) continue;
    predictor.dt = s.dt;
    predictor.horizon = static_cast<int>(s.future.size());
    break;
  }
  std::vector<std::string> notes;
  if (predictor.horizon >= 1 && predictor.horizon <= kMaxSteps) {
    v.push_back(ekf_mean_warning_variant(samples, predictor));
  } else {
    notes.push_back("ekf_mean omitted: a horizon of " + std::to_string(predictor.horizon) + " points");
  }
  std::vector<std::vector<std::size_t>> of;
  of.reserve(sets.size());
  for (const PredictionSet& set : sets) {
    std::vector<std::string> ids;
    ids.reserve(set.records.size());
    for (const auto& r : set.records) ids.push_back(r.id);
    of.push_back(align_records(samples, set.file, ids));
  }
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const PredictionSet& set = sets[k];
    const bool clash = set.name == "cv" || set.name == "ekf_mean" || set.name == "oracle";
    const std::vector<std::size_t>& index = of[k];
    v.push_back({clash ? set.name + " (file)" : set.name,
                 [&set, &index](std::size_t i, Trajectory& out) { out = set.records[index[i]].most_probable(); }});
  }
  v.push_back(oracle_warning_variant(samples));
  WarningEvaluation w = score_offline_warnings(samples, v, c);
  w.notes.insert(w.notes.end(), notes.begin(), notes.end());
  return w;
}

nlohmann::ordered_json warning_evaluation_to_json(const WarningEvaluation& w) {
  nlohmann::ordered_json j;
  j["samples_with_ego_future"] = w.with_ego_future;
  j["skipped_self"] = w.self;
  j["skipped_out_of_radius"] = w.out_of_radius;
  j["scored_ticks"] = w.scored;
  j["ego_pose_extrapolated"] = w.ego_pose_extrapolated;
  j["egos"] = w.egos;
  j["dt"] = w.dt;
  j["ego_hours"] = w.ego_hours;
  j["config"] = warning_config_to_json(w.config);
  j["notes"] = w.notes;
  nlohmann::ordered_json variants = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < w.names.size(); ++k) variants[w.names[k]] = warning_metrics_to_json(w.metrics[k]);
  j["variants"] = std::move(variants);
  return j;
}

}  // namespace trajfuse
