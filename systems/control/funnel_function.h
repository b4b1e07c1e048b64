#pragma once
/// @file
/// FunnelFunction: the funnel's inverse radius phi(t) > 0 and its derivative.

#include <functional>
#include <memory>

#include "safedock/systems/control/funnel_profile.h"

namespace safedock {

/// A funnel boundary, given by phi(t) > 0 (1/units of the error) with derivative
/// phi_dot(t): the funnel is {(t, e) : phi(t) |e| < 1}, of radius 1/phi(t) (units of
/// the error). A copyable value; its member functions are const, thread-safe (a
/// Custom one if its callables are) and allocate nothing.
class FunnelFunction {
 public:
  /// phi(t) = `phi` for all t: a tube of radius 1/phi. Throws std::invalid_argument
  /// unless 0 < phi < inf. The seed paper uses phi = 8/pi.
  static FunnelFunction Constant(double phi);
  /// A funnel of radius r(t) = (r0 - r_inf) e^{-c t} + r_inf (units of the error,
  /// t in seconds, c in 1/s), i.e. phi = 1/r: radius r0 at t = 0, shrinking to r_inf.
  /// Throws std::invalid_argument, naming the parameter and its value, unless
  /// r0 >= r_inf > 0 and c >= 0 (all finite).
  static FunnelFunction ExponentiallyShrinking(double r0, double r_inf, double c);
  /// phi and phi_dot given by callables of t (seconds). Both must be set; phi must
  /// be positive wherever it is used (FunnelController checks) and phi_dot its
  /// derivative (not checked). They must be thread-safe to call concurrently.
  /// A C2 funnel through knots, blended by the smootherstep (FunnelProfile), with
  /// analytic phi_dot and phi_ddot. The profile is shared (copies are cheap).
  static FunnelFunction Profile(FunnelProfile profile);
  /// As Profile(FunnelProfile), sharing `profile` (throws std::invalid_argument if null).
  static FunnelFunction Profile(std::shared_ptr<const FunnelProfile> profile);
  static FunnelFunction Custom(std::function<double(double)> phi, std::function<double(double)> phi_dot,
                               std::function<double(double)> phi_ddot = {});

  /// phi(t), 1/units of the error.
  double phi(double t) const;
  /// d phi/dt (t), 1/(units of the error * s).
  double phi_dot(double t) const;
  /// d^2 phi/dt^2 (t), 1/(units of the error * s^2) (for relative-degree-two barrier
  /// functions). A Custom funnel without `phi_ddot` throws std::logic_error.
  double phi_ddot(double t) const;
  /// The funnel radius 1/phi(t), units of the error.
  double radius(double t) const { return 1.0 / phi(t); }

  /// The profile of a Profile funnel; nullptr for the other kinds.
  const FunnelProfile* profile() const { return profile_.get(); }

 private:
  enum class Kind { kConstant, kExponential, kCustom, kProfile };
  FunnelFunction() = default;

  Kind kind_ = Kind::kConstant;
  double phi0_ = 1.0;                           // kConstant
  double r0_ = 1.0, r_inf_ = 1.0, c_ = 0.0;     // kExponential
  std::function<double(double)> phi_fn_, phi_dot_fn_, phi_ddot_fn_;  // kCustom
  std::shared_ptr<const FunnelProfile> profile_;                      // kProfile
};

}  // namespace safedock
