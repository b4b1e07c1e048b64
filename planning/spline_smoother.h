#pragma once
/// @file
/// SplineSmoother: a collision-free path becomes a smooth, bounded C2 spline (Ipopt).

#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "safedock/planning/arm_path_planner.h"
#include "safedock/planning/collision_world.h"
#include "safedock/common/trajectories/quintic_spline.h"

namespace safedock {

/// How the path is smoothed.
struct SmootherOptions {
  /// Duration of the reference [s]; the spline runs on [0, duration].
  double duration = 30.0;
  /// Number of quintic pieces (uniform knots); 0: chosen from the path length
  /// (one piece per 0.2 rad, between 6 and 24).
  int segments = 0;
  /// Constraint samples per piece (at s = i / samples_per_segment).
  int samples_per_segment = 5;
  /// Bound on every joint's speed |q2_dot_j| [rad/s].
  double max_velocity = 0.2;
  /// Bound on every joint's acceleration |q2_ddot_j| [rad/s^2]. The default, a third
  /// of the seed's action bound 0.15 rad/s^2, leaves two thirds to the controller.
  double max_acceleration = 0.05;
  /// Required clearance per pair [m] (CollisionWorld::pairs() order); empty:
  /// `clearance_margin` for every pair.
  Eigen::VectorXd margins;
  /// Uniform margin when `margins` is empty [m].
  double clearance_margin = 0.05;
  /// Time-varying margins (a tube whose radius changes along the reference): if set,
  /// pair p needs margins_p + tube_gains_p * tube_radius(t) at time t [m], e.g. the
  /// certificate's L_p times a shaped funnel's radius 1/phi(t). Empty: constant margins.
  std::function<double(double)> tube_radius;
  /// Per pair [m per unit of radius] (CollisionWorld::pairs() order), with tube_radius.
  Eigen::VectorXd tube_gains;
  /// Extra slack demanded at the sample times [m], and the fraction of the velocity
  /// and acceleration bounds enforced there (what lies between samples is checked
  /// densely afterwards; if it fails the samples are doubled and the problem solved
  /// again, at most `refinements` times).
  double sample_cushion = 0.005;
  /// Fraction of the bounds enforced at the samples.
  double bound_fraction = 0.97;
  /// How often the samples may be doubled.
  int refinements = 2;
  /// Scale tau [m] of the smooth minimum over pairs used as the clearance constraint,
  /// -tau log sum_p exp(-(d_p - m_p) / tau): a lower bound of the true minimum.
  double softmin_scale = 0.005;
  /// Clearance gradient: analytic from FCL's nearest points (true) or central finite
  /// differences in joint space with step fd_step (false).
  bool analytic_gradient = true;
  /// Central finite-difference step for the clearance gradient, in joint space [rad].
  double fd_step = 1e-4;
  /// Ipopt's iteration limit.
  int max_iterations = 500;
  /// Ipopt's relative convergence tolerance.
  double tolerance = 1e-6;
  /// Dense-check step [s] after the solve.
  double check_dt = 0.01;
  /// Ipopt's print level (0: silent).
  int print_level = 0;
};

/// The smoothed reference and how it was found.
struct SmoothingResult {
  /// The reference y_ref(t) in R^9: body coordinates held at the scene's body pose,
  /// the joints a C2 piecewise quintic with zero velocity and acceleration at both ends.
  std::shared_ptr<const QuinticSpline> spline;
  /// Integral of |q2_ddot|^2 over [0, duration] [rad^2/s^3].
  double objective = 0.0;
  /// Ipopt iterations (summed over refinements).
  int iterations = 0;
  /// Ipopt's final status, e.g. "Solve_Succeeded".
  std::string status;
  /// How many times the samples were doubled.
  int refinements = 0;
  /// Samples per piece in the final problem.
  int samples_per_segment = 0;
  /// Dense check (every check_dt): smallest slack min_p (distance_p - margin_p) [m].
  double dense_min_slack = 0.0;
  /// Dense check: largest |q2_dot_j| [rad/s].
  double dense_max_velocity = 0.0;
  /// Dense check: largest |q2_ddot_j| [rad/s^2].
  double dense_max_acceleration = 0.0;
  /// Wall time of the smoothing [s].
  double solve_time = 0.0;
};

/// Fits a C2 piecewise quintic (Hermite form: value, velocity and acceleration at
/// uniform knots are the decision variables, so continuity holds by construction)
/// to a planned path and optimises it with Ipopt (TNLP interface; the Hessian is the
/// objective's exact, constant one, without the clearance constraints' curvature): minimise the integral of the squared joint acceleration subject to
/// the start and goal with zero velocity and acceleration, |q2_dot_j| <= max_velocity,
/// |q2_ddot_j| <= max_acceleration and softmin_p (distance_p - margin_p) >= cushion at the
/// sample times (a smooth lower bound of the minimum over pairs). The objective and the bound constraints are linear or quadratic
/// with analytic derivatives; the clearance constraint's gradient in joint space
/// comes from FCL's nearest points (CollisionWorld::DistanceGradients; optionally
/// central finite differences of the FCL distances), chained with the spline's
/// analytic (linear) dependence on the knot data. The initial guess follows the path with a
/// minimum-jerk time law. Ipopt is used in the .cc only.
class SplineSmoother {
 public:
  /// A smoother for `world` (kept by reference). Throws std::invalid_argument for
  /// non-positive durations, bounds, samples or margins of the wrong size.
  SplineSmoother(const CollisionWorld& world, SmootherOptions options = {});

  /// Smooths `path` (at least 2 waypoints). Throws PlanningError kSmoothingFailed
  /// if Ipopt does not converge to a feasible point or the dense check still fails
  /// after the refinements; the message names Ipopt's status and the most violated
  /// constraint (which bound or pair, at what time, by how much).
  SmoothingResult Smooth(const PlannedPath& path) const;

  /// The constant part of the margins, one per pair [m].
  const Eigen::VectorXd& margins() const { return margins_; }
  /// The margins in use at time t [m]: margins() plus tube_gains * tube_radius(t).
  Eigen::VectorXd MarginsAt(double t) const;

 private:
  const CollisionWorld& world_;
  SmootherOptions options_;
  Eigen::VectorXd margins_;
};

}  // namespace safedock
