#include "safedock/systems/docking/paper_reference.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

constexpr double kPi = std::numbers::pi;

struct Sample {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(9), d = Eigen::VectorXd::Zero(9), dd = Eigen::VectorXd::Zero(9);
};

Sample At(double t) {
  Sample s;
  PaperReference().Evaluate(t, s.v, s.d, s.dd);
  return s;
}

// Joint angles (theta1, psi1, theta2) are entries 6, 7, 8.
void CheckJoints(const Eigen::VectorXd& x, double theta1, double psi1, double theta2, double margin = 1e-13) {
  CHECK(x[6] == Approx(theta1).margin(margin));
  CHECK(x[7] == Approx(psi1).margin(margin));
  CHECK(x[8] == Approx(theta2).margin(margin));
}

TEST_CASE("PaperReference: size, interval and y1_ref = 0") {
  PaperReference r;
  CHECK(r.size() == 9);
  CHECK(r.start_time() == 0.0);
  CHECK(r.end_time() == 60.0);
  for (double t = -5.0; t <= 65.0; t += 0.37) {
    const Sample s = At(t);
    for (int i = 0; i < 6; ++i) {
      CHECK(s.v[i] == 0.0);
      CHECK(s.d[i] == 0.0);
      CHECK(s.dd[i] == 0.0);
    }
  }
}

TEST_CASE("PaperReference: values and derivatives at hand-computed times") {
  // t = 0: p1(0) = 0, p1'(0) = pi/40, p1''(0) = pi/400.
  Sample s = At(0.0);
  CheckJoints(s.v, 0, 0, 0);
  CheckJoints(s.d, 0, kPi / 40, 0);
  CheckJoints(s.dd, 0, kPi / 400, 0);
  // t = 10: p1 = -pi/16 + pi/8 + pi/4 = 5 pi/16; p1' = -3pi/160 + pi/40 + pi/40 = pi/32;
  // p1'' = -6 pi/1600 + pi/400 = -pi/800.
  s = At(10.0);
  CheckJoints(s.v, 0, 5 * kPi / 16, 0);
  CheckJoints(s.d, 0, kPi / 32, 0);
  CheckJoints(s.dd, 0, -kPi / 800, 0);
  // t = 30 (tau = 10): p2 = -pi/4 + 3pi/4 = pi/2; p2' = -3pi/40 + 6pi/40 = 3pi/40; p2'' = -3pi/200 + 3pi/200 = 0.
  s = At(30.0);
  CheckJoints(s.v, kPi / 2, kPi / 2, -kPi / 2);
  CheckJoints(s.d, 3 * kPi / 40, 0, -3 * kPi / 40);
  CheckJoints(s.dd, 0, 0, 0);
  // t = 50 (tau = 10): p3 = pi/16 - pi/4 + pi/2 = 5pi/16; p3' = 3pi/160 - pi/20 = -pi/32;
  // p3'' = 60 pi/16000 - pi/200 = -pi/800.
  s = At(50.0);
  CheckJoints(s.v, kPi, 5 * kPi / 16, -kPi);
  CheckJoints(s.d, 0, -kPi / 32, 0);
  CheckJoints(s.dd, 0, -kPi / 800, 0);
  // t = 60 (tau = 20): p3 = pi/2 - pi + pi/2 = 0; p3' = 3pi/40 - pi/10 = -pi/40; p3'' = 3pi/400 - pi/200 = pi/400.
  s = At(60.0);
  CheckJoints(s.v, kPi, 0, -kPi);
  CheckJoints(s.d, 0, -kPi / 40, 0);
  CheckJoints(s.dd, 0, kPi / 400, 0);
}

TEST_CASE("PaperReference: continuous value and first derivative at t = 20 and t = 40") {
  const double after20 = std::nextafter(20.0, 100.0);
  const double after40 = std::nextafter(40.0, 100.0);
  const double eps = 1e-13;
  // t = 20: left p1(20) = -pi/2 + pi/2 + pi/2 = pi/2, p1'(20) = -3pi/40 + pi/20 + pi/40 = 0;
  // right p2(20) = 0, p2'(20) = 0, psi1 = pi/2.
  const Sample l20 = At(20.0), r20 = At(after20);
  CheckJoints(l20.v, 0, kPi / 2, 0, eps);
  CheckJoints(r20.v, 0, kPi / 2, 0, eps);
  CheckJoints(l20.d, 0, 0, 0, eps);
  CheckJoints(r20.d, 0, 0, 0, eps);
  // The second derivative jumps: left p1''(20) = -pi/200; right p2''(20) = 3 pi/200.
  CheckJoints(l20.dd, 0, -kPi / 200, 0, eps);
  CheckJoints(r20.dd, 3 * kPi / 200, 0, -3 * kPi / 200, eps);
  // t = 40: left p2(40) = -2pi + 3pi = pi, p2'(40) = -3pi/10 + 3pi/10 = 0; right
  // theta = (pi, -pi), p3(40) = pi/2, p3'(40) = 0.
  const Sample l40 = At(40.0), r40 = At(after40);
  CheckJoints(l40.v, kPi, kPi / 2, -kPi, eps);
  CheckJoints(r40.v, kPi, kPi / 2, -kPi, eps);
  CheckJoints(l40.d, 0, 0, 0, eps);
  CheckJoints(r40.d, 0, 0, 0, eps);
  // Left p2''(40) = -3pi/200; right p3''(40) = -pi/200.
  CheckJoints(l40.dd, -3 * kPi / 200, 0, 3 * kPi / 200, eps);
  CheckJoints(r40.dd, 0, -kPi / 200, 0, eps);
  // Limits from a small distance, not just the neighbouring double.
  for (double tj : {20.0, 40.0}) {
    const double h = 1e-8;
    const Sample a = At(tj - h), b = At(tj + h);
    CHECK((a.v - b.v).lpNorm<Eigen::Infinity>() < 1e-12);
    CHECK((a.d - b.d).lpNorm<Eigen::Infinity>() < 1e-8);
  }
}

TEST_CASE("PaperReference: derivatives match central finite differences away from junctions") {
  // Each piece is a cubic: the central difference of the value has truncation error
  // h^2/6 |f'''| < 1e-9 for h = 1e-3, and the second difference has none.
  const double h = 1e-3;
  int checked = 0;
  for (double t = 0.01; t < 60.0; t += 0.0731) {
    if (std::abs(t - 20.0) < 2 * h || std::abs(t - 40.0) < 2 * h || t + h > 60.0) continue;
    const Sample m = At(t - h), s = At(t), p = At(t + h);
    const Eigen::VectorXd fd1 = (p.v - m.v) / (2 * h);
    const Eigen::VectorXd fd2 = (p.v - 2 * s.v + m.v) / (h * h);
    const Eigen::VectorXd fd_of_d = (p.d - m.d) / (2 * h);
    INFO("t = " << t);
    CHECK((fd1 - s.d).lpNorm<Eigen::Infinity>() < 1e-8);
    CHECK((fd2 - s.dd).lpNorm<Eigen::Infinity>() < 1e-6);
    CHECK((fd_of_d - s.dd).lpNorm<Eigen::Infinity>() < 1e-8);
    ++checked;
  }
  CHECK(checked > 800);
}

TEST_CASE("PaperReference: holds its end values with zero derivatives outside [0, 60]") {
  for (double t : {-1.0, -100.0, -std::numeric_limits<double>::infinity()}) {
    const Sample s = At(t);
    CHECK(s.v.isZero(0.0));
    CHECK(s.d.isZero(0.0));
    CHECK(s.dd.isZero(0.0));
  }
  for (double t : {60.5, 1e6, std::numeric_limits<double>::infinity()}) {
    const Sample s = At(t);
    CheckJoints(s.v, kPi, 0, -kPi);
    CHECK(s.d.isZero(0.0));
    CHECK(s.dd.isZero(0.0));
  }
}

TEST_CASE("PaperReference: rejects wrong sizes and NaN") {
  PaperReference r;
  Eigen::VectorXd v(9), d(9), dd(8);
  CHECK_THROWS_WITH(r.Evaluate(1.0, v, d, dd), Catch::Contains("second_derivative has size 8"));
  dd.resize(9);
  CHECK_THROWS_WITH(r.Evaluate(std::nan(""), v, d, dd), Catch::Contains("NaN"));
}

}  // namespace
}  // namespace safedock
