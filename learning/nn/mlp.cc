#include "safedock/learning/nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>

#include "safedock/learning/nn/dense_kernels.h"
#include "safedock/learning/nn/text_io.h"

namespace safedock::nn {
namespace {

constexpr int kMlpFormatVersion = 1;

}  // namespace

template <typename T>
Mlp<T>::Mlp(std::vector<int> sizes, Activation hidden_activation)
    : sizes_(std::move(sizes)), hidden_activation_(hidden_activation) {
  if (sizes_.size() < 2) throw std::invalid_argument("Mlp: needs at least two sizes (input and output)");
  std::int64_t parameters = 0;
  for (std::size_t l = 0; l < sizes_.size(); ++l) {
    if (sizes_[l] <= 0) throw std::invalid_argument("Mlp: sizes must be positive, got " + std::to_string(sizes_[l]));
    if (l + 1 < sizes_.size()) parameters += (std::int64_t{sizes_[l]} + 1) * std::max(sizes_[l + 1], 0);
    if (parameters > kMaxParameters) {
      throw std::invalid_argument("Mlp: the sizes give more than " + std::to_string(kMaxParameters) + " parameters (" +
                                  std::to_string(parameters) + " in the first " + std::to_string(l + 1) + " layer(s))");
    }
  }
  layers_.reserve(sizes_.size() - 1);
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) layers_.emplace_back(sizes_[l], sizes_[l + 1]);
  activations_.resize(sizes_.size());
  grads_.resize(layers_.size());
}

template <typename T>
int Mlp<T>::num_parameters() const {
  int n = 0;
  for (const Dense<T>& layer : layers_) n += layer.num_parameters();
  return n;
}

template <typename T>
void Mlp<T>::InitOrthogonal(std::mt19937_64& rng, double hidden_gain, double output_gain) {
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    layers_[l].InitOrthogonal(l + 1 == layers_.size() ? output_gain : hidden_gain, rng);
  }
}

template <typename T>
void Mlp<T>::InitXavierUniform(std::mt19937_64& rng, double gain) {
  for (Dense<T>& layer : layers_) layer.InitXavierUniform(gain, rng);
}

template <typename T>
const typename Mlp<T>::Matrix& Mlp<T>::Forward(const Eigen::Ref<const Matrix>& x) {
  if (x.rows() != in_dim()) {
    throw std::invalid_argument("Mlp::Forward: input has " + std::to_string(x.rows()) + " rows, expected " +
                                std::to_string(in_dim()));
  }
  const Eigen::Index n = x.cols();
  activations_[0] = x;  // reallocates only when the batch size changes
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    Matrix& out = activations_[l + 1];
    if (out.rows() != sizes_[l + 1] || out.cols() != n) out.resize(sizes_[l + 1], n);
    layers_[l].Forward(activations_[l], out, l + 1 < layers_.size() ? hidden_activation_ : Activation::kIdentity);
  }
  has_forward_ = true;
  return activations_.back();
}

template <typename T>
void Mlp<T>::Infer(const Eigen::Ref<const Matrix>& x, InferenceWorkspace* w, Matrix* y) const {
  if (x.rows() != in_dim()) {
    throw std::invalid_argument("Mlp::Infer: input has " + std::to_string(x.rows()) + " rows, expected " +
                                std::to_string(in_dim()));
  }
  constexpr Eigen::Index kBlock = kInferenceBlock;
  w->blocks.resize(layers_.size() + 1);
  for (std::size_t l = 0; l <= layers_.size(); ++l) w->blocks[l].resize(sizes_[l], kBlock);
  const Eigen::Index n = x.cols();
  y->resize(out_dim(), n);
  for (Eigen::Index j = 0; j < n; j += kBlock) {
    const Eigen::Index width = std::min(kBlock, n - j);
    Matrix& in = w->blocks[0];
    in.leftCols(width) = x.middleCols(j, width);
    if (width < kBlock) in.rightCols(kBlock - width).setZero();
    for (std::size_t l = 0; l < layers_.size(); ++l) {
      layers_[l].Forward(w->blocks[l], w->blocks[l + 1],
                         l + 1 < layers_.size() ? hidden_activation_ : Activation::kIdentity);
    }
    y->middleCols(j, width) = w->blocks.back().leftCols(width);
  }
}

template <typename T>
const typename Mlp<T>::Matrix& Mlp<T>::Backward(const Eigen::Ref<const Matrix>& dy) {
  BackwardLayers(dy, /*input_gradient=*/true);
  return grads_[0];
}

template <typename T>
void Mlp<T>::AccumulateGradients(const Eigen::Ref<const Matrix>& dy) {
  BackwardLayers(dy, /*input_gradient=*/false);
}

template <typename T>
void Mlp<T>::BackwardLayers(const Eigen::Ref<const Matrix>& dy, bool input_gradient) {
  if (!has_forward_) throw std::logic_error("Mlp::Backward: no Forward before it");
  const Eigen::Index n = activations_[0].cols();
  if (dy.rows() != out_dim() || dy.cols() != n) {
    throw std::invalid_argument("Mlp::Backward: dY is " + std::to_string(dy.rows()) + "x" +
                                std::to_string(dy.cols()) + ", expected " + std::to_string(out_dim()) + "x" +
                                std::to_string(n));
  }
  const DenseKernelSet<T>& kernels = ActiveDenseKernels().For<T>();
  for (std::size_t k = layers_.size(); k-- > 0;) {
    const bool last = k + 1 == layers_.size();
    if (!last) {
      // grads_[k + 1] holds dL/d(output of layer k's activation); turn it into
      // dL/d(pre-activation) in place.
      Matrix& d = grads_[k + 1];
      kernels.activation_backward(hidden_activation_, static_cast<int>(d.rows()), static_cast<int>(n),
                                  activations_[k + 1].data(), static_cast<int>(d.rows()), d.data(),
                                  static_cast<int>(d.rows()));
    }
    const Eigen::Ref<const Matrix> dz = last ? dy : Eigen::Ref<const Matrix>(grads_[k + 1]);
    if (k == 0 && !input_gradient) {
      layers_[k].AccumulateGradients(activations_[k], dz);
      continue;
    }
    Matrix& dx = grads_[k];
    if (dx.rows() != sizes_[k] || dx.cols() != n) dx.resize(sizes_[k], n);
    layers_[k].Backward(activations_[k], dz, dx);
  }
}

template <typename T>
void Mlp<T>::ZeroGrad() {
  for (Dense<T>& layer : layers_) layer.ZeroGrad();
}

template <typename T>
void Mlp<T>::GetParameters(Vector* out) const {
  out->resize(num_parameters());
  Eigen::Index at = 0;
  for (const Dense<T>& layer : layers_) {
    const Eigen::Index w = layer.weight().size();
    out->segment(at, w) = layer.weight().reshaped();
    at += w;
    out->segment(at, layer.out_dim()) = layer.bias();
    at += layer.out_dim();
  }
}

template <typename T>
void Mlp<T>::SetParameters(const Vector& flat) {
  if (flat.size() != num_parameters()) {
    throw std::invalid_argument("Mlp::SetParameters: got " + std::to_string(flat.size()) + " values, expected " +
                                std::to_string(num_parameters()));
  }
  Eigen::Index at = 0;
  for (Dense<T>& layer : layers_) {
    const Eigen::Index w = layer.weight().size();
    layer.weight().reshaped() = flat.segment(at, w);
    at += w;
    layer.bias() = flat.segment(at, layer.out_dim());
    at += layer.out_dim();
  }
}

template <typename T>
void Mlp<T>::GetGradients(Vector* out) const {
  out->resize(num_parameters());
  Eigen::Index at = 0;
  for (const Dense<T>& layer : layers_) {
    const Eigen::Index w = layer.weight_grad().size();
    out->segment(at, w) = layer.weight_grad().reshaped();
    at += w;
    out->segment(at, layer.out_dim()) = layer.bias_grad();
    at += layer.out_dim();
  }
}

template <typename T>
void Mlp<T>::SetGradients(const Vector& flat) {
  if (flat.size() != num_parameters()) {
    throw std::invalid_argument("Mlp::SetGradients: got " + std::to_string(flat.size()) + " values, expected " +
                                std::to_string(num_parameters()));
  }
  Eigen::Index at = 0;
  for (Dense<T>& layer : layers_) {
    const Eigen::Index w = layer.weight_grad().size();
    layer.weight_grad().reshaped() = flat.segment(at, w);
    at += w;
    layer.bias_grad() = flat.segment(at, layer.out_dim());
    at += layer.out_dim();
  }
}

template <typename T>
void Mlp<T>::Write(std::ostream& os) const {
  os << "safedock-mlp " << kMlpFormatVersion << "\n";
  os << "activation " << ActivationName(hidden_activation_) << "\n";
  os << "sizes " << sizes_.size();
  for (int s : sizes_) os << ' ' << s;
  os << "\n";
  Vector flat;
  GetParameters(&flat);
  os << "parameters " << flat.size() << "\n";
  for (Eigen::Index i = 0; i < flat.size(); ++i) {
    detail::WriteExactDouble(os, static_cast<double>(flat[i]));
    os << '\n';
  }
  os << "end\n";
  if (!os) throw std::runtime_error("Mlp::Write: stream error");
}

template <typename T>
Mlp<T> Mlp<T>::Read(std::istream& is) {
  detail::TokenReader in(is, "Mlp");
  in.Expect("safedock-mlp");
  const std::int64_t version = in.NextInteger("version");
  if (version != kMlpFormatVersion) {
    in.Fail("unsupported format version " + std::to_string(version) + " (this build reads " +
            std::to_string(kMlpFormatVersion) + ")");
  }
  in.Expect("activation");
  Activation act = Activation::kTanh;
  const std::string act_name = in.Next("activation name");
  try {
    act = ActivationFromName(act_name);
  } catch (const std::invalid_argument& e) {
    in.Fail(e.what());
  }
  in.Expect("sizes");
  const std::int64_t count = in.NextInteger("size count");
  if (count < 2 || count > 1000) in.Fail("bad size count " + std::to_string(count));
  std::vector<int> sizes;
  for (std::int64_t i = 0; i < count; ++i) {
    const std::int64_t s = in.NextInteger("size");
    if (s <= 0 || s > (1 << 24)) in.Fail("bad layer size " + std::to_string(s));
    sizes.push_back(static_cast<int>(s));
  }
  // The count comes from the sizes before anything is allocated: a corrupt file's
  // sizes (up to 1000 layers of 2^24) must not allocate petabytes (found by tests/fuzz).
  std::int64_t expected = 0;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) expected += (std::int64_t{sizes[l]} + 1) * sizes[l + 1];
  if (expected > kMaxParameters) {
    in.Fail("the sizes give " + std::to_string(expected) + " parameters, more than an Mlp holds (" +
            std::to_string(kMaxParameters) + ")");
  }
  in.Expect("parameters");
  const std::int64_t n = in.NextInteger("parameter count");
  if (n != expected) {
    in.Fail("parameter count " + std::to_string(n) + " does not match the sizes (" + std::to_string(expected) + ")");
  }
  const Eigen::VectorXd flat = in.NextDoubleVector("parameter", n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(flat[i])) {
      in.Fail("parameter " + std::to_string(i) + " of " + std::to_string(n) + " is " + std::to_string(flat[i]) +
              ", expected a finite number");
    }
  }
  in.ExpectEnd();
  Mlp<T> mlp = [&] {
    try {
      return Mlp<T>(std::move(sizes), act);  // refuses networks too large to hold
    } catch (const std::invalid_argument& e) {
      in.Fail(e.what());
    }
  }();
  mlp.SetParameters(flat.cast<T>());
  return mlp;
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace safedock::nn
