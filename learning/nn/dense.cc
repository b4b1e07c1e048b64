#include "safedock/learning/nn/dense.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

#include "safedock/learning/nn/check_shape.h"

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

Dense::Dense(int in_dim, int out_dim) {
  if (in_dim <= 0 || out_dim <= 0) {
    throw std::invalid_argument("Dense: sizes must be positive, got in_dim " + std::to_string(in_dim) +
                                ", out_dim " + std::to_string(out_dim));
  }
  weight_ = Eigen::MatrixXd::Zero(out_dim, in_dim);
  bias_ = Eigen::VectorXd::Zero(out_dim);
  weight_grad_ = Eigen::MatrixXd::Zero(out_dim, in_dim);
  bias_grad_ = Eigen::VectorXd::Zero(out_dim);
}

void Dense::Forward(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const {
  CheckShape("Forward input", x.rows(), x.cols(), in_dim(), x.cols());
  CheckShape("Forward output", y.rows(), y.cols(), out_dim(), x.cols());
  y.noalias() = weight_ * x;
  y.colwise() += bias_;
}

void Dense::AccumulateGradients(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                const Eigen::Ref<const Eigen::MatrixXd>& dy) {
  CheckShape("Backward input", x.rows(), x.cols(), in_dim(), x.cols());
  CheckShape("Backward dY", dy.rows(), dy.cols(), out_dim(), x.cols());
  weight_grad_.noalias() += dy * x.transpose();
  bias_grad_ += dy.rowwise().sum();
}

void Dense::Backward(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::Ref<const Eigen::MatrixXd>& dy,
                     Eigen::Ref<Eigen::MatrixXd> dx) {
  AccumulateGradients(x, dy);
  CheckShape("Backward dX", dx.rows(), dx.cols(), in_dim(), x.cols());
  dx.noalias() = weight_.transpose() * dy;
}

void Dense::ZeroGrad() {
  weight_grad_.setZero();
  bias_grad_.setZero();
}

void Dense::InitOrthogonal(double gain, std::mt19937_64& rng) {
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
    weight_ = gain * q;
  } else {
    weight_ = gain * q.transpose();
  }
  bias_.setZero();
}

void Dense::InitXavierUniform(double gain, std::mt19937_64& rng) {
  const double bound = gain * std::sqrt(6.0 / static_cast<double>(in_dim() + out_dim()));
  for (Eigen::Index j = 0; j < weight_.cols(); ++j) {
    for (Eigen::Index i = 0; i < weight_.rows(); ++i) weight_(i, j) = bound * (2.0 * UniformUnit(rng) - 1.0);
  }
  bias_.setZero();
}

}  // namespace safedock::nn
