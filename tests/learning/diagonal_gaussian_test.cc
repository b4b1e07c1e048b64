#include "safedock/learning/nn/diagonal_gaussian.h"

#include <cmath>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

namespace safedock::nn {
namespace {

/// The density of N(mu, sigma^2) at x, written out.
double NormalPdf(double x, double mu, double sigma) {
  const double z = (x - mu) / sigma;
  return std::exp(-0.5 * z * z) / (sigma * std::sqrt(2.0 * std::numbers::pi));
}

/// Trapezoid rule of f over [a, b] with n intervals.
template <typename F>
double Integrate(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = 0.5 * (f(a) + f(b));
  for (int k = 1; k < n; ++k) sum += f(a + k * h);
  return sum * h;
}

TEST_CASE("DiagonalGaussian log-probability matches known densities") {
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(1, 2);
  Eigen::MatrixXd x(1, 2);
  x << 0.0, 1.0;
  const Eigen::VectorXd lp = DiagonalGaussian::LogProb(mean, Eigen::MatrixXd::Zero(1, 1), x);
  CHECK(std::exp(lp[0]) == Approx(0.3989422804014327).epsilon(1e-15));   // 1 / sqrt(2 pi)
  CHECK(std::exp(lp[1]) == Approx(0.24197072451914337).epsilon(1e-15));  // exp(-1/2) / sqrt(2 pi)

  // Three dimensions, per-column log-std: the product of the univariate densities.
  Eigen::MatrixXd m(3, 2), ls(3, 2), y(3, 2);
  m << 0.5, -1.0, 2.0, 0.0, -0.3, 0.7;
  ls << -0.5, 0.2, 0.1, -1.0, 0.4, 0.0;
  y << 0.9, -2.0, 1.0, 0.3, 0.0, 0.5;
  const Eigen::VectorXd lp3 = DiagonalGaussian::LogProb(m, ls, y);
  for (int j = 0; j < 2; ++j) {
    double p = 1.0;
    for (int i = 0; i < 3; ++i) p *= NormalPdf(y(i, j), m(i, j), std::exp(ls(i, j)));
    CHECK(lp3[j] == Approx(std::log(p)).epsilon(1e-13));
  }
  CHECK_THROWS_AS(DiagonalGaussian::LogProb(m, Eigen::MatrixXd::Zero(2, 1), y), std::invalid_argument);
}

TEST_CASE("DiagonalGaussian density integrates to one") {
  const double mu = 0.4, log_sigma = -0.3;
  const auto p = [&](double t) {
    Eigen::MatrixXd x(1, 1), m(1, 1), ls(1, 1);
    x << t;
    m << mu;
    ls << log_sigma;
    return std::exp(DiagonalGaussian::LogProb(m, ls, x)[0]);
  };
  CHECK(Integrate(p, mu - 12, mu + 12, 20000) == Approx(1.0).epsilon(1e-10));
}

TEST_CASE("DiagonalGaussian log-probability gradients match central differences") {
  Eigen::MatrixXd m(2, 3), ls(2, 3), x(2, 3);
  m << 0.5, -1.0, 2.0, 0.0, -0.3, 0.7;
  ls << -0.5, 0.2, 0.1, -1.0, 0.4, 0.0;
  x << 0.9, -2.0, 1.0, 0.3, 0.0, 0.5;
  Eigen::MatrixXd dm, dls;
  DiagonalGaussian::LogProbGradients(m, ls, x, &dm, &dls);
  const double h = 1e-6;
  for (Eigen::Index k = 0; k < m.size(); ++k) {
    const Eigen::Index j = k / m.rows();
    Eigen::MatrixXd mp = m, mm = m, lp = ls, lm = ls;
    mp(k) += h;
    mm(k) -= h;
    lp(k) += h;
    lm(k) -= h;
    const double fd_m =
        (DiagonalGaussian::LogProb(mp, ls, x)[j] - DiagonalGaussian::LogProb(mm, ls, x)[j]) / (2 * h);
    const double fd_l =
        (DiagonalGaussian::LogProb(m, lp, x)[j] - DiagonalGaussian::LogProb(m, lm, x)[j]) / (2 * h);
    CHECK(dm(k) == Approx(fd_m).epsilon(1e-7));
    CHECK(dls(k) == Approx(fd_l).epsilon(1e-7));
  }
}

TEST_CASE("DiagonalGaussian entropy matches the closed form and numerical integration") {
  Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(1, 1);
  CHECK(DiagonalGaussian::Entropy(zero)[0] == Approx(0.5 * std::log(2 * std::numbers::pi * std::numbers::e)));
  const double mu = -0.2, log_sigma = 0.6;
  const double sigma = std::exp(log_sigma);
  const double numeric = Integrate(
      [&](double t) {
        const double p = NormalPdf(t, mu, sigma);
        return p > 0 ? -p * std::log(p) : 0.0;
      },
      mu - 15 * sigma, mu + 15 * sigma, 40000);
  Eigen::MatrixXd ls(1, 1);
  ls << log_sigma;
  CHECK(DiagonalGaussian::Entropy(ls)[0] == Approx(numeric).epsilon(1e-9));
  // Entropy adds over independent dimensions.
  Eigen::MatrixXd ls2(2, 1);
  ls2 << log_sigma, -1.0;
  Eigen::MatrixXd other(1, 1);
  other << -1.0;
  CHECK(DiagonalGaussian::Entropy(ls2)[0] ==
        Approx(DiagonalGaussian::Entropy(ls)[0] + DiagonalGaussian::Entropy(other)[0]));
}

TEST_CASE("DiagonalGaussian KL matches numerical integration, is zero for equal and positive otherwise") {
  const double mp = 0.3, lp = -0.4, mq = -0.5, lq = 0.2;
  const double numeric = Integrate(
      [&](double t) {
        const double p = NormalPdf(t, mp, std::exp(lp));
        const double q = NormalPdf(t, mq, std::exp(lq));
        return p > 0 ? p * (std::log(p) - std::log(q)) : 0.0;
      },
      -12, 12, 40000);
  Eigen::MatrixXd a(1, 1), b(1, 1), c(1, 1), d(1, 1);
  a << mp;
  b << lp;
  c << mq;
  d << lq;
  CHECK(DiagonalGaussian::Kl(a, b, c, d)[0] == Approx(numeric).epsilon(1e-9));
  CHECK(DiagonalGaussian::Kl(a, b, a, b)[0] == 0.0);
  CHECK(DiagonalGaussian::Kl(c, d, a, b)[0] > 0.0);
  // A shared log-std broadcasts over the columns.
  Eigen::MatrixXd means(1, 2);
  means << mp, mp;
  const Eigen::VectorXd kl = DiagonalGaussian::Kl(means, b, Eigen::MatrixXd::Constant(1, 2, mq), d);
  CHECK(kl[0] == kl[1]);
  CHECK(kl[0] == DiagonalGaussian::Kl(a, b, c, d)[0]);
}

TEST_CASE("DiagonalGaussian samples have the requested mean and spread, deterministically") {
  const int n = 100000;
  Eigen::MatrixXd mean(2, n);
  mean.row(0).setConstant(1.5);
  mean.row(1).setConstant(-2.0);
  Eigen::MatrixXd ls(2, 1);
  ls << std::log(0.5), std::log(2.0);
  std::mt19937_64 rng(123);
  const Eigen::MatrixXd x = DiagonalGaussian::Sample(mean, ls, rng);
  const Eigen::VectorXd avg = x.rowwise().mean();
  const Eigen::VectorXd var = (x.colwise() - avg).array().square().rowwise().mean();
  CHECK(std::abs(avg[0] - 1.5) < 5 * 0.5 / std::sqrt(n));
  CHECK(std::abs(avg[1] + 2.0) < 5 * 2.0 / std::sqrt(n));
  CHECK(var[0] == Approx(0.25).epsilon(0.03));
  CHECK(var[1] == Approx(4.0).epsilon(0.03));
  std::mt19937_64 again(123);
  CHECK(DiagonalGaussian::Sample(mean.leftCols(5), ls, again) == x.leftCols(5));
}

}  // namespace
}  // namespace safedock::nn
