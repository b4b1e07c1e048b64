#include "safedock/planning/arm_path_planner.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "safedock/common/csv.h"
#include "safedock/planning/arm_inverse_kinematics.h"
#include "safedock/planning/planning_error.h"
#include "safedock/systems/satellite/rotations.h"

namespace safedock {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::string Num(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

std::string Q(const Eigen::Vector3d& q) {
  return "(" + Num(q[0]) + ", " + Num(q[1]) + ", " + Num(q[2]) + ")";
}

// Smallest slack along the segment a -> b, checked every `step` rad (both ends included).
double SegmentSlack(const CollisionWorld& world, const Eigen::VectorXd& margins, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  double slack = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    slack = std::min(slack, world.MinSlack(a + (b - a) * (static_cast<double>(i) / n), margins));
  }
  return slack;
}

}  // namespace

ArmPathPlanner::ArmPathPlanner(const CollisionWorld& world, PlannerOptions options)
    : world_(world), options_(std::move(options)) {
  static const char* kPlanners[] = {"rrtconnect", "rrtstar", "bitstar", "prmstar"};
  bool known = false;
  for (const char* p : kPlanners) known = known || options_.planner == p;
  if (!known) {
    throw std::invalid_argument("planner '" + options_.planner + "' is unknown, expected rrtconnect, rrtstar, bitstar or prmstar");
  }
  if (!(options_.time_limit > 0.0) || !std::isfinite(options_.time_limit)) {
    throw std::invalid_argument("planner time_limit = " + Num(options_.time_limit) + " must be > 0");
  }
  if (!(options_.check_step > 0.0)) throw std::invalid_argument("planner check_step = " + Num(options_.check_step) + " must be > 0");
  const auto pairs = static_cast<Eigen::Index>(world_.pairs().size());
  if (options_.margins.size() == 0) {
    margins_ = Eigen::VectorXd::Constant(pairs, options_.clearance_margin);
  } else if (options_.margins.size() != pairs) {
    throw std::invalid_argument("planner margins: " + std::to_string(options_.margins.size()) + " values for " +
                                std::to_string(pairs) + " pairs");
  } else {
    margins_ = options_.margins;
  }
}

Eigen::Vector3d ArmPathPlanner::GoalFromGrasp(const Eigen::Vector3d& start) const {
  const Scene& scene = world_.scene();
  const Eigen::Vector3d tip = scene.GoalTipInN();
  const std::vector<Eigen::Vector3d> solutions = ArmInverseKinematics(world_.dynamics(), scene.body_pose, tip);
  const SatelliteParameters& p = scene.chaser;
  if (solutions.empty()) {
    const Eigen::Matrix3d rb = EulerRotation(scene.body_pose[3], scene.body_pose[4], scene.body_pose[5]);
    const double d = (rb.transpose() * (tip - scene.body_pose.head<3>()) - p.shoulder).norm();
    throw PlanningError(PlanningError::Kind::kGoalUnreachable,
                        "the grasp is unreachable: the pre-grasp tip point " + Q(tip) + " m (grasp point minus " +
                            Num(scene.standoff) + " m along the approach) is " + Num(d) +
                            " m from the shoulder, the arm reaches from " + Num(std::abs(p.link1_length - p.link2_length)) +
                            " to " + Num(p.link1_length + p.link2_length) + " m");
  }
  const Eigen::Vector3d approach = scene.ApproachInN();
  std::string rejected;
  double best_score = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d best;
  int within_limits = 0;
  for (const Eigen::Vector3d& q2 : solutions) {
    if ((q2.array() < scene.joint_lower.array()).any() || (q2.array() > scene.joint_upper.array()).any()) {
      rejected += "\n  " + Q(q2) + ": outside the joint limits";
      continue;
    }
    ++within_limits;
    int pair = 0;
    const double slack = world_.MinSlack(q2, margins_, &pair);
    if (slack < 0.0) {
      rejected += "\n  " + Q(q2) + ": " + world_.pairs()[pair].name + " at distance " + Num(slack + margins_[pair]) +
                  " m < margin " + Num(margins_[pair]) + " m";
      continue;
    }
    const SatelliteKinematics k = world_.dynamics().ForwardKinematics(scene.Configuration(q2));
    const double alignment = k.link2_rotation.col(0).dot(approach);
    const double score = alignment - 1e-3 * (q2 - start).norm();
    if (score > best_score) {
      best_score = score;
      best = q2;
    }
  }
  if (within_limits == 0) {
    throw PlanningError(PlanningError::Kind::kGoalUnreachable,
                        "the grasp is unreachable within the joint limits: every IK solution for the tip at " + Q(tip) +
                            " m is outside them:" + rejected);
  }
  if (!std::isfinite(best_score)) {
    throw PlanningError(PlanningError::Kind::kGoalInCollision,
                        "every IK solution for the pre-grasp tip point " + Q(tip) + " m violates the clearance margin:" +
                            rejected);
  }
  return best;
}

PlannedPath ArmPathPlanner::Plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) const {
  const Scene& scene = world_.scene();
  for (const auto& [q, what] : {std::pair{start, "start"}, std::pair{goal, "goal"}}) {
    if (!q.allFinite() || (q.array() < scene.joint_lower.array()).any() || (q.array() > scene.joint_upper.array()).any()) {
      throw std::invalid_argument(std::string("the ") + what + " " + Q(q) + " is outside the joint limits");
    }
    int pair = 0;
    const double slack = world_.MinSlack(q, margins_, &pair);
    if (slack < 0.0) {
      const double d = slack + margins_[pair];
      throw PlanningError(std::string(what) == "start" ? PlanningError::Kind::kStartInCollision
                                                       : PlanningError::Kind::kGoalInCollision,
                          std::string("the ") + what + " configuration " + Q(q) + " rad is " +
                              (d < 0.0 ? "in collision" : "too close") + ": " + world_.pairs()[pair].name +
                              " at signed distance " + Num(d) + " m, margin " + Num(margins_[pair]) + " m");
    }
  }

  // OMPL reseeds its generator of per-instance seeds; every RNG created from here on
  // (this planner's, its samplers') is then determined by the seed. After the first
  // RNG of the process it logs an error that this "will not lead to deterministic
  // sampling" (true only for RNGs that already exist), hence the silence around it.
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options_.seed % 4294967295ULL + 1));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int j = 0; j < 3; ++j) {
    bounds.setLow(j, scene.joint_lower[j]);
    bounds.setHigh(j, scene.joint_upper[j]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const Eigen::VectorXd margins = margins_;
  const CollisionWorld& world = world_;
  ss.setStateValidityChecker([&world, margins](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return world.MinSlack(Eigen::Vector3d(v->values[0], v->values[1], v->values[2]), margins) >= 0.0;
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(options_.check_step / space->getMaximumExtent());
  ob::ScopedState<ob::RealVectorStateSpace> s0(space), s1(space);
  for (int j = 0; j < 3; ++j) {
    s0[j] = start[j];
    s1[j] = goal[j];
  }
  ss.setStartAndGoalStates(s0, s1);
  const auto si = ss.getSpaceInformation();
  if (options_.planner == "rrtconnect") ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  else if (options_.planner == "rrtstar") ss.setPlanner(std::make_shared<og::RRTstar>(si));
  else if (options_.planner == "bitstar") ss.setPlanner(std::make_shared<og::BITstar>(si, "kBITstar"));
  else ss.setPlanner(std::make_shared<og::PRMstar>(si));
  ss.setup();

  PlannedPath out;
  out.planner = options_.planner;
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = ss.solve(options_.time_limit);
  const auto t1 = std::chrono::steady_clock::now();
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !ss.haveExactSolutionPath()) {
    throw PlanningError(PlanningError::Kind::kNoPath,
                        "no collision-free path from " + Q(start) + " to " + Q(goal) + " rad within " +
                            Num(options_.time_limit) + " s with " + options_.planner + " (OMPL status: " +
                            status.asString() + ")");
  }
  if (options_.simplify) ss.simplifySolution(options_.simplify_time);
  const auto t2 = std::chrono::steady_clock::now();
  out.solve_time = std::chrono::duration<double>(t2 - t0).count();
  out.simplify_time = std::chrono::duration<double>(t2 - t1).count();
  const og::PathGeometric& path = ss.getSolutionPath();
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    out.waypoints.emplace_back(v->values[0], v->values[1], v->values[2]);
  }
  out.min_slack = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < out.waypoints.size(); ++i) {
    out.length += (out.waypoints[i + 1] - out.waypoints[i]).norm();
    out.min_slack = std::min(out.min_slack, SegmentSlack(world_, margins_, out.waypoints[i], out.waypoints[i + 1], 0.002));
  }
  return out;
}

}  // namespace safedock
