// QuinticSpline: C2 piecewise quintic in Hermite form, checked against polynomials
// written out independently and against finite differences.
#include "safedock/common/trajectories/quintic_spline.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace safedock {
namespace {

// p(t) = sum c_i t^i, with its derivatives.
struct Poly5 {
  double c[6];
  double v(double t) const { return ((((c[5] * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0]; }
  double d(double t) const { return (((5 * c[5] * t + 4 * c[4]) * t + 3 * c[3]) * t + 2 * c[2]) * t + c[1]; }
  double dd(double t) const { return ((20 * c[5] * t + 12 * c[4]) * t + 6 * c[3]) * t + 2 * c[2]; }
};

TEST_CASE("QuinticSpline: one piece built from a quintic's end data reproduces that quintic (tolerance 1e-11)") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Poly5 p;
    for (double& c : p.c) c = u(rng);
    const double t0 = 2.0 * u(rng), t1 = t0 + 0.5 + std::abs(u(rng)) * 3.0;
    Eigen::MatrixXd v(2, 1), d(2, 1), dd(2, 1);
    v << p.v(t0), p.v(t1);
    d << p.d(t0), p.d(t1);
    dd << p.dd(t0), p.dd(t1);
    const QuinticSpline s({t0, t1}, v, d, dd);
    Eigen::VectorXd y(1), yd(1), ydd(1);
    for (int i = 0; i <= 100; ++i) {
      const double t = i == 100 ? t1 : t0 + (t1 - t0) * i / 100.0;  // exactly t1 at the end (beyond it: hold)
      s.Evaluate(t, y, yd, ydd);
      CHECK(y[0] == Approx(p.v(t)).margin(1e-11));
      CHECK(yd[0] == Approx(p.d(t)).margin(1e-11));
      CHECK(ydd[0] == Approx(p.dd(t)).margin(1e-10));
    }
  }
}

TEST_CASE("QuinticSpline: C2 at every knot, derivatives agree with finite differences, hold outside") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 6;
  std::vector<double> knots{0.0};
  for (int k = 1; k <= n; ++k) knots.push_back(knots.back() + 0.5 + std::abs(u(rng)));
  Eigen::MatrixXd v(n + 1, 3), d(n + 1, 3), dd(n + 1, 3);
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j < 3; ++j) {
      v(k, j) = u(rng);
      d(k, j) = (k == 0 || k == n) ? 0.0 : u(rng);
      dd(k, j) = (k == 0 || k == n) ? 0.0 : u(rng);
    }
  }
  const QuinticSpline s(knots, v, d, dd);
  Eigen::VectorXd y(3), yd(3), ydd(3), yl(3), ydl(3), yddl(3), yr(3), ydr(3), yddr(3);
  for (int k = 0; k <= n; ++k) {
    s.Evaluate(knots[k], y, yd, ydd);
    CHECK((y - v.row(k).transpose()).norm() < 1e-12);
    CHECK((yd - d.row(k).transpose()).norm() < 1e-12);
    CHECK((ydd - dd.row(k).transpose()).norm() < 1e-11);
    if (k == 0 || k == n) continue;
    const double eps = 1e-7;  // one-sided limits: the jump must be O(eps)
    s.Evaluate(knots[k] - eps, yl, ydl, yddl);
    s.Evaluate(knots[k] + eps, yr, ydr, yddr);
    CHECK((yl - yr).norm() < 1e-6);
    CHECK((ydl - ydr).norm() < 1e-5);
    CHECK((yddl - yddr).norm() < 1e-4);
  }
  // Derivatives vs central differences inside the pieces (tolerance 1e-6).
  for (double t = 0.05; t < knots.back(); t += 0.37) {
    const double h = 1e-5;
    s.Evaluate(t + h, yr, ydr, yddr);
    s.Evaluate(t - h, yl, ydl, yddl);
    s.Evaluate(t, y, yd, ydd);
    CHECK(((yr - yl) / (2 * h) - yd).norm() < 1e-6);
    CHECK(((ydr - ydl) / (2 * h) - ydd).norm() < 1e-6);
  }
  // Outside: the end values with zero derivatives.
  s.Evaluate(-1.0, y, yd, ydd);
  CHECK((y - v.row(0).transpose()).norm() == 0.0);
  CHECK(yd.norm() == 0.0);
  s.Evaluate(knots.back() + 5.0, y, yd, ydd);
  CHECK((y - v.row(n).transpose()).norm() == 0.0);
  CHECK(ydd.norm() == 0.0);
  // The bound on |y''| per piece holds at dense samples.
  for (int k = 0; k < n; ++k) {
    const double bound = s.SecondDerivativeNormBound(k);
    for (int i = 0; i <= 200; ++i) {
      s.Evaluate(knots[k] + (knots[k + 1] - knots[k]) * i / 200.0, y, yd, ydd);
      CHECK(ydd.norm() <= bound);
    }
  }
}

TEST_CASE("QuinticSpline: bad construction arguments are refused by name") {
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(2, 2);
  CHECK_THROWS_WITH(QuinticSpline({0.0, 0.0}, v, v, v), Catch::Contains("knots must increase strictly"));
  CHECK_THROWS_WITH(QuinticSpline({0.0}, Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 2),
                                  Eigen::MatrixXd::Zero(1, 2)),
                    Catch::Contains("need at least 2"));
  CHECK_THROWS_WITH(QuinticSpline({0.0, 1.0}, v, Eigen::MatrixXd::Zero(3, 2), v), Catch::Contains("first_derivatives"));
  Eigen::MatrixXd bad = v;
  bad(1, 1) = std::nan("");
  CHECK_THROWS_WITH(QuinticSpline({0.0, 1.0}, v, v, bad), Catch::Contains("second_derivatives has a non-finite"));
  const QuinticSpline s({0.0, 1.0}, v, v, v);
  Eigen::VectorXd y(3), yd(2), ydd(2);
  CHECK_THROWS_AS(s.Evaluate(0.5, y, yd, ydd), std::invalid_argument);
}

}  // namespace
}  // namespace safedock
