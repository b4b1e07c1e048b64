#pragma once

/// @file
/// Grid check of the satellite plant's high-gain property: the symmetric part
/// of its input matrix must be positive definite on the seed paper's operating
/// region. See docs/model.md, "High-gain check", for what each number means.

#include <cstdint>

#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {

/// Smallest eigenvalue of one symmetric matrix field over a grid, and where it occurs.
struct HighGainMinimum {
  /// min over the grid of lambda_min(sym(.)) [units of the matrix]; +inf before any point.
  double min_eigenvalue;
  /// A grid point q (x = y = z = 0) attaining min_eigenvalue.
  Vector9d argmin;
};

/// Smallest eigenvalues of three symmetric parts, sym(X) = (X + X^T) / 2, over
/// the grid phi, theta, psi in [-pi/8, pi/8] and theta1, psi1, theta2 in
/// [-pi, pi] (x, y, z = 0; the mass matrix and g do not depend on them).
struct HighGainCheckResult {
  /// Grid points per axis (endpoints included).
  int points_per_axis;
  /// Number of grid points evaluated, points_per_axis^6.
  std::int64_t points;
  /// sym(M11^-1 g^T): the input matrix of the first six rows (body force and
  /// torque to body accelerations) [1/kg, 1/(kg m), 1/(kg m^2) blocks].
  HighGainMinimum first_six_rows;
  /// sym(g^T M11): the seed paper's check [kg, kg m, kg m^2 blocks]. It is
  /// congruent to the previous one (sym(M11^-1 g^T) = M11^-1 sym(g^T M11) M11^-1),
  /// so it is positive definite exactly when that one is; the values differ.
  HighGainMinimum seed_check;
  /// sym(B) of the full 9x9 input matrix B = [[M11^-1 g^T, -M11^-1 M12], [0, I3]]
  /// (mixed units). Positive definite iff sym(M11^-1 g^T) - K K^T / 4 is, with
  /// K = M11^-1 M12: stronger than the first-six-rows check.
  HighGainMinimum full_input_matrix;

  /// True if all three minima are positive.
  bool AllPositiveDefinite() const {
    return first_six_rows.min_eigenvalue > 0.0 && seed_check.min_eigenvalue > 0.0 &&
           full_input_matrix.min_eigenvalue > 0.0;
  }
};

/// The three smallest eigenvalues at one configuration q (fields as in
/// HighGainCheckResult), computed directly from InputGain, BodyMassBlocks and
/// InputMatrix.
struct HighGainEigenvalues {
  /// lambda_min(sym(M11^-1 g^T)).
  double first_six_rows;
  /// lambda_min(sym(g^T M11)).
  double seed_check;
  /// lambda_min(sym(B)).
  double full_input_matrix;
};

/// Evaluates the three smallest eigenvalues at q (straightforward, for spot checks).
HighGainEigenvalues HighGainEigenvaluesAt(const SatelliteDynamics& dynamics, const Vector9d& q);

/// The largest grid CheckHighGain takes: 100^6 = 10^12 points already runs for days.
inline constexpr int kMaxHighGainPointsPerAxis = 100;

/// Runs the grid check with `points_per_axis` (2 ... kMaxHighGainPointsPerAxis, else std::invalid_argument)
/// points per axis. Exact over the grid (every point is either evaluated or
/// certified by a Cholesky test not to lower the running minimum); about 1 s for
/// points_per_axis = 11 (1.77 million points) in a Release build.
HighGainCheckResult CheckHighGain(const SatelliteDynamics& dynamics, int points_per_axis);

}  // namespace safedock
