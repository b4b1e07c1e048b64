#include "safedock/learning/nn/dense.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

#include "safedock/learning/nn/check_shape.h"
#include "safedock/learning/nn/dense_kernels.h"

namespace safedock::nn {
namespace {

void CheckShape(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols) {
  nn::CheckShape("Dense", what, rows, cols, want_rows, want_cols);
}

}  // namespace

double UniformUnit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double StandardNormal(std::mt19937_64& rng) {
  // Box-Muller; 1 - u lies in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - UniformUnit(rng);
  const double u2 = UniformUnit(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

template <typename T>
Dense<T>::Dense(int in_dim, int out_dim) {
  if (in_dim <= 0 || out_dim <= 0) {
    throw std::invalid_argument("Dense: sizes must be positive, got in_dim " + std::to_string(in_dim) +
                                ", out_dim " + std::to_string(out_dim));
  }
  weight_ = Matrix::Zero(out_dim, in_dim);
  bias_ = Vector::Zero(out_dim);
  weight_grad_ = Matrix::Zero(out_dim, in_dim);
  bias_grad_ = Vector::Zero(out_dim);
}

template <typename T>
void Dense<T>::Forward(const Eigen::Ref<const Matrix>& x, Eigen::Ref<Matrix> y, Activation activation) const {
  CheckShape("Forward input", x.rows(), x.cols(), in_dim(), x.cols());
  CheckShape("Forward output", y.rows(), y.cols(), out_dim(), x.cols());
  const int n = static_cast<int>(x.cols());
  if (n == 0) return;
  const DenseKernelSet<T>& k = ActiveDenseKernels().For<T>();
  k.gemm(false, false, out_dim(), n, in_dim(), weight_.data(), out_dim(), x.data(), static_cast<int>(x.outerStride()),
         T(0), y.data(), static_cast<int>(y.outerStride()));
  k.bias_activation(activation, out_dim(), n, bias_.data(), y.data(), static_cast<int>(y.outerStride()));
}

template <typename T>
void Dense<T>::AccumulateGradients(const Eigen::Ref<const Matrix>& x, const Eigen::Ref<const Matrix>& dy) {
  CheckShape("Backward input", x.rows(), x.cols(), in_dim(), x.cols());
  CheckShape("Backward dY", dy.rows(), dy.cols(), out_dim(), x.cols());
  const int n = static_cast<int>(x.cols());
  if (n == 0) return;
  const DenseKernelSet<T>& k = ActiveDenseKernels().For<T>();
  const int lddy = static_cast<int>(dy.outerStride());
  k.gemm(false, true, out_dim(), in_dim(), n, dy.data(), lddy, x.data(), static_cast<int>(x.outerStride()), T(1),
         weight_grad_.data(), out_dim());
  k.row_sum_add(out_dim(), n, dy.data(), lddy, bias_grad_.data());
}

template <typename T>
void Dense<T>::Backward(const Eigen::Ref<const Matrix>& x, const Eigen::Ref<const Matrix>& dy,
                        Eigen::Ref<Matrix> dx) {
  AccumulateGradients(x, dy);
  CheckShape("Backward dX", dx.rows(), dx.cols(), in_dim(), x.cols());
  const int n = static_cast<int>(x.cols());
  if (n == 0) return;
  ActiveDenseKernels().For<T>().gemm(true, false, in_dim(), n, out_dim(), weight_.data(), out_dim(), dy.data(),
                                      static_cast<int>(dy.outerStride()), T(0), dx.data(),
                                      static_cast<int>(dx.outerStride()));
}

template <typename T>
void Dense<T>::ZeroGrad() {
  weight_grad_.setZero();
  bias_grad_.setZero();
}

template <typename T>
void Dense<T>::InitOrthogonal(double gain, std::mt19937_64& rng) {
  const Eigen::Index rows = std::max(weight_.rows(), weight_.cols());
  const Eigen::Index cols = std::min(weight_.rows(), weight_.cols());
  Eigen::MatrixXd a(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) a(i, j) = StandardNormal(rng);
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(rows, cols);
  const Eigen::MatrixXd& r = qr.matrixQR();  // R is its upper triangle
  for (Eigen::Index j = 0; j < cols; ++j) {
    if (r(j, j) < 0.0) q.col(j) = -q.col(j);
  }
  if (weight_.rows() >= weight_.cols()) {
    weight_ = (gain * q).cast<T>();
  } else {
    weight_ = (gain * q.transpose()).cast<T>();
  }
  bias_.setZero();
}

template <typename T>
void Dense<T>::InitXavierUniform(double gain, std::mt19937_64& rng) {
  const double bound = gain * std::sqrt(6.0 / static_cast<double>(in_dim() + out_dim()));
  for (Eigen::Index j = 0; j < weight_.cols(); ++j) {
    for (Eigen::Index i = 0; i < weight_.rows(); ++i) weight_(i, j) = static_cast<T>(bound * (2.0 * UniformUnit(rng) - 1.0));
  }
  bias_.setZero();
}

template class Dense<float>;
template class Dense<double>;

}  // namespace safedock::nn
