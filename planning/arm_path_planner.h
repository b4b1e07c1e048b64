#pragma once
/// @file
/// ArmPathPlanner: collision-free joint-space paths for the chaser's arm (OMPL).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/planning/collision_world.h"

namespace safedock {

/// How the arm's path is planned.
struct PlannerOptions {
  /// OMPL planner: "rrtconnect" (default), "rrtstar", "bitstar" or "prmstar".
  /// RRTConnect stops at its first path; the asymptotically optimal ones (RRT*,
  /// BIT*, PRM*) refine the path length until `max_iterations` or the time limit.
  std::string planner = "rrtconnect";
  /// Planning time limit [s] (wall clock); with `max_iterations` a ceiling only.
  double time_limit = 1.0;
  /// Iteration budget of the planner (OMPL termination-condition checks, about one
  /// per sample); 0: run until the time limit. With a budget the result does not
  /// depend on the machine's speed: the same seed gives the same path (rrtconnect,
  /// rrtstar, bitstar; not prmstar, which OMPL runs on two threads with internal
  /// timers), and the simplifier runs until no shortcut helps instead of for
  /// `simplify_time`.
  int max_iterations = 0;
  /// Seed of this plan's random numbers: every sampler, planner and simplifier RNG
  /// of the plan gets a local seed drawn from it (OMPL's process-wide seed is not
  /// touched), so plans with the same seed agree, in one process or several.
  std::uint64_t seed = 1;
  /// Required clearance of each pair (CollisionWorld::pairs() order) [m]: a
  /// configuration is valid iff distance_p >= margins[p] for every pair. Empty:
  /// `clearance_margin` for every pair.
  Eigen::VectorXd margins;
  /// The uniform margin used when `margins` is empty [m].
  double clearance_margin = 0.05;
  /// Largest joint-space step [rad] (Euclidean in (theta1, psi1, theta2)) between
  /// states checked along a motion.
  double check_step = 0.01;
  /// Shorten the path with OMPL's simplifier (shortcutting, smoothing) for up to
  /// `simplify_time` [s].
  bool simplify = true;
  /// Time budget of the simplifier [s].
  double simplify_time = 0.1;
};

/// A collision-free piecewise-linear joint path.
struct PlannedPath {
  /// Waypoints (theta1, psi1, theta2) [rad], from the start to the goal.
  std::vector<Eigen::Vector3d> waypoints;
  /// Joint-space length sum |w_{k+1} - w_k| [rad].
  double length = 0.0;
  /// Smallest slack min_p (distance_p - margin_p) [m] along the path, checked
  /// independently of OMPL every 0.002 rad.
  double min_slack = 0.0;
  /// Planner that found it.
  std::string planner;
  /// Time spent in OMPL's solve and in simplification [s].
  double solve_time = 0.0;
  /// Time spent simplifying [s].
  double simplify_time = 0.0;
  /// Planner iterations used (termination-condition checks).
  int iterations = 0;
  /// True if the time limit, not the iteration budget or the planner, ended the
  /// search (then an anytime planner's result depends on the machine's speed).
  bool stopped_by_time = false;
};

/// Plans in the arm's joint space (theta1, psi1, theta2) within the scene's joint
/// limits, the body held at the scene's body pose, with a clearance margin per pair.
/// OMPL is used in the .cc only. Plan() is const and leaves no global state behind:
/// its random numbers have local seeds and OMPL's log level is restored after it,
/// so plans may run on several threads at once (each with its own planner or not:
/// the world is only read) and give the same paths as one after the other.
class ArmPathPlanner {
 public:
  /// A planner for `world` (kept by reference: it must outlive the planner). Throws
  /// std::invalid_argument for an unknown planner name, a non-positive time limit or
  /// check step, or margins of the wrong size.
  ArmPathPlanner(const CollisionWorld& world, PlannerOptions options = {});

  /// The margins in use, one per pair [m].
  const Eigen::VectorXd& margins() const { return margins_; }
  /// The options.
  const PlannerOptions& options() const { return options_; }

  /// The goal for the scene's grasp: closed-form IK of the tip to
  /// Scene::GoalTipInN(); among the solutions within the joint limits that satisfy
  /// the margins, the one whose link-2 axis points most along the approach
  /// direction (then the closest to the start). Throws PlanningError
  /// kGoalUnreachable (with the distance from the shoulder and the arm's reach, or
  /// the joint limits) or kGoalInCollision (with the pair and distance of each solution).
  Eigen::Vector3d GoalFromGrasp(const Eigen::Vector3d& start) const;

  /// A path from `start` to `goal`. Throws PlanningError kStartInCollision /
  /// kGoalInCollision naming the pair, its distance and margin, kNoPath if OMPL
  /// finds no exact solution in the time limit, and std::invalid_argument for
  /// configurations outside the joint limits.
  PlannedPath Plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) const;

 private:
  const CollisionWorld& world_;
  PlannerOptions options_;
  Eigen::VectorXd margins_;
};

}  // namespace safedock
