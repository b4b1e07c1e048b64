#pragma once
/// @file
/// TubeCertificate: does every output inside the funnel around a reference stay clear?

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/planning/collision_world.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/common/trajectories/quintic_spline.h"
#include "safedock/systems/satellite/satellite_dynamics.h"
#include "safedock/systems/satellite/satellite_parameters.h"

namespace safedock {

/// Lipschitz constants [m per unit of |dq|, |dq| the Euclidean norm of the 9-vector
/// (m and rad mixed, as the funnel's |e|)] of the positions of a chaser part's
/// points: for configurations q, q' every point of the part moves by at most
/// L |q - q'| (derivation in docs/planning.md).
struct TubeLipschitz {
  /// Body box points, in N: sqrt(1 + 3 W_b^2), W_b the box's half diagonal.
  double body = 0.0;
  /// Link 1 points, in N: sqrt(1 + 3 (|S| + l1)^2 + 2 l1^2).
  double link1 = 0.0;
  /// Link 2 points, in N: sqrt(1 + 3 (|S| + l1 + l2)^2 + 2 (l1 + l2)^2 + l2^2).
  double link2 = 0.0;
  /// Link 2 points relative to the body, in B (the body-link 2 pair): sqrt(2 (l1 + l2)^2 + l2^2).
  double link2_in_body = 0.0;
  /// Lipschitz constants K of the parts' point Jacobians d p / d q [m per unit of
  /// |dq|^2]: ||J_x(q) - J_x(q')||_2 <= K |q - q'| for every point x of the part
  /// (derivation in docs/planning.md, "local bound"). Body, link 1, link 2 (in N)
  /// and link 2 relative to the body (in B, joints only).
  double body_jacobian = 0.0;
  double link1_jacobian = 0.0;      ///< see body_jacobian
  double link2_jacobian = 0.0;      ///< see body_jacobian
  double link2_in_body_jacobian = 0.0;  ///< see body_jacobian
};

/// Which displacement bound the certificate uses for a tube of radius rho around q0.
enum class TubeBound {
  /// L_p rho with the global constants of TubeLipschitz (valid everywhere).
  kGlobal,
  /// min(L_p, a_p(q0) + K_p rho) rho: a_p the largest spectral norm of the part's
  /// point Jacobian at q0 (over its extreme points), K_p the Jacobian's Lipschitz
  /// constant; the mean value theorem over the ball (docs/planning.md). Never above kGlobal.
  kLocal,
};

/// One checked time of the certificate.
struct CertificateSample {
  /// Time [s].
  double t = 0.0;
  /// Largest funnel radius 1/phi over [t, t + dt] (rad or m).
  double radius = 0.0;
  /// Bound on the reference's own motion |y_ref(tau) - y_ref(t)| over [t, t + dt].
  double motion = 0.0;
  /// Smallest signed distance over all pairs at the reference [m].
  double clearance = 0.0;
  /// Index of the pair with the smallest margin-to-clearance slack.
  int pair = 0;
  /// That pair's distance at the reference [m].
  double distance = 0.0;
  /// That pair's needed clearance [m]: its displacement bound for a tube of radius
  /// (radius + reference motion within the step).
  double needed = 0.0;
  /// The largest radius the sample would certify: max r with needed_p(r + motion) +
  /// 2e-6 m + reserve <= distance_p for every pair (0 if none; `reserve` is Certify's).
  double largest_radius = 0.0;
};

/// The certificate's verdict.
struct CertificateResult {
  /// True iff distance > needed + 2e-6 m (FCL's distance accuracy) for every pair at every sample.
  bool certified = false;
  /// First failing time [s] (if not certified).
  double failure_time = 0.0;
  /// Pair that fails first (if not certified).
  std::string failure_pair;
  /// Its distance at the reference there [m].
  double failure_distance = 0.0;
  /// The clearance it needs there [m].
  double failure_needed = 0.0;
  /// min over samples and pairs of (distance - needed) [m].
  double min_slack = 0.0;
  /// Where the minimum slack occurs [s].
  double min_slack_time = 0.0;
  /// The Lipschitz constants used.
  TubeLipschitz lipschitz;
  /// The displacement bound used.
  TubeBound bound = TubeBound::kGlobal;
  /// Start of the checked interval [s].
  double t_begin = 0.0;
  /// End of the checked interval [s] (the spline's end or the horizon, the later).
  double t_end = 0.0;
  /// Step between checked times [s].
  double dt = 0.0;
  /// Every checked time.
  std::vector<CertificateSample> samples;
  /// One line: "certified: ..." or "NOT certified: first failure at t = ...".
  std::string Summary() const;
};

/// Bounds how far any point of any chaser body can move for every output y with
/// |y - y_ref(t)| < 1/phi(t) (the funnel) by Lipschitz constants of the forward
/// kinematics, and compares that with the clearance along the reference, including
/// the reference's own motion between samples (rigorous with the spline's bound
/// on |y_ref''|). The largest radius over each step is exact for constant,
/// exponential and profile funnels (MaxRadius). Immutable.
class TubeCertificate {
 public:
  /// The constants for the chaser `parameters` (validated; throws std::invalid_argument).
  explicit TubeCertificate(const SatelliteParameters& parameters = SatelliteParameters{});

  /// The Lipschitz constants.
  const TubeLipschitz& lipschitz() const { return lipschitz_; }
  /// Lipschitz constant of pair p of `world` (the moving part's, or link2_in_body).
  double PairLipschitz(const CollisionWorld& world, int p) const;
  /// The clearance each pair of `world` needs for a tube of `radius`: L_p radius [m].
  Eigen::VectorXd PairMargins(const CollisionWorld& world, double radius) const;
  /// The largest funnel radius 1/phi(t) over [t0, t1]: exact for constant, exponential
  /// (monotone) and profile funnels (FunnelProfile::MaxRadius); a Custom funnel is
  /// sampled every `dt` and at t1 (not rigorous between samples).
  static double MaxRadius(const FunnelFunction& funnel, double t0, double t1, double dt);

  /// The largest spectral norm, over the extreme points of pair p's moving part
  /// (box corners; both ends of a link axis), of the point Jacobian d x / d q at q
  /// [m per unit of |dq|] (3 x 9 in N; 3 x 3 in B over the joints for body/link2).
  double PairJacobianNorm(const CollisionWorld& world, int p, const Vector9d& q) const;
  /// Pair p's bound on how far its moving part's points can be from where they are
  /// at q, for any q' with |q' - q| <= rho [m]: L_p rho (kGlobal) or
  /// min(L_p, PairJacobianNorm + K_p rho) rho (kLocal). Increasing in rho.
  double PairDisplacement(const CollisionWorld& world, int p, const Vector9d& q, double rho, TubeBound bound) const;
  /// The inverse: the largest rho >= 0 with PairDisplacement(rho) <= `clearance` [m]
  /// (0 for clearance <= 0).
  double PairLargestTube(const CollisionWorld& world, int p, const Vector9d& q, double clearance,
                         TubeBound bound) const;

  /// Certifies `reference` (9 elements) with `funnel` on [reference.start_time(),
  /// max(reference.end_time(), horizon)] every `dt` [s], with displacement bound
  /// `bound`. After the spline's end the reference holds still and the largest
  /// radius until the horizon is used. `reserve` [m] only enters the samples'
  /// largest_radius (clearance kept back when shaping a funnel), not the verdict.
  CertificateResult Certify(const CollisionWorld& world, const QuinticSpline& reference, const FunnelFunction& funnel,
                            double horizon, double dt = 0.01, TubeBound bound = TubeBound::kGlobal,
                            double reserve = 0.0) const;

 private:
  // One checked time t: the funnel's largest radius over [t, t_next], the reference's
  // motion over it (none if `hold`), every pair's distance and needed clearance.
  CertificateSample CheckSample(const CollisionWorld& world, const QuinticSpline& reference,
                                const FunnelFunction& funnel, double t, double t_next, bool hold,
                                TubeBound bound, double reserve) const;
  // 0 body, 1 link 1, 2 link 2 (in N), 3 link 2 relative to the body: pair p's moving part.
  static int PartIndex(const CollisionWorld& world, int p);
  // The largest point-Jacobian norm of each part (PartIndex order) at q: one forward kinematics.
  std::array<double, 4> PartJacobianNorms(const Vector9d& q) const;
  // PairDisplacement and PairLargestTube with the part's Jacobian norm given.
  double Displacement(const CollisionWorld& world, int p, double jacobian_norm, double rho, TubeBound bound) const;
  double LargestTube(const CollisionWorld& world, int p, double jacobian_norm, double clearance, TubeBound bound) const;
  // K_p of pair p (the moving part's Jacobian Lipschitz constant).
  double PairJacobianLipschitz(const CollisionWorld& world, int p) const;

  SatelliteDynamics dynamics_;
  TubeLipschitz lipschitz_;
};

}  // namespace safedock
