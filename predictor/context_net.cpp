#include "predictor/context_net.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <ostream>

#include "predictor/checkpoint_io.hpp"
#include "predictor/config_reader.hpp"
#include "predictor/dense_rng.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"

namespace trajfuse {

// ---------------------------------------------------------------- config

void ContextNetConfig::validate(const std::string& where) const {
  encoder.validate(where);
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (modes < 1 || modes > 16) bad("network.modes", "must be between 1 and 16");
  if (hidden.empty()) bad("network.hidden", "must list at least one layer size");
  for (int h : hidden) {
    if (h < 1) bad("network.hidden", "sizes must be positive");
  }
  if (!(offset_scale > 0)) bad("network.offset_scale", "must be positive");
  if (!(std_floor > 0)) bad("network.std_floor", "must be positive");
  if (!(smooth_l1_beta > 0)) bad("training.smooth_l1_beta", "must be positive");
  if (!(l_cls >= 0)) bad("training.l_cls", "must be >= 0");
  if (!(adam.learning_rate > 0)) bad("training.learning_rate", "must be positive");
  if (epochs < 1) bad("training.epochs", "must be >= 1");
  if (batch_size < 1) bad("training.batch_size", "must be >= 1");
  if (seed < 0) bad("training.seed", "must be >= 0");
}

namespace {

ContextNetConfig config_from_node(const YAML::Node& node, const std::string& name) {
  ContextNetConfig c;
  YamlMap root(node, name, "");
  YamlMap enc = root.child("encoder");
  enc.read("history", c.encoder.history);
  enc.read("horizon", c.encoder.horizon);
  enc.read("dt", c.encoder.dt);
  enc.read("min_heading_step", c.encoder.min_heading_step);
  enc.read("rest_speed", c.encoder.rest_speed);
  enc.read("max_neighbors", c.encoder.max_neighbors);
  enc.read("neighbor_radius", c.encoder.neighbor_radius);
  enc.read("corridor_half_width", c.encoder.corridor_half_width);
  enc.read("side_lane_width", c.encoder.side_lane_width);
  enc.read("interaction_range", c.encoder.interaction_range);
  enc.read("max_heading_difference", c.encoder.max_heading_difference);
  enc.read("min_gap", c.encoder.min_gap);
  enc.read("max_closing_rate", c.encoder.max_closing_rate);
  enc.read("max_lanes", c.encoder.max_lanes);
  enc.read("lane_points", c.encoder.lane_points);
  enc.read("use_neighbors", c.encoder.use_neighbors);
  enc.read("use_interactions", c.encoder.use_interactions);
  enc.read("use_map", c.encoder.use_map);
  enc.read("use_ego", c.encoder.use_ego);
  enc.finish();
  YamlMap net = root.child("network");
  net.read("modes", c.modes);
  net.read("hidden", c.hidden);
  net.read("offset_scale", c.offset_scale);
  net.read("rest_gate", c.rest_gate);
  net.read("std_floor", c.std_floor);
  net.finish();
  YamlMap tr = root.child("training");
  tr.read("smooth_l1_beta", c.smooth_l1_beta);
  tr.read("l_cls", c.l_cls);
  tr.read("learning_rate", c.adam.learning_rate);
  tr.read("beta1", c.adam.beta1);
  tr.read("beta2", c.adam.beta2);
  tr.read("eps", c.adam.eps);
  tr.read("epochs", c.epochs);
  tr.read("batch_size", c.batch_size);
  tr.read("seed", c.seed);
  tr.finish();
  root.finish();
  c.validate(name);
  return c;
}

}  // namespace

ContextNetConfig load_context_net_config(const std::string& path) {
  return config_from_node(load_yaml_file(path), path);
}

ContextNetConfig context_net_config_from_yaml(const std::string& text, const std::string& name) {
  return config_from_node(load_yaml_text(text, name), name);
}

nlohmann::ordered_json context_net_config_to_json(const ContextNetConfig& c) {
  nlohmann::ordered_json j;
  j["encoder"] = context_encoder_config_to_json(c.encoder);
  j["network"] = {{"modes", c.modes}, {"hidden", c.hidden}, {"offset_scale", c.offset_scale}, {"rest_gate", c.rest_gate},
                  {"std_floor", c.std_floor}};
  j["training"] = {{"smooth_l1_beta", c.smooth_l1_beta}, {"l_cls", c.l_cls},
                   {"learning_rate", c.adam.learning_rate}, {"beta1", c.adam.beta1},
                   {"beta2", c.adam.beta2}, {"eps", c.adam.eps}, {"epochs", c.epochs},
                   {"batch_size", c.batch_size}, {"seed", c.seed}};
  return j;
}

// ---------------------------------------------------------------- data

namespace {

// Encoded samples: one column per sample.
struct EncodedSet {
  Eigen::MatrixXd features;  // F x N, unstandardised
  Eigen::MatrixXd cv;        // 2T x N, constant-velocity reference (agent frame)
  Eigen::MatrixXd truth;     // 2T x N, future in the agent frame (empty without truth)
  std::vector<FrameTransform> frames;
  std::vector<char> rest;    // at_rest per sample (the rest gate)
};

EncodedSet encode_all(std::span<const Sample> samples, const ContextEncoderConfig& c, bool with_truth) {
  const int F = c.length(), T = c.horizon;
  const auto N = static_cast<Eigen::Index>(samples.size());
  EncodedSet e;
  e.features.resize(F, N);
  e.cv.resize(2 * T, N);
  if (with_truth) e.truth.resize(2 * T, N);
  e.frames.resize(samples.size());
  e.rest.resize(samples.size());
  Trajectory cv;
  for (Eigen::Index i = 0; i < N; ++i) {
    const Sample& s = samples[i];
    if (s.history.empty()) throw InputError("sample '" + s.id + "' has an empty history");
    if (with_truth && static_cast<int>(s.future.size()) < T) {
      throw InputError("sample '" + s.id + "' has " + std::to_string(s.future.size()) + " future points, need " +
                       std::to_string(T));
    }
    e.frames[i] = agent_frame(s, c.min_heading_step);
    e.rest[i] = at_rest(s, c) ? 1 : 0;
    encode_context(s, c, e.frames[i], std::span<double>(e.features.col(i).data(), F));
    cv_reference(s, e.frames[i], T, cv);
    for (int t = 0; t < T; ++t) {
      e.cv(2 * t, i) = cv(t, 0);
      e.cv(2 * t + 1, i) = cv(t, 1);
      if (with_truth) {
        const Point2 y = e.frames[i].to_local(s.future[t]);
        e.truth(2 * t, i) = y.x();
        e.truth(2 * t + 1, i) = y.y();
      }
    }
  }
  return e;
}

Eigen::MatrixXd standardized(const Eigen::MatrixXd& x, const FeatureStats& stats) {
  Eigen::MatrixXd out = x;
  for (Eigen::Index i = 0; i < out.cols(); ++i) stats.standardize(std::span<double>(out.col(i).data(), out.rows()));
  return out;
}

double smooth_l1(double x, double beta) { return std::abs(x) < beta ? 0.5 * x * x / beta : std::abs(x) - 0.5 * beta; }
double smooth_l1_grad(double x, double beta) { return std::abs(x) < beta ? x / beta : (x > 0 ? 1.0 : -1.0); }

struct Scores {
  double ade = 0, fde = 0, min_ade = 0;
};

// ADE/FDE of the most probable mode and minADE over the modes.
Scores score(const DenseNetwork<float>& net, const Eigen::MatrixXf& x, const EncodedSet& e, const ContextNetConfig& c) {
  const int T = c.encoder.horizon, K = c.modes;
  DenseWorkspace<float> ws;
  Scores s;
  const Eigen::Index N = x.cols();
  const Eigen::Index chunk = 4096;
  for (Eigen::Index start = 0; start < N; start += chunk) {
    const Eigen::Index n = std::min(chunk, N - start);
    const auto& out = net.forward(x.middleCols(start, n), ws);
    for (Eigen::Index b = 0; b < n; ++b) {
      const Eigen::Index i = start + b;
      int best = 0;
      for (int k = 1; k < K; ++k) {
        if (out(K * 2 * T + k, b) > out(K * 2 * T + best, b)) best = k;
      }
      // The rest gate: the most probable mode of an agent at rest stands
      // still, i.e. stays at the agent frame's origin.
      const bool gated = c.rest_gate && e.rest[i];
      double min_ade = INFINITY;
      for (int k = 0; k < K; ++k) {
        double ade = 0, fde = 0;
        const bool still = gated && k == best;
        for (int t = 0; t < T; ++t) {
          const double px = still ? 0.0 : e.cv(2 * t, i) + c.offset_scale * out(k * 2 * T + 2 * t, b);
          const double py = still ? 0.0 : e.cv(2 * t + 1, i) + c.offset_scale * out(k * 2 * T + 2 * t + 1, b);
          const double dx = px - e.truth(2 * t, i);
          const double dy = py - e.truth(2 * t + 1, i);
          const double d = std::sqrt(dx * dx + dy * dy);
          ade += d / T;
          if (t == T - 1) fde = d;
        }
        min_ade = std::min(min_ade, ade);
        if (k == best) {
          s.ade += ade;
          s.fde += fde;
        }
      }
      s.min_ade += min_ade;
    }
  }
  if (N > 0) {
    s.ade /= static_cast<double>(N);
    s.fde /= static_cast<double>(N);
    s.min_ade /= static_cast<double>(N);
  }
  return s;
}

double cv_ade(const EncodedSet& e, int T) {
  double total = 0;
  for (Eigen::Index i = 0; i < e.cv.cols(); ++i) {
    for (int t = 0; t < T; ++t) {
      total += std::hypot(e.cv(2 * t, i) - e.truth(2 * t, i), e.cv(2 * t + 1, i) - e.truth(2 * t + 1, i)) / T;
    }
  }
  return e.cv.cols() > 0 ? total / static_cast<double>(e.cv.cols()) : 0.0;
}

}  // namespace

// ---------------------------------------------------------------- training

ContextNetModel train_context_net(const std::vector<Sample>& train, const std::vector<Sample>& heldout,
                                  const ContextNetConfig& c, std::ostream* progress) {
  c.validate("context_net config");
  if (train.empty()) throw InputError("context_net: the training set is empty");
  if (heldout.empty()) throw InputError("context_net: the held-out set is empty");
  const int T = c.encoder.horizon, K = c.modes, O = c.output_size();
  const EncodedSet tr = encode_all(train, c.encoder, true);
  const EncodedSet ho = encode_all(heldout, c.encoder, true);

  ContextNetModel model;
  model.config = c;
  model.stats = FeatureStats::compute(tr.features, c.std_floor);
  const Eigen::MatrixXf x_train = standardized(tr.features, model.stats).cast<float>();
  const Eigen::MatrixXf x_held = standardized(ho.features, model.stats).cast<float>();

  std::vector<int> sizes = {c.encoder.length()};
  sizes.insert(sizes.end(), c.hidden.begin(), c.hidden.end());
  sizes.push_back(O);
  DenseNetwork<double> init(sizes);
  init.initialize(static_cast<std::uint64_t>(c.seed));
  // Start every mode at constant velocity: zero output layer, so that early
  // training refines CV instead of unlearning random offsets.
  init.layer(init.num_layers() - 1).weight.setZero();
  DenseNetwork<float> net = init.cast<float>();
  DenseNetwork<float> grad = net.zeros_like();
  DenseNetwork<float> best = net;
  Adam<float> adam(net, c.adam);
  DenseWorkspace<float> ws;
  SeededRandom rng(static_cast<std::uint64_t>(c.seed) ^ 0x636f6e746578ULL);

  const Eigen::Index N = x_train.cols();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(N));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  Eigen::MatrixXf xb, dout;
  double best_ade = INFINITY;
  ContextNetTraining& summary = model.training;
  summary.train_samples = static_cast<int>(train.size());
  summary.heldout_samples = static_cast<int>(heldout.size());
  summary.heldout_cv_ade = cv_ade(ho, T);

  for (int epoch = 1; epoch <= c.epochs; ++epoch) {
    rng.shuffle(std::span<Eigen::Index>(order));
    double reg_sum = 0, cls_sum = 0;
    for (Eigen::Index start = 0; start < N; start += c.batch_size) {
      const Eigen::Index B = std::min<Eigen::Index>(c.batch_size, N - start);
      xb.resize(x_train.rows(), B);
      for (Eigen::Index b = 0; b < B; ++b) xb.col(b) = x_train.col(order[start + b]);
      const auto& out = net.forward(xb, ws);
      dout.setZero(O, B);
      for (Eigen::Index b = 0; b < B; ++b) {
        const Eigen::Index i = order[start + b];
        // Winner: the mode closest to the truth (ADE), lowest index on ties.
        int win = 0;
        double win_ade = INFINITY;
        for (int k = 0; k < K; ++k) {
          double ade = 0;
          for (int t = 0; t < T; ++t) {
            const double dx = tr.cv(2 * t, i) + c.offset_scale * out(k * 2 * T + 2 * t, b) - tr.truth(2 * t, i);
            const double dy = tr.cv(2 * t + 1, i) + c.offset_scale * out(k * 2 * T + 2 * t + 1, b) - tr.truth(2 * t + 1, i);
            ade += std::sqrt(dx * dx + dy * dy);
          }
          if (ade < win_ade) {
            win_ade = ade;
            win = k;
          }
        }
        for (int j = 0; j < 2 * T; ++j) {
          const double diff = tr.cv(j, i) + c.offset_scale * out(win * 2 * T + j, b) - tr.truth(j, i);
          reg_sum += smooth_l1(diff, c.smooth_l1_beta) / (2 * T);
          dout(win * 2 * T + j, b) =
              static_cast<float>(smooth_l1_grad(diff, c.smooth_l1_beta) / (2 * T) * c.offset_scale / static_cast<double>(B));
        }
        // Cross-entropy of the mode logits against the winner.
        double m = -INFINITY;
        for (int k = 0; k < K; ++k) m = std::max(m, static_cast<double>(out(K * 2 * T + k, b)));
        double total = 0;
        for (int k = 0; k < K; ++k) total += std::exp(out(K * 2 * T + k, b) - m);
        for (int k = 0; k < K; ++k) {
          const double p = std::exp(out(K * 2 * T + k, b) - m) / total;
          dout(K * 2 * T + k, b) = static_cast<float>(c.l_cls * (p - (k == win ? 1.0 : 0.0)) / static_cast<double>(B));
          if (k == win) cls_sum += -std::log(std::max(p, 1e-300));
        }
      }
      net.backward(xb, ws, dout, grad);
      adam.step(net, grad);
    }
    const Scores s = score(net, x_held, ho, c);
    ContextNetEpoch rec{epoch, reg_sum / static_cast<double>(N), cls_sum / static_cast<double>(N), s.ade, s.min_ade};
    summary.history.push_back(rec);
    if (s.ade < best_ade) {
      best_ade = s.ade;
      best = net;
      summary.best_epoch = epoch;
    }
    if (progress) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "epoch %3d  wta_smooth_l1 %.4f  mode_ce %.4f  heldout ADE %.3f m  minADE_%d %.3f m%s\n", epoch,
                    rec.regression, rec.classification, s.ade, K, s.min_ade, epoch == summary.best_epoch ? "  *" : "");
      *progress << line << std::flush;
    }
  }
  summary.epochs = c.epochs;
  model.network = best.cast<double>();
  const Scores final_scores = score(model.network.cast<float>(), x_held, ho, c);
  summary.heldout_ade = final_scores.ade;
  summary.heldout_fde = final_scores.fde;
  summary.heldout_min_ade = final_scores.min_ade;
  return model;
}

// ---------------------------------------------------------------- checkpoint

std::string context_net_to_text(const ContextNetModel& m) {
  nlohmann::ordered_json j;
  j["format"] = kContextNetCheckpointFormat;
  j["provenance"] = m.provenance;
  j["config"] = context_net_config_to_json(m.config);
  j["features"] = {{"length", m.config.encoder.length()}, {"mean", m.stats.mean}, {"std", m.stats.std}};
  nlohmann::ordered_json network;
  network["hidden_activation"] = "relu";
  network["output"] = "modes x (2 x horizon) offsets from constant velocity, then mode logits";
  network["layers"] = dense_layers_to_json(m.network);
  j["network"] = std::move(network);
  const auto& t = m.training;
  nlohmann::ordered_json training;
  training["epochs"] = t.epochs;
  training["best_epoch"] = t.best_epoch;
  training["heldout_ade"] = t.heldout_ade;
  training["heldout_fde"] = t.heldout_fde;
  training["heldout_min_ade"] = t.heldout_min_ade;
  training["heldout_cv_ade"] = t.heldout_cv_ade;
  training["train_samples"] = t.train_samples;
  training["heldout_samples"] = t.heldout_samples;
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const auto& e : t.history) {
    history.push_back({{"epoch", e.epoch}, {"wta_smooth_l1", e.regression}, {"mode_ce", e.classification},
                       {"heldout_ade", e.heldout_ade}, {"heldout_min_ade", e.heldout_min_ade}});
  }
  training["history"] = std::move(history);
  j["training"] = std::move(training);
  return seal_with_checksum(j);
}

ContextNetModel context_net_from_text(const std::string& text, const std::string& name) {
  const auto j = open_sealed(text, name, kContextNetCheckpointFormat);
  JsonFieldReader r(name);
  ContextNetModel m;
  m.provenance = r.object(j, "provenance", "");
  m.config = context_net_config_from_yaml(r.object(j, "config", "").dump(), name + ": config");
  const int F = m.config.encoder.length();
  const auto& features = r.object(j, "features", "");
  if (r.integer(features, "length", "features") != F) r.fail("features.length", "disagrees with config.encoder");
  m.stats.mean = r.numbers(features, "mean", "features", static_cast<std::size_t>(F));
  m.stats.std = r.numbers(features, "std", "features", static_cast<std::size_t>(F));
  for (int i = 0; i < F; ++i) {
    if (!(m.stats.std[i] > 0)) r.fail("features.std[" + std::to_string(i) + "]", "must be positive");
  }
  std::vector<int> sizes = {F};
  sizes.insert(sizes.end(), m.config.hidden.begin(), m.config.hidden.end());
  sizes.push_back(m.config.output_size());
  const auto& network = r.object(j, "network", "");
  m.network = dense_layers_from_json(r.get(network, "layers", "network"), sizes, r, "network.layers");
  const auto& training = r.object(j, "training", "");
  auto& t = m.training;
  t.epochs = r.integer(training, "epochs", "training");
  t.best_epoch = r.integer(training, "best_epoch", "training");
  t.heldout_ade = r.number(training, "heldout_ade", "training");
  t.heldout_fde = r.number(training, "heldout_fde", "training");
  t.heldout_min_ade = r.number(training, "heldout_min_ade", "training");
  t.heldout_cv_ade = r.number(training, "heldout_cv_ade", "training");
  t.train_samples = r.integer(training, "train_samples", "training");
  t.heldout_samples = r.integer(training, "heldout_samples", "training");
  const auto& history = r.get(training, "history", "training");
  if (!history.is_array()) r.fail("training.history", "must be a list");
  for (std::size_t i = 0; i < history.size(); ++i) {
    const std::string p = "training.history[" + std::to_string(i) + "]";
    t.history.push_back({r.integer(history[i], "epoch", p), r.number(history[i], "wta_smooth_l1", p),
                         r.number(history[i], "mode_ce", p), r.number(history[i], "heldout_ade", p),
                         r.number(history[i], "heldout_min_ade", p)});
  }
  return m;
}

void save_context_net(const std::string& path, const ContextNetModel& model) {
  write_made_text_file_atomic(path, [&] { return context_net_to_text(model); });
}

ContextNetModel load_context_net(const std::string& path) { return context_net_from_text(read_text_file(path), path); }

// ---------------------------------------------------------------- inference

ContextNetPredictor::ContextNetPredictor(ContextNetModel model)
    : model_(std::move(model)), network_(model_.network.cast<float>()) {}

void ContextNetPredictor::predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) {
  const ContextNetConfig& c = model_.config;
  const int T = c.encoder.horizon, K = c.modes, F = c.encoder.length();
  if (horizon != T) {
    throw InputError("context_net was trained for horizon " + std::to_string(T) + ", asked for " +
                     std::to_string(horizon));
  }
  const auto N = static_cast<Eigen::Index>(agents.size());
  inputs_.resize(F, N);
  features_.resize(static_cast<std::size_t>(F));
  std::vector<FrameTransform> frames(agents.size());
  std::vector<Trajectory> cvs(agents.size());
  rest_.assign(agents.size(), false);
  for (Eigen::Index i = 0; i < N; ++i) {
    const Sample& s = agents[i];
    if (s.history.empty()) throw InputError("sample '" + s.id + "' has an empty history");
    frames[i] = agent_frame(s, c.encoder.min_heading_step);
    encode_context(s, c.encoder, frames[i], features_);
    model_.stats.standardize(features_);
    for (int f = 0; f < F; ++f) inputs_(f, i) = static_cast<float>(features_[f]);
    cv_reference(s, frames[i], T, cvs[i]);
    rest_[static_cast<std::size_t>(i)] = c.rest_gate && at_rest(s, c.encoder);
  }
  out.resize(agents.size());
  if (N == 0) return;
  const auto& raw = network_.forward(inputs_, workspace_);
  for (Eigen::Index i = 0; i < N; ++i) {
    Prediction& p = out[i];
    p.id = agents[i].id;
    p.modes.resize(K);
    p.probs.resize(K);
    double m = -INFINITY;
    for (int k = 0; k < K; ++k) m = std::max(m, static_cast<double>(raw(K * 2 * T + k, i)));
    double total = 0;
    for (int k = 0; k < K; ++k) total += (p.probs[k] = std::exp(raw(K * 2 * T + k, i) - m));
    for (int k = 0; k < K; ++k) {
      p.probs[k] /= total;
      p.modes[k].resize(T, 2);
      for (int t = 0; t < T; ++t) {
        const Point2 local(cvs[i](t, 0) + c.offset_scale * raw(k * 2 * T + 2 * t, i),
                           cvs[i](t, 1) + c.offset_scale * raw(k * 2 * T + 2 * t + 1, i));
        p.modes[k].row(t) = frames[i].to_world(local).transpose();
      }
    }
    if (rest_[static_cast<std::size_t>(i)]) {
      Trajectory& still = p.modes[static_cast<std::size_t>(&p.most_probable() - p.modes.data())];
      for (int t = 0; t < T; ++t) still.row(t) = agents[i].history.back().transpose();
    }
  }
}

}  // namespace trajfuse
