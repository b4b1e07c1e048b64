#pragma once
/// @file
/// PlanReference: scene -> collision-free path -> smooth spline -> tube certificate.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "safedock/planning/arm_path_planner.h"
#include "safedock/planning/collision_world.h"
#include "safedock/planning/funnel_shaping.h"
#include "safedock/planning/spline_smoother.h"
#include "safedock/planning/tube_certificate.h"
#include "safedock/systems/control/funnel_function.h"

namespace safedock {

/// What PlanReference does.
struct ReferencePlanOptions {
  /// Goal joint angles [rad]; empty: from the scene's grasp (ArmPathPlanner::GoalFromGrasp).
  std::optional<Eigen::Vector3d> goal;
  /// Planner settings; its margins are overwritten with the certificate's (below).
  PlannerOptions planner;
  /// Smoother settings (duration, bounds); its margins are overwritten likewise.
  SmootherOptions smoother;
  /// The funnel the reference will be tracked in (the docking scenario's phi).
  FunnelFunction funnel = FunnelFunction::Constant(30.0);
  /// Horizon of the episodes the reference is for [s]; 0: the smoother's duration.
  double horizon = 0.0;
  /// Clearance demanded beyond the tube's margin, for every pair [m].
  double extra_margin = 0.02;
  /// Step of the certificate's check [s].
  double certificate_dt = 0.01;
  /// The certificate's displacement bound (kLocal: the Jacobian over the tube).
  TubeBound bound = TubeBound::kLocal;
  /// If set: after smoothing, shape a time-varying funnel from the clearance along
  /// the spline (ShapeFunnel) and certify that one instead of `funnel`. The path and
  /// the spline keep the margins of `funnel` (its largest radius: the tightest tube).
  std::optional<FunnelShapingOptions> shaping;
};

/// Everything PlanReference produced, with each stage's time.
struct ReferencePlan {
  /// Start joint angles (theta1, psi1, theta2) [rad].
  Eigen::Vector3d start;
  /// Goal joint angles [rad].
  Eigen::Vector3d goal;
  /// Margin per pair of the path [m]: TubeCertificate::PairMargins(largest funnel
  /// radius) + extra_margin; for a time-varying funnel the smallest radius (the spline
  /// then keeps PairMargins(radius(t)) + extra_margin at each time t).
  Eigen::VectorXd margins;
  /// The largest funnel radius over [0, horizon].
  double max_radius = 0.0;
  /// The OMPL path.
  PlannedPath path;
  /// The Ipopt spline.
  SmoothingResult smoothing;
  /// The funnel certified: `options.funnel`, or the shaped profile.
  FunnelFunction funnel = FunnelFunction::Constant(30.0);
  /// The certificate of the spline.
  CertificateResult certificate;
  /// Wall time of the goal (IK) and the path planning [s].
  double plan_time = 0.0;
  /// Wall time of the smoothing [s].
  double smooth_time = 0.0;
  /// Wall time of the funnel shaping and the certification [s].
  double certify_time = 0.0;
};

/// Plans a reference for `world`: margins from the tube (the funnel's largest
/// radius over the horizon times each pair's Lipschitz constant, plus
/// extra_margin; for a time-varying funnel, the path keeps the smallest radius's and
/// the spline each time's), the goal (given or by IK), an OMPL path with those margins,
/// an Ipopt spline with those margins, optionally a shaped funnel, and the certificate. Throws PlanningError
/// (start/goal in collision, unreachable grasp, no path, smoothing failed). A
/// reference that is smooth but not certified is returned (certificate.certified
/// is false): the caller decides.
ReferencePlan PlanReference(const CollisionWorld& world, const ReferencePlanOptions& options);

/// The reference file for `plan` (ReferenceFileYaml plus `funnel:` (the certified
/// funnel, in the form of a scenario's funnel.phi), `scene:` (the world's scene, as
/// SceneToYaml writes it), `certificate:` and `plan:`
/// blocks that LoadReferenceFile accepts and ignores).
std::string ReferencePlanYaml(const ReferencePlan& plan, const CollisionWorld& world,
                              const ReferencePlanOptions& options);

/// The scene stored in a reference file's `scene:` block (ReferencePlanYaml writes
/// it), or nothing if the file has none. Throws std::invalid_argument naming the
/// file for an unreadable file or a malformed scene.
std::optional<Scene> LoadReferenceScene(const std::string& path);

/// The funnel as the YAML flow map a scenario's `funnel.phi` reads:
/// {type: constant, value: ...} or {type: profile, times: [...], values: [...]}.
/// Only constant and profile funnels are written; others throw std::invalid_argument.
std::string FunnelPhiYaml(const FunnelFunction& funnel);

/// CSV of the reference every `dt` [s]: t, theta1_ref, psi1_ref, theta2_ref, their
/// first and second derivatives, clearance (smallest distance over pairs) [m],
/// needed (the certificate's needed clearance of the tightest pair) [m], slack [m],
/// radius (the certified funnel's radius 1/phi(t)) and largest_radius (the largest
/// radius the certificate's sample at t would accept, CertificateSample::largest_radius).
std::string ReferencePlanCsv(const ReferencePlan& plan, const CollisionWorld& world, double dt);

}  // namespace safedock
