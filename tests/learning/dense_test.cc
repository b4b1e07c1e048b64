#include "safedock/learning/nn/dense.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

namespace safedock::nn {
namespace {

/// |a - b| / max(|a|, |b|, 1e-4): relative, with a floor for near-zero gradients
/// where central differences only resolve an absolute error.
double RelativeError(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-4});
}

Eigen::MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = 2.0 * UniformUnit(rng) - 1.0;
  return m;
}

TEST_CASE("Dense forward is W x + b per column") {
  Dense<double> d(3, 2);
  d.weight() << 1, 2, 3, 4, 5, 6;
  d.bias() << 0.5, -1;
  Eigen::MatrixXd x(3, 2);
  x << 1, 0, 0, 1, 2, -1;
  Eigen::MatrixXd y(2, 2);
  d.Forward(x, y);
  Eigen::MatrixXd expected(2, 2);
  expected << 1 + 6 + 0.5, 2 - 3 + 0.5, 4 + 12 - 1, 5 - 6 - 1;
  CHECK(y == expected);
  CHECK(d.num_parameters() == 8);
  Eigen::MatrixXd wrong(3, 2);
  CHECK_THROWS_WITH(d.Forward(x, wrong), Catch::Contains("Forward output is 3x2, expected 2x2"));
  CHECK_THROWS_AS(Dense<double>(0, 2), std::invalid_argument);
}

TEST_CASE("Dense backward matches central differences of sum(c .* Y)") {
  std::mt19937_64 rng(7);
  Dense<double> d(4, 3);
  d.InitXavierUniform(1.0, rng);
  d.bias() = RandomMatrix(3, 1, rng);
  const Eigen::MatrixXd x = RandomMatrix(4, 5, rng);
  const Eigen::MatrixXd c = RandomMatrix(3, 5, rng);
  Eigen::MatrixXd y(3, 5), dx(4, 5);
  const auto loss = [&](const Dense<double>& layer, const Eigen::MatrixXd& input) {
    layer.Forward(input, y);
    return (c.array() * y.array()).sum();
  };
  d.Backward(x, c, dx);
  const double h = 1e-5;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < d.weight().size(); ++i) {
    Dense<double> p = d, m = d;
    p.weight()(i) += h;
    m.weight()(i) -= h;
    worst = std::max(worst, RelativeError(d.weight_grad()(i), (loss(p, x) - loss(m, x)) / (2 * h)));
  }
  for (Eigen::Index i = 0; i < d.bias().size(); ++i) {
    Dense<double> p = d, m = d;
    p.bias()(i) += h;
    m.bias()(i) -= h;
    worst = std::max(worst, RelativeError(d.bias_grad()(i), (loss(p, x) - loss(m, x)) / (2 * h)));
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::MatrixXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    worst = std::max(worst, RelativeError(dx(i), (loss(d, xp) - loss(d, xm)) / (2 * h)));
  }
  CHECK(worst < 1e-6);

  SECTION("gradients accumulate until ZeroGrad") {
    const Eigen::MatrixXd dw = d.weight_grad();
    const Eigen::VectorXd db = d.bias_grad();
    d.AccumulateGradients(x, c);
    CHECK(d.weight_grad().isApprox(2 * dw, 1e-14));
    CHECK(d.bias_grad().isApprox(2 * db, 1e-14));
    d.ZeroGrad();
    CHECK(d.weight_grad().isZero(0.0));
    CHECK(d.bias_grad().isZero(0.0));
  }
}

TEST_CASE("Dense forward and backward write into blocks of larger matrices") {
  std::mt19937_64 rng(3);
  Dense<double> d(2, 3);
  d.InitOrthogonal(1.0, rng);
  const Eigen::MatrixXd x = RandomMatrix(2, 4, rng);
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(5, 6);
  d.Forward(x, big.block(1, 1, 3, 4));
  Eigen::MatrixXd y(3, 4);
  d.Forward(x, y);
  CHECK(big.block(1, 1, 3, 4) == y);
  CHECK(big.col(0).isZero(0.0));
}

TEST_CASE("Orthogonal init gives orthonormal columns (tall) or rows (wide) times the gain") {
  const double gain = std::sqrt(2.0);
  for (const auto& [in, out] : {std::pair{3, 7}, std::pair{5, 5}, std::pair{8, 2}}) {
    std::mt19937_64 rng(11);
    Dense<double> d(in, out);
    d.InitOrthogonal(gain, rng);
    const Eigen::MatrixXd& w = d.weight();
    const Eigen::MatrixXd gram = out >= in ? Eigen::MatrixXd(w.transpose() * w) : Eigen::MatrixXd(w * w.transpose());
    const Eigen::Index k = std::min(in, out);
    CHECK((gram - gain * gain * Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(d.bias().isZero(0.0));
  }
}

TEST_CASE("Xavier-uniform init respects its bounds and spreads over them") {
  std::mt19937_64 rng(5);
  Dense<double> d(64, 32);
  d.InitXavierUniform(2.0, rng);
  const double bound = 2.0 * std::sqrt(6.0 / 96.0);
  CHECK(d.weight().cwiseAbs().maxCoeff() <= bound);
  CHECK(d.weight().cwiseAbs().maxCoeff() > 0.95 * bound);  // 2048 draws reach the edge
  // The variance of U(-a, a) is a^2 / 3.
  const double var = d.weight().squaredNorm() / static_cast<double>(d.weight().size());
  CHECK(var == Approx(bound * bound / 3).epsilon(0.05));
  CHECK(d.bias().isZero(0.0));
}

TEST_CASE("Initialization is deterministic in the seed") {
  for (int orthogonal = 0; orthogonal < 2; ++orthogonal) {
    const auto init = [orthogonal](std::uint64_t seed) {
      std::mt19937_64 rng(seed);
      Dense<double> d(6, 4);
      if (orthogonal) {
        d.InitOrthogonal(1.0, rng);
      } else {
        d.InitXavierUniform(1.0, rng);
      }
      return d.weight();
    };
    CHECK(init(42) == init(42));
    CHECK(init(42) != init(43));
  }
}

TEST_CASE("StandardNormal has mean 0 and variance 1") {
  std::mt19937_64 rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = StandardNormal(rng);
    sum += z;
    sum2 += z * z;
  }
  CHECK(std::abs(sum / n) < 0.01);  // 4.5 standard errors
  CHECK(std::abs(sum2 / n - 1.0) < 0.015);
}

}  // namespace
}  // namespace safedock::nn
