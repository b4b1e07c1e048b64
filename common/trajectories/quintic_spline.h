#pragma once
/// @file
/// QuinticSpline: a C2 piecewise quintic (Hermite form) trajectory.

#include <vector>

#include <Eigen/Core>

#include "safedock/common/trajectories/trajectory.h"

namespace safedock {

/// A vector function y(t) in R^n that is a quintic polynomial on each interval
/// [t_k, t_{k+1}] between strictly increasing knots t_0 < ... < t_N. Each
/// piece is the quintic Hermite interpolant of the value, first and second
/// derivative given at its two knots, so the spline is C2 by construction: value,
/// first and second derivative are shared by the two pieces at every interior
/// knot. Units are those of the signal (for the planned docking reference:
/// y = q in m and rad, y' in m/s and rad/s, y'' in m/s^2 and rad/s^2; t in s).
///
/// Outside [t_0, t_N] the spline holds its end value with zero derivatives. If
/// the end derivatives are zero (as for planned references) this extension is C2
/// as well. Immutable: Evaluate() is const, thread-safe and allocation-free.
class QuinticSpline final : public Trajectory {
 public:
  /// Builds the spline from `knots` (N + 1 >= 2 strictly increasing finite times, s)
  /// and the values, first and second derivatives at the knots, each an
  /// (N + 1) x n matrix (row k at knot k). Throws std::invalid_argument naming the
  /// argument for inconsistent sizes, non-increasing knots or non-finite entries.
  QuinticSpline(std::vector<double> knots, Eigen::MatrixXd values, Eigen::MatrixXd first_derivatives,
                Eigen::MatrixXd second_derivatives);

  /// n, the number of elements of y(t).
  int size() const override { return static_cast<int>(values_.cols()); }
  /// t_0 [s].
  double start_time() const override { return knots_.front(); }
  /// t_N [s].
  double end_time() const override { return knots_.back(); }
  /// y(t), y'(t), y''(t); the end values with zero derivatives outside [t_0, t_N].
  /// Throws std::invalid_argument for a size mismatch or a NaN time.
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first_derivative,
                Eigen::Ref<Eigen::VectorXd> second_derivative) const override;

  /// The knots t_0..t_N [s].
  const std::vector<double>& knots() const { return knots_; }
  /// Values at the knots, (N + 1) x n.
  const Eigen::MatrixXd& values() const { return values_; }
  /// First derivatives at the knots, (N + 1) x n.
  const Eigen::MatrixXd& first_derivatives() const { return first_derivatives_; }
  /// Second derivatives at the knots, (N + 1) x n.
  const Eigen::MatrixXd& second_derivatives() const { return second_derivatives_; }

  /// Index k of the piece [t_k, t_{k+1}] that contains t (clamped to 0..N-1; a knot
  /// belongs to the piece on its right, except t_N).
  int PieceIndex(double t) const;

  /// An upper bound on the Euclidean norm |y''(t)| over piece `k` (for rigorous
  /// continuous-time arguments between samples): sqrt(sum_j max |y_j''|^2), each
  /// element's maximum over the piece found exactly (y_j'' is a cubic: its ends and
  /// critical points).
  double SecondDerivativeNormBound(int k) const;

  /// The six quintic Hermite basis functions on s in [0, 1] and their first and
  /// second derivatives with respect to s, in the order of the coefficients
  /// (p0, h v0, h^2 a0, h^2 a1, h v1, p1) with h the piece's length: a piece is
  /// p(s) = sum_i basis[i](s) c_i at t = t_k + s h. Used by the smoother, whose
  /// decision variables are exactly these Hermite data.
  static void HermiteBasis(double s, double basis[6], double d_basis[6], double dd_basis[6]);

 private:
  std::vector<double> knots_;
  Eigen::MatrixXd values_;
  Eigen::MatrixXd first_derivatives_;
  Eigen::MatrixXd second_derivatives_;
};

}  // namespace safedock
