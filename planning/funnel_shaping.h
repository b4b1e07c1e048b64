#pragma once
/// @file
/// ShapeFunnel: a time-varying funnel phi(t) shaped from the clearance along a reference.

#include "safedock/planning/collision_world.h"
#include "safedock/planning/tube_certificate.h"
#include "safedock/common/trajectories/quintic_spline.h"
#include "safedock/systems/control/funnel_profile.h"

namespace safedock {

/// How the funnel is shaped (docs/planning.md, "Shaped funnels").
struct FunnelShapingOptions {
  /// Smallest phi (widest funnel, radius 1/min_phi) anywhere [1/(m, rad)]; the seed's 8/pi.
  double min_phi = 8.0 / 3.14159265358979323846;
  /// Largest phi (tightest funnel) anywhere; where even this does not fit the
  /// certificate fails there.
  double max_phi = 30.0;
  /// Spacing of the profile's knots [s] (uniform over [t_begin, t_end]).
  double knot_spacing = 1.0;
  /// Bound on |phi'| / phi [1/s] (LimitFunnelLogRate); keeps |e1| <= x*(kappa) < 1
  /// while |e2| < 1 (docs/control.md).
  double max_log_rate = 0.5;
  /// Clearance kept in reserve beyond the tube's displacement bound [m].
  double extra_margin = 0.02;
  /// The certificate's displacement bound and step [s].
  TubeBound bound = TubeBound::kLocal;
  double dt = 0.01;  ///< the certificate's step [s]
};

/// The widest C2 funnel profile (FunnelProfile) whose tube around `reference` keeps
/// `extra_margin` of clearance by the certificate's bound at every checked time:
/// the certificate's largest radius per sample (CertificateSample::largest_radius,
/// with the reserve), the knot radius r_j = min over the samples whose step meets
/// [t_{j-1}, t_{j+1}] (so the blend, monotone between knots, stays below every
/// sample's bound), phi_j = 1/r_j clamped to [min_phi, max_phi], then
/// LimitFunnelLogRate (raises phi only). On [reference.start_time(),
/// max(reference.end_time(), horizon)]. Throws std::invalid_argument for options out of range.
FunnelProfile ShapeFunnel(const CollisionWorld& world, const QuinticSpline& reference,
                          const TubeCertificate& certificate, double horizon, const FunnelShapingOptions& options);

}  // namespace safedock
