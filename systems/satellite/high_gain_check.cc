// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen 3.4's
// selfadjoint and triangular matrix-vector kernels (Eigen/Core) when they are
// instantiated by SelfAdjointEigenSolver on fixed-size matrices. The warnings
// point at Eigen's header lines, so the suppression has to cover the includes.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "safedock/systems/satellite/high_gain_check.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Eigenvalues>


namespace safedock {
namespace {

using Eigen::Matrix3d;
using Matrix63d = Eigen::Matrix<double, 6, 3>;

template <int N>
using SquareMatrix = Eigen::Matrix<double, N, N>;

template <int N>
SquareMatrix<N> SymmetricPart(const SquareMatrix<N>& x) {
  return 0.5 * (x + x.transpose());
}

template <int N>
double MinEigenvalue(const SquareMatrix<N>& s) {
  const Eigen::SelfAdjointEigenSolver<SquareMatrix<N>> solver(s, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(0);  // ascending order
}

// Running minimum of lambda_min over grid points. A point is evaluated exactly
// (symmetric eigensolver) unless a Cholesky factorization certifies that
// S - (best + delta) I is positive definite, i.e. lambda_min(S) > best: such a
// point cannot lower the minimum. Floating-point Cholesky is backward stable
// (success means S - (best + delta) I + dS is positive definite with
// |dS| <~ N eps |S|), and delta = 1e-12 N max|S_ij| exceeds that perturbation,
// so the pruning never discards a new minimum.
template <int N>
class RunningMinimum {
 public:
  void Offer(const SquareMatrix<N>& s, const Vector9d& q) {
    if (std::isfinite(best_.min_eigenvalue)) {
      const double delta = 1e-12 * N * s.cwiseAbs().maxCoeff();
      const Eigen::LLT<SquareMatrix<N>> llt(
          s - (best_.min_eigenvalue + delta) * SquareMatrix<N>::Identity());
      if (llt.info() == Eigen::Success) return;
    }
    const double lambda = MinEigenvalue<N>(s);
    if (lambda < best_.min_eigenvalue) {
      best_.min_eigenvalue = lambda;
      best_.argmin = q;
    }
  }
  const HighGainMinimum& best() const { return best_; }

 private:
  HighGainMinimum best_{std::numeric_limits<double>::infinity(), Vector9d::Zero()};
};

std::vector<double> Linspace(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    // Exact endpoints.
    v[static_cast<std::size_t>(i)] = (i == n - 1) ? hi : lo + (hi - lo) * i / (n - 1);
  }
  return v;
}

}  // namespace

HighGainEigenvalues HighGainEigenvaluesAt(const SatelliteDynamics& dynamics, const Vector9d& q) {
  Matrix6d m11;
  dynamics.BodyMassBlocks(q, &m11, nullptr);
  const Matrix6d gt = dynamics.InputGain(q);
  const Matrix6d a = m11.llt().solve(gt);  // M11^-1 g^T
  HighGainEigenvalues r;
  r.first_six_rows = MinEigenvalue<6>(SymmetricPart<6>(a));
  r.seed_check = MinEigenvalue<6>(SymmetricPart<6>(Matrix6d(gt * m11)));
  r.full_input_matrix = MinEigenvalue<9>(SymmetricPart<9>(dynamics.InputMatrix(q)));
  return r;
}

namespace {

// The orientation factors of one body orientation: g^T = blockdiag(R, E^T) and
// g^-1 = blockdiag(R, E^-1).
struct Orientation {
  Matrix3d R, Et, Einv;
  double phi, theta, psi;
};

// Every orientation of the grid (phi, theta, psi each over `body_angles`), psi fastest.
std::vector<Orientation> Orientations(const SatelliteDynamics& dynamics, const std::vector<double>& body_angles) {
  std::vector<Orientation> orientations;
  orientations.reserve(body_angles.size() * body_angles.size() * body_angles.size());
  for (double phi : body_angles) {
    for (double theta : body_angles) {
      for (double psi : body_angles) {
        Vector9d q = Vector9d::Zero();
        q(3) = phi;
        q(4) = theta;
        q(5) = psi;
        const Matrix6d gt = dynamics.InputGain(q);
        Orientation o;
        o.R = gt.topLeftCorner<3, 3>();
        o.Et = gt.bottomRightCorner<3, 3>();
        o.Einv = o.Et.transpose().inverse();
        o.phi = phi;
        o.theta = theta;
        o.psi = psi;
        orientations.push_back(o);
      }
    }
  }
  return orientations;
}

// The arm factors of one arm configuration: M_nu, M_nu^-1 and M_nu^-1 M_nu2.
struct ArmFactors {
  Matrix6d mnu, mnu_inv;
  Matrix63d kp;
};

ArmFactors ArmFactorsAt(const SatelliteDynamics& dynamics, const Eigen::Vector3d& arm) {
  ArmFactors f;
  Matrix63d mnu2;
  dynamics.BodyFrameMass(arm, &f.mnu, &mnu2);
  const Eigen::LLT<Matrix6d> llt(f.mnu);
  f.mnu_inv = llt.solve(Matrix6d::Identity());
  f.kp = llt.solve(mnu2);  // M_nu^-1 M_nu2
  return f;
}

// The three running minima over the grid.
struct Minima {
  RunningMinimum<6> first_six_rows;
  RunningMinimum<6> seed_check;
  RunningMinimum<9> full_input_matrix;
  SquareMatrix<9> sb;  // sym(B), its constant lower-right identity set once

  Minima() {
    sb.setZero();
    sb.bottomRightCorner<3, 3>().setIdentity();
  }

  // Offers the grid point of orientation `o` and arm configuration `arm` (factors `f`).
  void Offer(const Orientation& o, const ArmFactors& f, const Eigen::Vector3d& arm) {
    Vector9d q = Vector9d::Zero();
    q << 0.0, 0.0, 0.0, o.phi, o.theta, o.psi, arm[0], arm[1], arm[2];
    // A = M11^-1 g^T = g^-1 M_nu^-1.
    Matrix6d a;
    a.topRows<3>().noalias() = o.R * f.mnu_inv.topRows<3>();
    a.bottomRows<3>().noalias() = o.Einv * f.mnu_inv.bottomRows<3>();
    const Matrix6d s1 = SymmetricPart<6>(a);
    first_six_rows.Offer(s1, q);

    // M11 = g^T M_nu g, then g^T M11.
    Matrix6d gt_mnu;  // g^T M_nu
    gt_mnu.topRows<3>().noalias() = o.R * f.mnu.topRows<3>();
    gt_mnu.bottomRows<3>().noalias() = o.Et * f.mnu.bottomRows<3>();
    Matrix6d m11;  // (g^T M_nu) g, g = blockdiag(R^T, E)
    m11.leftCols<3>().noalias() = gt_mnu.leftCols<3>() * o.R.transpose();
    m11.rightCols<3>().noalias() = gt_mnu.rightCols<3>() * o.Et.transpose();
    Matrix6d p;  // g^T M11
    p.topRows<3>().noalias() = o.R * m11.topRows<3>();
    p.bottomRows<3>().noalias() = o.Et * m11.bottomRows<3>();
    seed_check.Offer(SymmetricPart<6>(p), q);

    // sym(B) = [[sym(A), -K/2], [-K^T/2, I]], K = g^-1 M_nu^-1 M_nu2.
    Matrix63d k;
    k.topRows<3>().noalias() = o.R * f.kp.topRows<3>();
    k.bottomRows<3>().noalias() = o.Einv * f.kp.bottomRows<3>();
    sb.topLeftCorner<6, 6>() = s1;
    sb.topRightCorner<6, 3>() = -0.5 * k;
    sb.bottomLeftCorner<3, 6>() = -0.5 * k.transpose();
    full_input_matrix.Offer(sb, q);
  }
};

}  // namespace

// Structure used for speed (all exact identities, see docs/model.md):
// * M, g, B do not depend on x, y, z: those are set to 0.
// * With g = blockdiag(R_B^T, E) (so g^T = InputGain) and the body-frame
//   inertia M_nu(q2), M_nu2(q2): M11 = g^T M_nu g, M12 = g^T M_nu2, hence
//   M11^-1 g^T = g^-1 M_nu^-1 and M11^-1 M12 = g^-1 M_nu^-1 M_nu2. The q2-only
//   factors are computed once per arm configuration (n^3 of them) and the
//   orientation-only factors once per orientation (n^3), leaving a few 6x6
//   products per grid point.
// * psi is NOT eliminated: the spectra do depend on it. E.g. the translational
//   block of M11^-1 g^T is R_B (M_nu^-1)_vv, roughly R_B / m, whose symmetric
//   part has eigenvalues ~ (1, cos a, cos a) / m with a the rotation angle of
//   R_B = Rz(psi) Ry(theta) Rx(phi), which changes with psi. (The unit test
//   shows a configuration where changing psi alone changes all three minima.)
HighGainCheckResult CheckHighGain(const SatelliteDynamics& dynamics, int points_per_axis) {
  if (points_per_axis < 2 || points_per_axis > kMaxHighGainPointsPerAxis) {
    throw std::invalid_argument("CheckHighGain: points_per_axis = " + std::to_string(points_per_axis) +
                                " is out of range, expected 2 <= points_per_axis <= " +
                                std::to_string(kMaxHighGainPointsPerAxis) + " (the grid has points_per_axis^6 points)");
  }
  const int n = points_per_axis;
  const double pi = std::numbers::pi;
  const std::vector<double> arm_angles = Linspace(-pi, pi, n);
  const std::vector<Orientation> orientations = Orientations(dynamics, Linspace(-pi / 8.0, pi / 8.0, n));
  Minima minima;
  for (double theta1 : arm_angles) {
    for (double psi1 : arm_angles) {
      for (double theta2 : arm_angles) {
        const Eigen::Vector3d arm(theta1, psi1, theta2);
        const ArmFactors factors = ArmFactorsAt(dynamics, arm);
        for (const Orientation& o : orientations) minima.Offer(o, factors, arm);
      }
    }
  }
  HighGainCheckResult result;
  result.points_per_axis = n;
  result.points = static_cast<std::int64_t>(n) * n * n * n * n * n;
  result.first_six_rows = minima.first_six_rows.best();
  result.seed_check = minima.seed_check.best();
  result.full_input_matrix = minima.full_input_matrix.best();
  return result;
}

}  // namespace safedock

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
