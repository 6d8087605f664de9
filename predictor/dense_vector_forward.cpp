#include "predictor/dense_vector_forward.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace trajfuse {

namespace {

// Y = W X + b (then ReLU when asked) for `n` inputs at once, every matrix
// column-major: W is out x in, X in x n, Y out x n. Each output sums its
// terms in the order j = 0, 1, ..., in - 1.

void affine_portable(const double* w, const double* b, const double* x, int out, int in, int n, bool relu,
                     double* y) {
  for (int c = 0; c < n; ++c) {
    double* yc = y + static_cast<std::ptrdiff_t>(c) * out;
    const double* xc = x + static_cast<std::ptrdiff_t>(c) * in;
    for (int r = 0; r < out; ++r) yc[r] = b[r];
    for (int j = 0; j < in; ++j) {
      const double xj = xc[j];
      const double* col = w + static_cast<std::ptrdiff_t>(j) * out;
      for (int r = 0; r < out; ++r) yc[r] += xj * col[r];
    }
    if (relu) {
      for (int r = 0; r < out; ++r) yc[r] = std::max(yc[r], 0.0);
    }
  }
}

// AVX2 + FMA: tiles of 8 outputs x 4 inputs held in 8 registers while j
// runs, so every weight is read from cache once per four agents (the two
// hidden layers' weights, 280 KB for the default, live in L2, and reading
// them was the bound), then one tile of 4 outputs (the last layer's 7 or 9
// logits); two or three agents left over run in tiles of 16 outputs x 2, a
// last odd one on its own (32-output tiles), and outputs beyond the last full
// tile use scalar FMAs in the same order.
__attribute__((target("avx2,fma"))) void affine_avx2(const double* w, const double* b, const double* x, int out,
                                                      int in, int n, bool relu, double* y) {
  int c = 0;
  const int rows8 = out - out % 8;
  for (; c + 3 < n; c += 4) {
    const double* xs[4];
    double* ys[4];
    for (int k = 0; k < 4; ++k) {
      xs[k] = x + static_cast<std::ptrdiff_t>(c + k) * in;
      ys[k] = y + static_cast<std::ptrdiff_t>(c + k) * out;
    }
    for (int r = 0; r < rows8; r += 8) {
      __m256d a[4][2];
      const __m256d b0 = _mm256_loadu_pd(b + r), b1 = _mm256_loadu_pd(b + r + 4);
      for (int k = 0; k < 4; ++k) {
        a[k][0] = b0;
        a[k][1] = b1;
      }
      for (int j = 0; j < in; ++j) {
        const double* col = w + static_cast<std::ptrdiff_t>(j) * out + r;
        const __m256d w0 = _mm256_loadu_pd(col), w1 = _mm256_loadu_pd(col + 4);
        for (int k = 0; k < 4; ++k) {
          const __m256d s = _mm256_set1_pd(xs[k][j]);
          a[k][0] = _mm256_fmadd_pd(w0, s, a[k][0]);
          a[k][1] = _mm256_fmadd_pd(w1, s, a[k][1]);
        }
      }
      for (int k = 0; k < 4; ++k) {
        if (relu) {
          a[k][0] = _mm256_max_pd(a[k][0], _mm256_setzero_pd());
          a[k][1] = _mm256_max_pd(a[k][1], _mm256_setzero_pd());
        }
        _mm256_storeu_pd(ys[k] + r, a[k][0]);
        _mm256_storeu_pd(ys[k] + r + 4, a[k][1]);
      }
    }
    int r4 = rows8;
    if (out - r4 >= 4) {  // one tile of 4 outputs x 4 agents (the last layer's 7 or 9 logits)
      __m256d a[4];
      for (int k = 0; k < 4; ++k) a[k] = _mm256_loadu_pd(b + r4);
      for (int j = 0; j < in; ++j) {
        const __m256d wv = _mm256_loadu_pd(w + static_cast<std::ptrdiff_t>(j) * out + r4);
        for (int k = 0; k < 4; ++k) a[k] = _mm256_fmadd_pd(wv, _mm256_set1_pd(xs[k][j]), a[k]);
      }
      for (int k = 0; k < 4; ++k) {
        if (relu) a[k] = _mm256_max_pd(a[k], _mm256_setzero_pd());
        _mm256_storeu_pd(ys[k] + r4, a[k]);
      }
      r4 += 4;
    }
    for (int r = r4; r < out; ++r) {
      for (int k = 0; k < 4; ++k) {
        double acc = b[r];
        for (int j = 0; j < in; ++j) acc = std::fma(w[static_cast<std::ptrdiff_t>(j) * out + r], xs[k][j], acc);
        ys[k][r] = relu ? std::max(acc, 0.0) : acc;
      }
    }
  }
  const int rows = out - out % 16;
  for (; c + 1 < n; c += 2) {
    const double* x0 = x + static_cast<std::ptrdiff_t>(c) * in;
    const double* x1 = x0 + in;
    double* y0 = y + static_cast<std::ptrdiff_t>(c) * out;
    double* y1 = y0 + out;
    for (int r = 0; r < rows; r += 16) {
      __m256d a[4], d[4];
      for (int i = 0; i < 4; ++i) a[i] = d[i] = _mm256_loadu_pd(b + r + 4 * i);
      for (int j = 0; j < in; ++j) {
        const double* col = w + static_cast<std::ptrdiff_t>(j) * out + r;
        const __m256d s0 = _mm256_set1_pd(x0[j]), s1 = _mm256_set1_pd(x1[j]);
        for (int i = 0; i < 4; ++i) {
          const __m256d wv = _mm256_loadu_pd(col + 4 * i);
          a[i] = _mm256_fmadd_pd(wv, s0, a[i]);
          d[i] = _mm256_fmadd_pd(wv, s1, d[i]);
        }
      }
      if (relu) {
        const __m256d zero = _mm256_setzero_pd();
        for (int i = 0; i < 4; ++i) {
          a[i] = _mm256_max_pd(a[i], zero);
          d[i] = _mm256_max_pd(d[i], zero);
        }
      }
      for (int i = 0; i < 4; ++i) {
        _mm256_storeu_pd(y0 + r + 4 * i, a[i]);
        _mm256_storeu_pd(y1 + r + 4 * i, d[i]);
      }
    }
    for (int r = rows; r < out; ++r) {
      double s0 = b[r], s1 = b[r];
      for (int j = 0; j < in; ++j) {
        const double wv = w[static_cast<std::ptrdiff_t>(j) * out + r];
        s0 = std::fma(wv, x0[j], s0);
        s1 = std::fma(wv, x1[j], s1);
      }
      y0[r] = relu ? std::max(s0, 0.0) : s0;
      y1[r] = relu ? std::max(s1, 0.0) : s1;
    }
  }
  // A single column: tiles of 32 outputs, so that eight independent FMA
  // chains hide the FMA latency (16 outputs would leave it latency-bound).
  const int rows32 = out - out % 32;
  for (; c < n; ++c) {
    const double* x0 = x + static_cast<std::ptrdiff_t>(c) * in;
    double* y0 = y + static_cast<std::ptrdiff_t>(c) * out;
    for (int r = 0; r < rows32; r += 32) {
      __m256d a[8];
      for (int i = 0; i < 8; ++i) a[i] = _mm256_loadu_pd(b + r + 4 * i);
      for (int j = 0; j < in; ++j) {
        const double* col = w + static_cast<std::ptrdiff_t>(j) * out + r;
        const __m256d s0 = _mm256_set1_pd(x0[j]);
        for (int i = 0; i < 8; ++i) a[i] = _mm256_fmadd_pd(_mm256_loadu_pd(col + 4 * i), s0, a[i]);
      }
      for (int i = 0; i < 8; ++i) {
        if (relu) a[i] = _mm256_max_pd(a[i], _mm256_setzero_pd());
        _mm256_storeu_pd(y0 + r + 4 * i, a[i]);
      }
    }
    for (int r = rows32; r < out; ++r) {
      double s0 = b[r];
      for (int j = 0; j < in; ++j) s0 = std::fma(w[static_cast<std::ptrdiff_t>(j) * out + r], x0[j], s0);
      y0[r] = relu ? std::max(s0, 0.0) : s0;
    }
  }
}

bool cpu_has_avx2_fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

void affine(const double* w, const double* b, const double* x, int out, int in, int n, bool relu, double* y) {
  if (cpu_has_avx2_fma()) {
    affine_avx2(w, b, x, out, in, n, relu, y);
  } else {
    affine_portable(w, b, x, out, in, n, relu, y);
  }
}

}  // namespace

DenseVectorForward::DenseVectorForward(const DenseNetwork<double>& network) : sizes_(network.sizes()) {
  for (int l = 0; l < network.num_layers(); ++l) {
    weights_.emplace_back(network.layer(l).weight);  // row-major -> column-major copy
    biases_.emplace_back(network.layer(l).bias);
    buffers_.emplace_back(Eigen::MatrixXd::Zero(network.layer(l).weight.rows(), 1));
  }
}

std::span<const double> DenseVectorForward::forward(std::span<const double> x) {
  run(x.data(), 1);
  return {buffers_.back().data(), static_cast<std::size_t>(buffers_.back().rows())};
}

const Eigen::MatrixXd& DenseVectorForward::forward_batch(const Eigen::MatrixXd& x) {
  run(x.data(), static_cast<int>(x.cols()));
  return buffers_.back();
}

void DenseVectorForward::run(const double* x, int n) {
  const int layers = static_cast<int>(weights_.size());
  for (int l = 0; l < layers; ++l) {
    if (buffers_[l].cols() < n) buffers_[l].resize(buffers_[l].rows(), n);
  }
  const double* in = x;
  for (int l = 0; l < layers; ++l) {
    const auto& W = weights_[l];
    affine(W.data(), biases_[l].data(), in, static_cast<int>(W.rows()), static_cast<int>(W.cols()), n, l + 1 < layers,
           buffers_[l].data());
    in = buffers_[l].data();
  }
}

}  // namespace trajfuse
