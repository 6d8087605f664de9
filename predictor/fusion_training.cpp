#include "predictor/fusion_training.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <thread>

#include "predictor/dense_adam.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

using TrainScalar = float;
using TrainMatrix = BatchMatrix<TrainScalar>;

// Columns evaluated at once: bounds the workspace, not the result.
constexpr Eigen::Index kEvalChunk = 1024;

// The data of one shard of one mini-batch, gathered into contiguous columns.
struct Shard {
  TrainMatrix features, candidates, targets, d_logits;
  std::vector<TrainScalar> baseline_loss;
  std::vector<int> oracle;
  std::vector<double> weight;
  DenseWorkspace<TrainScalar> workspace;
  DenseNetwork<TrainScalar> grad;
  ObjectiveTerms terms;
};

struct TrainData {
  TrainMatrix features, candidates, targets;
  std::vector<TrainScalar> baseline_loss;
  std::vector<int> oracle;
  std::vector<double> weight;  // regime balance; empty: all 1 (the paper)
};

TrainData to_train_data(const FusionDataset& d, const FeatureStats& stats) {
  TrainData t;
  Eigen::MatrixXd x = d.features;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    stats.standardize({x.col(c).data(), static_cast<std::size_t>(x.rows())});
  }
  t.features = x.cast<TrainScalar>();
  t.candidates = d.candidates.cast<TrainScalar>();
  t.targets = d.targets.cast<TrainScalar>();
  t.baseline_loss.assign(d.baseline_loss.begin(), d.baseline_loss.end());
  t.oracle = d.oracle;
  return t;
}

void run_shard(const DenseNetwork<TrainScalar>& net, const TrainData& data,
               const std::vector<int>& order, Eigen::Index begin, Eigen::Index end, double scale,
               const FusionObjectiveConfig& objective, Shard& s) {
  const Eigen::Index n = end - begin;
  s.terms = ObjectiveTerms{};
  if (n == 0) {
    s.grad.set_zero();
    return;
  }
  s.features.resize(data.features.rows(), n);
  s.candidates.resize(data.candidates.rows(), n);
  s.targets.resize(data.targets.rows(), n);
  s.baseline_loss.resize(n);
  s.oracle.resize(n);
  s.weight.resize(data.weight.empty() ? 0 : n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const int i = order[begin + j];
    s.features.col(j) = data.features.col(i);
    s.candidates.col(j) = data.candidates.col(i);
    s.targets.col(j) = data.targets.col(i);
    s.baseline_loss[j] = data.baseline_loss[i];
    s.oracle[j] = data.oracle[i];
    if (!data.weight.empty()) s.weight[j] = data.weight[i];
  }
  const TrainMatrix& logits = net.forward(s.features, s.workspace);
  s.terms = fusion_objective<TrainScalar>(logits, s.candidates, s.targets,
                                          std::span<const TrainScalar>(s.baseline_loss),
                                          std::span<const int>(s.oracle), objective, scale,
                                          &s.d_logits, std::span<const double>(s.weight));
  net.backward(s.features, s.workspace, s.d_logits, s.grad);
}

}  // namespace

template <class Scalar>
AdeFde evaluate_fusion(const DenseNetwork<Scalar>& network, const BatchMatrix<Scalar>& features,
                       const BatchMatrix<Scalar>& candidates, const BatchMatrix<Scalar>& targets,
                       const std::vector<char>* gated) {
  const Eigen::Index total = features.cols();
  const Eigen::Index traj = targets.rows();
  const Eigen::Index k_count = candidates.rows() / traj;
  DenseWorkspace<Scalar> ws;
  BatchMatrix<Scalar> weights;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> fused(traj);
  double ade_sum = 0.0, fde_sum = 0.0;
  for (Eigen::Index begin = 0; begin < total; begin += kEvalChunk) {
    const Eigen::Index n = std::min(kEvalChunk, total - begin);
    const auto& logits = network.forward(features.middleCols(begin, n), ws);
    weights.resize(logits.rows(), n);
    softmax_columns<Scalar>(logits, weights);
    for (Eigen::Index j = 0; j < n; ++j) {
      if (gated && !gated->empty() && (*gated)[static_cast<std::size_t>(begin + j)]) {
        // Standstill gate: weights (1, 0, ..., 0), the output is C_0 exactly.
        weights.col(j).setZero();
        weights(0, j) = Scalar(1);
      }
      fused.setZero();
      for (Eigen::Index k = 0; k < k_count; ++k) {
        fused += weights(k, j) * candidates.col(begin + j).segment(k * traj, traj);
      }
      ade_sum += flat_ade(fused, targets.col(begin + j));
      fde_sum += flat_fde(fused, targets.col(begin + j));
    }
  }
  return {ade_sum / static_cast<double>(total), fde_sum / static_cast<double>(total)};
}

template AdeFde evaluate_fusion<float>(const DenseNetwork<float>&, const BatchMatrix<float>&,
                                       const BatchMatrix<float>&, const BatchMatrix<float>&,
                                       const std::vector<char>*);
template AdeFde evaluate_fusion<double>(const DenseNetwork<double>&, const BatchMatrix<double>&,
                                        const BatchMatrix<double>&, const BatchMatrix<double>&,
                                        const std::vector<char>*);

std::vector<double> regime_weights(const FusionDataset& train, double balance, bool include_gated) {
  if (!(balance > 0)) return {};
  const std::vector<char> none;
  const std::vector<char>& left_out = include_gated ? none : train.gated;
  constexpr int kRegimes = 6;
  std::array<double, kRegimes> count{};
  double total = 0.0;
  for (int i = 0; i < train.size(); ++i) {
    if (!left_out.empty() && left_out[static_cast<std::size_t>(i)]) continue;
    const int r = train.regime.empty() ? -1 : train.regime[static_cast<std::size_t>(i)];
    if (r < 0) {
      throw InputError("training sample " + std::to_string(i + 1) +
                       " has no regime label (extended.regime_balance needs the samples' 'regime')");
    }
    count[static_cast<std::size_t>(r)] += 1.0;
    total += 1.0;
  }
  int present = 0;
  for (double c : count) present += c > 0 ? 1 : 0;
  // (N / (R n_r))^balance: 1 = every regime weighs the same in the loss.
  std::vector<double> w(static_cast<std::size_t>(train.size()), 0.0);
  double sum = 0.0;
  for (int i = 0; i < train.size(); ++i) {
    if (!left_out.empty() && left_out[static_cast<std::size_t>(i)]) continue;
    const double n_r = count[static_cast<std::size_t>(train.regime[static_cast<std::size_t>(i)])];
    w[static_cast<std::size_t>(i)] = std::pow(total / (present * n_r), balance);
    sum += w[static_cast<std::size_t>(i)];
  }
  for (double& x : w) x *= total / sum;  // mean 1 over the trained samples
  return w;
}

FusionModel train_fusion(const PredictorConfig& predictor, const FusionConfig& config,
                         const FusionDataset& train, const FusionDataset& heldout,
                         const EpochCallback& on_epoch) {
  if (train.size() < 1) throw InputError("the training set is empty");
  if (heldout.size() < 1) throw InputError("the held-out set is empty");
  FusionModel model;
  model.predictor = predictor;
  model.fusion = config;
  model.stats = FeatureStats::compute(train.features, config.std_floor);

  std::vector<int> sizes = {train.layout.length()};
  sizes.insert(sizes.end(), config.hidden.begin(), config.hidden.end());
  sizes.push_back(train.layout.candidates());
  DenseNetwork<TrainScalar> net(sizes);
  net.initialize(static_cast<std::uint64_t>(config.seed));
  // A second stream for the epoch permutations, so changing the architecture
  // does not change the order in which samples are seen.
  SeededRandom shuffle_rng(static_cast<std::uint64_t>(config.seed) + 1);
  Adam<TrainScalar> adam(net, config.adam);
  const FusionObjectiveConfig objective = config.training_objective();

  TrainData data = to_train_data(train, model.stats);
  const bool train_on_gated = config.extended.standstill_gate.train_on_gated;
  data.weight = regime_weights(train, config.regime_balance(), train_on_gated);
  const TrainData held = to_train_data(heldout, model.stats);
  // Samples the standstill gate fixes to C_0 carry no gradient: left out,
  // unless train_on_gated (then trained like the paper, docs/fusion.md
  // "Robustness"). Without the gate, or with train_on_gated, this is 0..N-1,
  // so the paper's order is unchanged.
  std::vector<int> trainable;
  for (int i = 0; i < train.size(); ++i) {
    if (train_on_gated || train.gated.empty() || !train.gated[static_cast<std::size_t>(i)]) trainable.push_back(i);
  }
  if (trainable.empty()) throw InputError("every training sample is gated by the standstill gate");

  std::vector<Shard> shards(config.threads);
  for (auto& s : shards) s.grad = net.zeros_like();
  DenseNetwork<TrainScalar> best = net;
  double best_ade = 0.0;
  std::vector<int> order(trainable.size());

  for (int epoch = 1; epoch <= config.epochs; ++epoch) {
    const auto start = std::chrono::steady_clock::now();
    std::copy(trainable.begin(), trainable.end(), order.begin());
    shuffle_rng.shuffle(std::span<int>(order));
    EpochRecord record;
    record.epoch = epoch;
    const auto total = static_cast<Eigen::Index>(order.size());
    for (Eigen::Index begin = 0; begin < total; begin += config.batch_size) {
      const Eigen::Index batch = std::min<Eigen::Index>(config.batch_size, total - begin);
      const double scale = 1.0 / static_cast<double>(batch);
      const Eigen::Index count = static_cast<Eigen::Index>(shards.size());
      auto shard_range = [&](Eigen::Index s) {
        return std::pair<Eigen::Index, Eigen::Index>(begin + batch * s / count,
                                                     begin + batch * (s + 1) / count);
      };
      std::vector<std::thread> workers;
      for (Eigen::Index s = 1; s < count; ++s) {
        workers.emplace_back([&, s] {
          const auto [b, e] = shard_range(s);
          run_shard(net, data, order, b, e, scale, objective, shards[s]);
        });
      }
      const auto [b0, e0] = shard_range(0);
      run_shard(net, data, order, b0, e0, scale, objective, shards[0]);
      for (auto& w : workers) w.join();
      // Fixed summation order: shard 0, then 1, ... (determinism).
      ObjectiveTerms batch_terms = shards[0].terms;
      for (std::size_t s = 1; s < shards.size(); ++s) {
        shards[0].grad.add(shards[s].grad);
        batch_terms += shards[s].terms;
      }
      adam.step(net, shards[0].grad);
      const double weight = static_cast<double>(batch) / static_cast<double>(total);
      record.terms.smooth_l1 += weight * batch_terms.smooth_l1;
      record.terms.cross_entropy += weight * batch_terms.cross_entropy;
      record.terms.baseline_retention += weight * batch_terms.baseline_retention;
      record.terms.guard += weight * batch_terms.guard;
    }
    record.loss = record.terms.total(objective);
    const AdeFde eval = evaluate_fusion(net, held.features, held.candidates, held.targets, &heldout.gated);
    record.heldout_ade = eval.ade;
    record.heldout_fde = eval.fde;
    if (epoch == 1 || eval.ade < best_ade) {
      best_ade = eval.ade;
      best = net;
      model.training.best_epoch = epoch;
    }
    model.training.history.push_back(record);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (on_epoch) on_epoch(record, seconds);
  }

  model.network = best.cast<double>();
  // The kept network's held-out numbers in double precision: what `fuse` reproduces.
  Eigen::MatrixXd held_x = heldout.features;
  for (Eigen::Index c = 0; c < held_x.cols(); ++c) {
    model.stats.standardize({held_x.col(c).data(), static_cast<std::size_t>(held_x.rows())});
  }
  const AdeFde final_eval =
      evaluate_fusion(model.network, held_x, heldout.candidates, heldout.targets, &heldout.gated);
  TrainingSummary& summary = model.training;
  summary.epochs = config.epochs;
  summary.heldout_ade = final_eval.ade;
  summary.heldout_fde = final_eval.fde;
  summary.train_samples = train.size();
  summary.heldout_samples = heldout.size();
  const Eigen::Index traj = heldout.targets.rows();
  double base = 0.0, oracle = 0.0;
  for (int i = 0; i < heldout.size(); ++i) {
    base += flat_ade(heldout.candidates.col(i).head(traj), heldout.targets.col(i));
    oracle += flat_ade(heldout.candidates.col(i).segment(heldout.oracle[i] * traj, traj),
                       heldout.targets.col(i));
  }
  summary.heldout_baseline_ade = base / heldout.size();
  summary.heldout_oracle_ade = oracle / heldout.size();
  return model;
}

}  // namespace trajfuse
