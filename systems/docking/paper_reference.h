#pragma once
/// @file
/// PaperReference: the seed paper's reference output for the satellite with a
/// two-link manipulator.

#include "safedock/common/trajectories/trajectory.h"

namespace safedock {

/// The seed paper's reference y_ref(t) in R^9 on t in [0, 60] s.
///
/// Layout: y_ref = (y1_ref, y2_ref) with y1_ref in R^6 (body position, m, and
/// attitude, rad, in the inertial frame) identically zero, and y2_ref = (theta1,
/// psi1, theta2) (manipulator joint angles, rad):
///
///   t <= 20:       (0, p1(t), 0)
///   20 < t <= 40:  (p2(t), pi/2, -p2(t))
///   t > 40:        (pi, p3(t), -pi)
///
/// with p1(t) = -pi/16000 t^3 + pi/800 t^2 + pi/40 t,
///      p2(t) = -pi/4000 (t-20)^3 + 3 pi/400 (t-20)^2,
///      p3(t) =  pi/16000 (t-40)^3 - pi/400 (t-40)^2 + pi/2.
///
/// Value and first derivative are continuous at t = 20 and t = 40; the second
/// derivative jumps there (the reference is W^{2,inf}). Derivatives are analytic.
/// At a junction the left piece applies (t = 20 belongs to the first piece).
///
/// Outside [0, 60] the trajectory holds its end value (the value at 0 before, at
/// 60 after) with zero first and second derivatives. Note that psi1' is pi/40 rad/s
/// at t = 0 and -pi/40 rad/s at t = 60, so the hold makes the first derivative jump
/// at those two instants.
class PaperReference final : public Trajectory {
 public:
  /// The reference; it has no parameters.
  PaperReference() = default;

  /// 9: six body coordinates and three joint angles.
  int size() const override { return kSize; }
  /// 0 s.
  double start_time() const override { return 0.0; }
  /// 60 s.
  double end_time() const override { return 60.0; }
  /// y_ref(t) (m, rad), its first (m/s, rad/s) and second (m/s^2, rad/s^2) derivatives.
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first_derivative,
                Eigen::Ref<Eigen::VectorXd> second_derivative) const override;

  /// Number of elements of the reference.
  static constexpr int kSize = 9;
};

}  // namespace safedock
