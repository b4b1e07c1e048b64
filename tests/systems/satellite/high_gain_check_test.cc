// Tests of systems/satellite/high_gain_check.h. The grid minima are checked
// against a brute-force evaluation that uses only MassMatrix (the explicit
// projection method), InputGain and InputMatrix and a dynamic-size eigensolver,
// not the factorization the check uses internally.

// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen 3.4's
// matrix-vector kernels instantiated by SelfAdjointEigenSolver; they point at
// Eigen's headers, so the suppression has to cover the includes.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "safedock/systems/satellite/high_gain_check.h"

namespace safedock {
namespace {

constexpr double kPi = std::numbers::pi;

double MinSymEig(const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd s = 0.5 * (x + x.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(s, Eigen::EigenvaluesOnly);
  return solver.eigenvalues().minCoeff();
}

struct BruteForce {
  double first_six_rows, seed_check, full_input_matrix;
};

// The three quantities at q from the public model only.
BruteForce Evaluate(const SatelliteDynamics& dyn, const Vector9d& q) {
  const Eigen::MatrixXd M = dyn.MassMatrix(q);
  const Eigen::MatrixXd M11 = M.topLeftCorner(6, 6);
  const Eigen::MatrixXd gt = dyn.InputGain(q);
  const Eigen::MatrixXd B = dyn.InputMatrix(q);
  return BruteForce{MinSymEig(M11.ldlt().solve(gt)), MinSymEig(gt * M11), MinSymEig(B)};
}

std::vector<double> Grid(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / (n - 1));
  return v;
}

bool OnGrid(double x, const std::vector<double>& grid) {
  return std::any_of(grid.begin(), grid.end(), [&](double g) { return std::abs(g - x) <= 1e-15; });
}

TEST_CASE("High-gain check on a 5-point grid: positive minima that brute force reproduces", "[high_gain]") {
  const SatelliteDynamics dyn;
  const int n = 5;
  const HighGainCheckResult r = CheckHighGain(dyn, n);
  CHECK(r.points_per_axis == n);
  CHECK(r.points == 15625);
  // The spec claims positive definiteness on this grid.
  CHECK(r.first_six_rows.min_eigenvalue > 0.0);
  CHECK(r.seed_check.min_eigenvalue > 0.0);
  CHECK(r.full_input_matrix.min_eigenvalue > 0.0);
  CHECK(r.AllPositiveDefinite());

  const std::vector<double> body = Grid(-kPi / 8, kPi / 8, n), arm = Grid(-kPi, kPi, n);
  // Reported argmins are grid points and re-evaluate to the reported minima.
  for (const HighGainMinimum* m : {&r.first_six_rows, &r.seed_check, &r.full_input_matrix}) {
    CHECK(m->argmin.head<3>().isZero(0.0));
    for (int i = 3; i < 6; ++i) CHECK(OnGrid(m->argmin(i), body));
    for (int i = 6; i < 9; ++i) CHECK(OnGrid(m->argmin(i), arm));
  }
  CHECK(Evaluate(dyn, r.first_six_rows.argmin).first_six_rows ==
        Approx(r.first_six_rows.min_eigenvalue).epsilon(1e-9));
  CHECK(Evaluate(dyn, r.seed_check.argmin).seed_check == Approx(r.seed_check.min_eigenvalue).epsilon(1e-9));
  CHECK(Evaluate(dyn, r.full_input_matrix.argmin).full_input_matrix ==
        Approx(r.full_input_matrix.min_eigenvalue).epsilon(1e-9));

  // Brute force over the whole grid: nothing is lower than the reported minima.
  BruteForce lowest{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()};
  for (double phi : body)
    for (double theta : body)
      for (double psi : body)
        for (double t1 : arm)
          for (double p1 : arm)
            for (double t2 : arm) {
              Vector9d q;
              q << 0, 0, 0, phi, theta, psi, t1, p1, t2;
              const BruteForce e = Evaluate(dyn, q);
              lowest.first_six_rows = std::min(lowest.first_six_rows, e.first_six_rows);
              lowest.seed_check = std::min(lowest.seed_check, e.seed_check);
              lowest.full_input_matrix = std::min(lowest.full_input_matrix, e.full_input_matrix);
            }
  CHECK(lowest.first_six_rows == Approx(r.first_six_rows.min_eigenvalue).epsilon(1e-9));
  CHECK(lowest.seed_check == Approx(r.seed_check.min_eigenvalue).epsilon(1e-9));
  CHECK(lowest.full_input_matrix == Approx(r.full_input_matrix.min_eigenvalue).epsilon(1e-9));
}

TEST_CASE("HighGainEigenvaluesAt agrees with the brute-force evaluation", "[high_gain]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> tilt(-1.0, 1.0), any(-kPi, kPi), pos(-5.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    Vector9d q;
    q << pos(rng), pos(rng), pos(rng), tilt(rng), tilt(rng), any(rng), any(rng), any(rng), any(rng);
    const HighGainEigenvalues e = HighGainEigenvaluesAt(dyn, q);
    const BruteForce b = Evaluate(dyn, q);
    CHECK(e.first_six_rows == Approx(b.first_six_rows).epsilon(1e-9));
    CHECK(e.seed_check == Approx(b.seed_check).epsilon(1e-9));
    CHECK(e.full_input_matrix == Approx(b.full_input_matrix).epsilon(1e-9));
    // x, y, z do not matter.
    Vector9d q0 = q;
    q0.head<3>().setZero();
    const HighGainEigenvalues e0 = HighGainEigenvaluesAt(dyn, q0);
    CHECK(e0.first_six_rows == Approx(e.first_six_rows).epsilon(1e-12));
    CHECK(e0.seed_check == Approx(e.seed_check).epsilon(1e-12));
    CHECK(e0.full_input_matrix == Approx(e.full_input_matrix).epsilon(1e-12));
  }
}

TEST_CASE("sym(M11^-1 g^T) and sym(g^T M11) are congruent, hence definite together", "[high_gain]") {
  // sym(M^-1 A) = M^-1 sym(A M) M^-1 for symmetric M: Sylvester's law of inertia.
  const SatelliteDynamics dyn;
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> tilt(-1.2, 1.2), any(-kPi, kPi);
  for (int trial = 0; trial < 50; ++trial) {
    Vector9d q;
    q << 0, 0, 0, tilt(rng), tilt(rng), any(rng), any(rng), any(rng), any(rng);
    const Eigen::MatrixXd M11 = dyn.MassMatrix(q).topLeftCorner(6, 6);
    const Eigen::MatrixXd gt = dyn.InputGain(q);
    const Eigen::MatrixXd Minv = M11.inverse();
    const Eigen::MatrixXd A = Minv * gt, P = gt * M11;
    const Eigen::MatrixXd lhs = 0.5 * (A + A.transpose());
    const Eigen::MatrixXd rhs = Minv * (0.5 * (P + P.transpose())) * Minv;
    CHECK((lhs - rhs).cwiseAbs().maxCoeff() <= 1e-12 * lhs.cwiseAbs().maxCoeff());
    CHECK((MinSymEig(A) > 0) == (MinSymEig(P) > 0));
  }
}

TEST_CASE("The grid minima depend on psi, so psi cannot be dropped from the grid", "[high_gain]") {
  // A counterexample to psi-invariance: the same configuration at psi = 0 and
  // psi = pi/8 gives different smallest eigenvalues for all three quantities.
  const SatelliteDynamics dyn;
  Vector9d q;
  q << 0, 0, 0, kPi / 8, -kPi / 8, 0.0, 1.0, -2.0, 0.5;
  const HighGainEigenvalues a = HighGainEigenvaluesAt(dyn, q);
  q(5) = kPi / 8;
  const HighGainEigenvalues b = HighGainEigenvaluesAt(dyn, q);
  CHECK(std::abs(a.first_six_rows - b.first_six_rows) > 1e-6 * std::abs(a.first_six_rows));
  CHECK(std::abs(a.seed_check - b.seed_check) > 1e-6 * std::abs(a.seed_check));
  CHECK(std::abs(a.full_input_matrix - b.full_input_matrix) > 1e-6 * std::abs(a.full_input_matrix));
}

TEST_CASE("The full input matrix check is the stronger one", "[high_gain]") {
  // sym(B) = [[S, -K/2], [-K^T/2, I]]: its smallest eigenvalue cannot exceed
  // that of its leading 6x6 block S = sym(M11^-1 g^T) (Cauchy interlacing).
  const SatelliteDynamics dyn;
  const HighGainCheckResult r = CheckHighGain(dyn, 3);
  CHECK(r.full_input_matrix.min_eigenvalue <= r.first_six_rows.min_eigenvalue);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> tilt(-1.2, 1.2), any(-kPi, kPi);
  for (int trial = 0; trial < 50; ++trial) {
    Vector9d q;
    q << 0, 0, 0, tilt(rng), tilt(rng), any(rng), any(rng), any(rng), any(rng);
    const HighGainEigenvalues e = HighGainEigenvaluesAt(dyn, q);
    CHECK(e.full_input_matrix <= e.first_six_rows + 1e-15);
  }
}

TEST_CASE("CheckHighGain rejects fewer than two points per axis and more than 100", "[high_gain]") {
  const SatelliteDynamics dyn;
  CHECK_THROWS_AS(CheckHighGain(dyn, 1), std::invalid_argument);
  CHECK_THROWS_AS(CheckHighGain(dyn, 0), std::invalid_argument);
  CHECK_THROWS_WITH(CheckHighGain(dyn, 100000),
                    Catch::Contains("points_per_axis = 100000 is out of range, expected 2 <= points_per_axis <= 100"));
  // Two points per axis: only the corners, 64 of them.
  const HighGainCheckResult r = CheckHighGain(dyn, 2);
  CHECK(r.points == 64);
  CHECK(r.AllPositiveDefinite());
}

}  // namespace
}  // namespace safedock

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
