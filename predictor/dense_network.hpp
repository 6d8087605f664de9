#pragma once
// A small fully connected network on Eigen, generic over the scalar type so
// that training can run in float and the gradient check in double
// (docs/fusion.md). Batches are column-major: one column per sample, one row
// per unit, so every layer is one matrix product W * X.
//
// Layers: z_l = W_l a_{l-1} + b_l; a_l = relu(z_l) for hidden layers, the
// last layer is linear (its outputs are logits; see softmax_columns).
// Parameter tensors are numbered 2l (W_l, out x in, row-major) and 2l+1
// (b_l), which is the order the optimiser and the checkpoint use.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "predictor/dense_rng.hpp"

namespace trajfuse {

template <class Scalar>
using BatchMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

template <class Scalar>
struct DenseLayer {
  using Weight = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Bias = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  Weight weight;  // out x in
  Bias bias;      // out
};

// Activations and back-propagated errors of one batch. Reused across calls:
// once sized for a batch width, forward and backward do not allocate again.
template <class Scalar>
struct DenseWorkspace {
  std::vector<BatchMatrix<Scalar>> activations;  // a_0..a_{L-1}; the last one holds logits
  std::vector<BatchMatrix<Scalar>> deltas;       // dL/dz_l
};

template <class Scalar>
class DenseNetwork {
 public:
  using Layer = DenseLayer<Scalar>;
  using TensorMap = Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>>;
  using ConstTensorMap = Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>>;

  DenseNetwork() = default;

  // sizes = [inputs, hidden..., outputs], at least two entries, all positive.
  // Parameters start at zero; call initialize() for a trainable start.
  explicit DenseNetwork(const std::vector<int>& sizes) {
    if (sizes.size() < 2) throw std::invalid_argument("a dense network needs at least 2 sizes");
    for (int s : sizes) {
      if (s < 1) throw std::invalid_argument("dense layer sizes must be positive");
    }
    layers_.resize(sizes.size() - 1);
    for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
      layers_[l].weight.setZero(sizes[l + 1], sizes[l]);
      layers_[l].bias.setZero(sizes[l + 1]);
    }
  }

  // He-uniform weights W ~ U(-sqrt(6/in), sqrt(6/in)) (He et al. 2015, for
  // ReLU), drawn row by row, layer by layer from SeededRandom(seed); zero biases.
  void initialize(std::uint64_t seed) {
    SeededRandom rng(seed);
    for (auto& layer : layers_) {
      const double bound = std::sqrt(6.0 / static_cast<double>(layer.weight.cols()));
      for (Eigen::Index r = 0; r < layer.weight.rows(); ++r) {
        for (Eigen::Index c = 0; c < layer.weight.cols(); ++c) {
          layer.weight(r, c) = static_cast<Scalar>(rng.uniform(-bound, bound));
        }
      }
      layer.bias.setZero();
    }
  }

  int num_layers() const { return static_cast<int>(layers_.size()); }
  int input_size() const { return layers_.empty() ? 0 : static_cast<int>(layers_.front().weight.cols()); }
  int output_size() const { return layers_.empty() ? 0 : static_cast<int>(layers_.back().weight.rows()); }
  std::vector<int> sizes() const {
    std::vector<int> s;
    if (layers_.empty()) return s;
    s.push_back(input_size());
    for (const auto& layer : layers_) s.push_back(static_cast<int>(layer.weight.rows()));
    return s;
  }
  Layer& layer(int l) { return layers_[l]; }
  const Layer& layer(int l) const { return layers_[l]; }

  // Parameter tensors, for optimisers and serialisation.
  int num_tensors() const { return 2 * num_layers(); }
  TensorMap tensor(int i) {
    Layer& layer = layers_[i / 2];
    return i % 2 == 0 ? TensorMap(layer.weight.data(), layer.weight.size())
                      : TensorMap(layer.bias.data(), layer.bias.size());
  }
  ConstTensorMap tensor(int i) const {
    const Layer& layer = layers_[i / 2];
    return i % 2 == 0 ? ConstTensorMap(layer.weight.data(), layer.weight.size())
                      : ConstTensorMap(layer.bias.data(), layer.bias.size());
  }
  std::string tensor_name(int i) const {
    return "layers[" + std::to_string(i / 2) + "]." + (i % 2 == 0 ? "weight" : "bias");
  }
  Eigen::Index num_parameters() const {
    Eigen::Index n = 0;
    for (int i = 0; i < num_tensors(); ++i) n += tensor(i).size();
    return n;
  }

  // Same shapes, every parameter zero: gradient buffers and optimiser moments.
  DenseNetwork zeros_like() const { return DenseNetwork(sizes()); }

  void set_zero() {
    for (auto& layer : layers_) {
      layer.weight.setZero();
      layer.bias.setZero();
    }
  }

  // this += other, tensor by tensor (same shapes).
  void add(const DenseNetwork& other) {
    for (std::size_t l = 0; l < layers_.size(); ++l) {
      layers_[l].weight += other.layers_[l].weight;
      layers_[l].bias += other.layers_[l].bias;
    }
  }

  template <class To>
  DenseNetwork<To> cast() const {
    DenseNetwork<To> out(sizes());
    for (int l = 0; l < num_layers(); ++l) {
      out.layer(l).weight = layers_[l].weight.template cast<To>();
      out.layer(l).bias = layers_[l].bias.template cast<To>();
    }
    return out;
  }

  // Logits for a batch x (input_size x B); the result lives in `ws`.
  template <class Derived>
  const BatchMatrix<Scalar>& forward(const Eigen::MatrixBase<Derived>& x,
                                     DenseWorkspace<Scalar>& ws) const {
    const int n = num_layers();
    ws.activations.resize(n);
    for (int l = 0; l < n; ++l) {
      const Layer& layer = layers_[l];
      BatchMatrix<Scalar>& a = ws.activations[l];
      a.resize(layer.weight.rows(), x.cols());
      if (l == 0) {
        a.noalias() = layer.weight * x;
      } else {
        a.noalias() = layer.weight * ws.activations[l - 1];
      }
      a.colwise() += layer.bias;
      if (l + 1 < n) a = a.cwiseMax(Scalar(0));
    }
    return ws.activations.back();
  }

  // Gradients of a loss with respect to every parameter, given the batch `x`
  // that forward() just ran on and d_out = dL/d(logits) (output_size x B).
  // Writes them into `grad` (shaped like this network, e.g. zeros_like()).
  template <class DerivedX, class DerivedD>
  void backward(const Eigen::MatrixBase<DerivedX>& x, DenseWorkspace<Scalar>& ws,
                const Eigen::MatrixBase<DerivedD>& d_out, DenseNetwork& grad) const {
    const int n = num_layers();
    ws.deltas.resize(n);
    ws.deltas[n - 1] = d_out;
    for (int l = n - 1; l >= 0; --l) {
      const BatchMatrix<Scalar>& delta = ws.deltas[l];
      Layer& g = grad.layers_[l];
      if (l == 0) {
        g.weight.noalias() = delta * x.transpose();
      } else {
        g.weight.noalias() = delta * ws.activations[l - 1].transpose();
      }
      g.bias.noalias() = delta.rowwise().sum();
      if (l == 0) break;
      // relu'(z) = 1 where the activation is positive (0 at z = 0).
      BatchMatrix<Scalar>& below = ws.deltas[l - 1];
      below.resize(layers_[l].weight.cols(), delta.cols());
      below.noalias() = layers_[l].weight.transpose() * delta;
      below.array() *= (ws.activations[l - 1].array() > Scalar(0)).template cast<Scalar>();
    }
  }

 private:
  std::vector<Layer> layers_;
};

// Column-wise softmax, shifted by each column's maximum (same result, no overflow).
template <class Scalar, class DerivedIn, class DerivedOut>
void softmax_columns(const Eigen::MatrixBase<DerivedIn>& logits, Eigen::MatrixBase<DerivedOut>& out) {
  for (Eigen::Index c = 0; c < logits.cols(); ++c) {
    const Scalar m = logits.col(c).maxCoeff();
    Scalar total(0);
    for (Eigen::Index r = 0; r < logits.rows(); ++r) {
      out(r, c) = std::exp(logits(r, c) - m);
      total += out(r, c);
    }
    for (Eigen::Index r = 0; r < logits.rows(); ++r) out(r, c) /= total;
  }
}

}  // namespace trajfuse
