#include "safedock/common/trajectories/polynomial_piece.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

namespace safedock {
namespace {

// sum_k k!/(k-d)! c_k s^(k-d), the d-th derivative term by term with std::pow.
template <std::size_t N>
double BruteForce(const PolynomialPiece<N>& p, double t, int d) {
  double sum = 0.0;
  for (std::size_t k = static_cast<std::size_t>(d); k <= N; ++k) {
    double factor = 1.0;
    for (int j = 0; j < d; ++j) factor *= static_cast<double>(k - static_cast<std::size_t>(j));
    sum += factor * p.c[k] * std::pow(t - p.t0, static_cast<double>(k) - d);
  }
  return sum;
}

TEST_CASE("PolynomialPiece: value and two derivatives equal the term-by-term sums", "[trajectories]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coefficient(-2.0, 2.0), time(-3.0, 3.0);
  PolynomialPiece<5> p{0.5, {}};
  for (int trial = 0; trial < 50; ++trial) {
    for (auto& c : p.c) c = coefficient(rng);
    const double t = time(rng);
    const double scale = 1e3;  // |c| |s|^k <= 2 * 3.5^5
    CHECK(p.Value(t) == Approx(BruteForce(p, t, 0)).margin(1e-13 * scale));
    CHECK(p.FirstDerivative(t) == Approx(BruteForce(p, t, 1)).margin(1e-13 * scale * 5));
    CHECK(p.SecondDerivative(t) == Approx(BruteForce(p, t, 2)).margin(1e-13 * scale * 20));
  }
}

TEST_CASE("PolynomialPiece: degree 0 and 1 have the expected derivatives", "[trajectories]") {
  constexpr PolynomialPiece<0> constant{1.0, {4.0}};
  static_assert(constant.Value(-7.0) == 4.0 && constant.FirstDerivative(3.0) == 0.0);
  constexpr PolynomialPiece<1> line{2.0, {1.0, -3.0}};
  static_assert(line.Value(3.0) == -2.0 && line.FirstDerivative(9.0) == -3.0 && line.SecondDerivative(9.0) == 0.0);
  CHECK(line.Value(2.0) == 1.0);
}

TEST_CASE("PolynomialPiece: derivatives match central differences", "[trajectories]") {
  const PolynomialPiece<3> p{20.0, {0.1, -0.4, 0.03, -0.002}};
  const double h = 1e-5;
  for (double t : {15.0, 20.0, 27.5, 40.0}) {
    CHECK(p.FirstDerivative(t) == Approx((p.Value(t + h) - p.Value(t - h)) / (2 * h)).epsilon(1e-8));
    CHECK(p.SecondDerivative(t) ==
          Approx((p.FirstDerivative(t + h) - p.FirstDerivative(t - h)) / (2 * h)).epsilon(1e-8));
  }
}

}  // namespace
}  // namespace safedock
