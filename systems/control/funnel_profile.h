#pragma once
/// @file
/// FunnelProfile: a C2 funnel phi(t) blended between knots (smootherstep), with
/// analytic derivatives and the bounds the funnel controller's class needs.

#include <vector>

namespace safedock {

/// A funnel phi(t) through knots (t_i, phi_i), i = 0..n (t_i strictly increasing [s],
/// phi_i > 0 [1/(m, rad)]), blended on each [t_i, t_{i+1}] by the quintic
/// smootherstep S(s) = 10 s^3 - 15 s^4 + 6 s^5, s = (t - t_i) / (t_{i+1} - t_i):
///
///     phi(t) = phi_i + (phi_{i+1} - phi_i) S(s),
///
/// held at phi_0 before t_0 and at phi_n after t_n. S' and S'' vanish at s = 0 and 1,
/// so phi is C2 everywhere (also at the knots and where the holds begin), and
/// monotone between consecutive knots, so phi and the radius 1/phi take their
/// extremes over any interval at its ends or at the knots inside it. Bounds
/// (docs/control.md): min_i phi_i <= phi <= max_i phi_i, |phi'| <= 15/8 |dphi_i| / h_i,
/// |phi''| <= 10/sqrt(3) |dphi_i| / h_i^2 on piece i. Immutable; evaluation allocates
/// nothing and is thread-safe.
class FunnelProfile {
 public:
  /// Throws std::invalid_argument naming the index and value for fewer than one knot,
  /// sizes that differ, non-finite values, times that do not increase strictly or
  /// phi_i <= 0.
  FunnelProfile(std::vector<double> times, std::vector<double> phis);

  /// phi(t) [1/(m, rad)].
  double phi(double t) const;
  /// d phi / dt [1/((m, rad) s)], analytic.
  double phi_dot(double t) const;
  /// d^2 phi / dt^2 [1/((m, rad) s^2)], analytic.
  double phi_ddot(double t) const;

  /// Knot times [s].
  const std::vector<double>& times() const { return times_; }
  /// Knot values phi_i.
  const std::vector<double>& phis() const { return phis_; }
  /// Smallest phi over all t (the widest radius is 1/min_phi).
  double min_phi() const;
  /// Largest phi over all t.
  double max_phi() const;
  /// Upper bound on |phi'(t)| over all t: max_i 15/8 |phi_{i+1} - phi_i| / h_i.
  double max_phi_dot_bound() const;
  /// Upper bound on |phi''(t)| over all t: max_i 10/sqrt(3) |phi_{i+1} - phi_i| / h_i^2.
  double max_phi_ddot_bound() const;
  /// Upper bound on |phi'(t)| / phi(t) over all t [1/s]:
  /// max_i 15/8 |phi_{i+1} - phi_i| / (h_i min(phi_i, phi_{i+1})).
  double max_log_rate_bound() const;
  /// The largest radius 1/phi over [t0, t1] (exact: the ends and the knots inside).
  double MaxRadius(double t0, double t1) const;

 private:
  // The piece holding t and its local coordinate s in [0, 1]; -1 before t_0, n after t_n.
  int Locate(double t, double* s) const;

  std::vector<double> times_;
  std::vector<double> phis_;
};

/// The constant 15/8 = max |S'| of the smootherstep S (at s = 1/2).
inline constexpr double kSmootherstepMaxSlope = 15.0 / 8.0;

/// Knot values phi_i that satisfy the log-rate bound of FunnelProfile::max_log_rate_bound
/// <= `max_log_rate` [1/s] on the knots `times`, obtained from `phis` by raising values
/// only (tightening the funnel, never widening it): a backward then a forward pass
/// enforce phi_big <= phi_small (1 + max_log_rate h_i / (15/8)) on every piece. Throws
/// std::invalid_argument for a non-positive or non-finite rate or the inputs
/// FunnelProfile refuses.
std::vector<double> LimitFunnelLogRate(const std::vector<double>& times, std::vector<double> phis,
                                       double max_log_rate);

}  // namespace safedock
