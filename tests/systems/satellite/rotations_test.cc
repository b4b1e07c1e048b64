// Tests of systems/satellite/rotations.h against Eigen's AngleAxis (an
// independent implementation) and against finite differences.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "safedock/systems/satellite/rotations.h"

namespace safedock {
namespace {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

bool Near(const Matrix3d& a, const Matrix3d& b, double tol) { return (a - b).cwiseAbs().maxCoeff() <= tol; }
bool Near(const Vector3d& a, const Vector3d& b, double tol) { return (a - b).cwiseAbs().maxCoeff() <= tol; }

TEST_CASE("Elementary rotations are proper right-handed rotations", "[rotations]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 50; ++trial) {
    const double a = angle(rng);
    CHECK(Near(Rx(a), AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(), 1e-15));
    CHECK(Near(Ry(a), AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(), 1e-15));
    CHECK(Near(Rz(a), AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(), 1e-15));
    for (const Matrix3d& r : {Rx(a), Ry(a), Rz(a)}) {
      CHECK(Near(Matrix3d(r.transpose() * r), Matrix3d::Identity(), 1e-15));
      CHECK(r.determinant() == Approx(1.0).margin(1e-15));
    }
  }
  // Right-handedness: a quarter turn about x takes y to z, about y z to x, about z x to y.
  CHECK(Near(Vector3d(Rx(kPi / 2) * Vector3d::UnitY()), Vector3d::UnitZ(), 1e-15));
  CHECK(Near(Vector3d(Ry(kPi / 2) * Vector3d::UnitZ()), Vector3d::UnitX(), 1e-15));
  CHECK(Near(Vector3d(Rz(kPi / 2) * Vector3d::UnitX()), Vector3d::UnitY(), 1e-15));
}

TEST_CASE("EulerRotation is Rz(psi) Ry(theta) Rx(phi)", "[rotations]") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 50; ++trial) {
    const double phi = angle(rng), theta = angle(rng), psi = angle(rng);
    const Matrix3d expected = (AngleAxisd(psi, Vector3d::UnitZ()) * AngleAxisd(theta, Vector3d::UnitY()) *
                               AngleAxisd(phi, Vector3d::UnitX()))
                                  .toRotationMatrix();
    CHECK(Near(EulerRotation(phi, theta, psi), expected, 1e-15));
    CHECK(Near(EulerRotation(phi, theta, psi), Matrix3d(Rz(psi) * Ry(theta) * Rx(phi)), 1e-15));
  }
}

TEST_CASE("EulerRateMatrix maps Euler rates to the body angular velocity in B", "[rotations]") {
  // omega_B is the axial vector of R^T Rdot; Rdot by central differences in time.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(-1.4, 1.4);
  std::uniform_real_distribution<double> rate(-2.0, 2.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3d eta(angle(rng), angle(rng), 2.0 * angle(rng));
    const Vector3d etadot(rate(rng), rate(rng), rate(rng));
    const Vector3d ep = eta + h * etadot, em = eta - h * etadot;
    const Matrix3d rdot = (EulerRotation(ep.x(), ep.y(), ep.z()) - EulerRotation(em.x(), em.y(), em.z())) / (2 * h);
    const Matrix3d omega_skew = EulerRotation(eta.x(), eta.y(), eta.z()).transpose() * rdot;
    // Truncation O(h^2 |etadot|^3) ~ 1e-11, round-off ~ eps / h ~ 1e-10.
    CHECK(Near(Unskew(omega_skew), Vector3d(EulerRateMatrix(eta.x(), eta.y()) * etadot), 1e-8));
    // R^T Rdot is skew-symmetric.
    CHECK((omega_skew + omega_skew.transpose()).cwiseAbs().maxCoeff() <= 1e-8);
  }
}

TEST_CASE("EulerRateMatrixInverse inverts EulerRateMatrix and det E = cos(theta)", "[rotations]") {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    const double phi = 2.0 * angle(rng), theta = angle(rng);
    const Matrix3d e = EulerRateMatrix(phi, theta);
    const double tol = 1e-14 / std::cos(theta);
    CHECK(Near(Matrix3d(EulerRateMatrixInverse(phi, theta) * e), Matrix3d::Identity(), tol));
    CHECK(e.determinant() == Approx(std::cos(theta)).margin(1e-14));
  }
}

TEST_CASE("Skew is the cross-product matrix and Unskew its inverse", "[rotations]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3d v(x(rng), x(rng), x(rng)), w(x(rng), x(rng), x(rng));
    CHECK(Near(Vector3d(Skew(v) * w), Vector3d(v.cross(w)), 1e-14));
    CHECK(Near(Unskew(Skew(v)), v, 0.0));
    // Unskew keeps only the skew-symmetric part.
    const Matrix3d sym = v * v.transpose();
    CHECK(Near(Unskew(Matrix3d(Skew(w) + sym)), w, 1e-14));
  }
}

}  // namespace
}  // namespace safedock
