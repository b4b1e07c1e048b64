#include "safedock/planning/arm_path_planner.h"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "safedock/common/format.h"
#include "safedock/common/csv.h"
#include "safedock/planning/arm_inverse_kinematics.h"
#include "safedock/planning/planning_error.h"
#include "safedock/systems/satellite/rotations.h"

namespace safedock {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::string Q(const Eigen::Vector3d& q) {
  return "(" + FormatForMessage(q[0]) + ", " + FormatForMessage(q[1]) + ", " + FormatForMessage(q[2]) + ")";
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

// OMPL's log level, raised for the plans in progress and restored when the last
// one ends (also when an exception leaves it): planning never changes what the rest
// of the process logs. Counted, so that plans on several threads restore the level
// the process had before the first of them.
class OmplLogLevelGuard {
 public:
  // At least `quietest` (OMPL's levels grow from LOG_DEV2 to LOG_NONE).
  explicit OmplLogLevelGuard(ompl::msg::LogLevel quietest) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (depth_++ == 0) {
      saved_ = ompl::msg::getLogLevel();
      if (saved_ < quietest) ompl::msg::setLogLevel(quietest);
    }
  }
  OmplLogLevelGuard(const OmplLogLevelGuard&) = delete;
  OmplLogLevelGuard& operator=(const OmplLogLevelGuard&) = delete;
  ~OmplLogLevelGuard() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--depth_ == 0) ompl::msg::setLogLevel(saved_);
  }

 private:
  static inline std::mutex mutex_;
  static inline int depth_ = 0;                // guards alive
  static inline ompl::msg::LogLevel saved_{};  // the level before the first of them
};

// The local seeds of one plan: the k-th RNG the plan seeds gets the k-th value of a
// SplitMix64 stream started at the user's seed (never 0).
class SeedStream {
 public:
  explicit SeedStream(std::uint64_t seed) : state_(seed) {}
  std::uint_fast32_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<std::uint_fast32_t>(z % 4294967295ULL + 1);
  }

 private:
  std::uint64_t state_;
};

// OMPL's uniform sampler of the joint box with a local seed instead of one drawn
// from OMPL's process-wide seed generator.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// Informed sampling (BIT*'s) from a seeded uniform sampler: rejection sampling of
// the joint box against the path-length heuristic (OMPL's own informed sampler
// draws from an RNG with a process-wide seed).
class SeededInformedSampler : public ob::InformedSampler {
 public:
  SeededInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls, ob::StateSamplerPtr uniform)
      : ob::InformedSampler(pdef, max_calls), uniform_(std::move(uniform)) {}

  bool sampleUniform(ob::State* state, const ob::Cost& max_cost) override {
    for (unsigned int i = 0; i < numIters_; ++i) {
      uniform_->sampleUniform(state);
      if (opt_->isCostBetterThan(heuristicSolnCost(state), max_cost)) return true;
    }
    return false;
  }
  bool sampleUniform(ob::State* state, const ob::Cost& min_cost, const ob::Cost& max_cost) override {
    for (unsigned int i = 0; i < numIters_; ++i) {
      uniform_->sampleUniform(state);
      const ob::Cost cost = heuristicSolnCost(state);
      if (opt_->isCostBetterThan(cost, max_cost) && !opt_->isCostBetterThan(cost, min_cost)) return true;
    }
    return false;
  }
  bool hasInformedMeasure() const override { return false; }
  double getInformedMeasure(const ob::Cost&) const override { return space_->getMeasure(); }

 private:
  ob::StateSamplerPtr uniform_;
};

// The path-length objective, with informed samplers drawn from the plan's seeds.
class SeededPathLength : public ob::PathLengthOptimizationObjective {
 public:
  explicit SeededPathLength(const ob::SpaceInformationPtr& si) : ob::PathLengthOptimizationObjective(si) {}
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return std::make_shared<SeededInformedSampler>(pdef, max_calls, si_->allocStateSampler());
  }
};

// A planner whose own RNG (goal bias, PRM's neighbour choices) has a local seed.
template <class Planner>
class Seeded : public Planner {
 public:
  template <class... Args>
  explicit Seeded(std::uint_fast32_t seed, Args&&... args) : Planner(std::forward<Args>(args)...) {
    this->rng_.setLocalSeed(seed);
  }
};

// OMPL's path simplifier with a local seed (its shortcuts pick random points).
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const og::SimpleSetup& ss, std::uint_fast32_t seed)
      : og::PathSimplifier(ss.getSpaceInformation(), ss.getProblemDefinition()->getGoal(),
                           ss.getProblemDefinition()->getOptimizationObjective()) {
    rng_.setLocalSeed(seed);
  }
};

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si, SeedStream& seeds) {
  if (name == "rrtconnect") return std::make_shared<Seeded<og::RRTConnect>>(seeds.Next(), si);
  if (name == "rrtstar") return std::make_shared<Seeded<og::RRTstar>>(seeds.Next(), si);
  if (name == "prmstar") return std::make_shared<Seeded<og::PRMstar>>(seeds.Next(), si);
  return std::make_shared<og::BITstar>(si, "kBITstar");  // its RNGs are internal to OMPL
}

// Stops after `budget` evaluations (one per planner iteration; 0: no budget), or at
// the time limit; counts them in *used (atomic: PRM* evaluates it on two threads).
ob::PlannerTerminationCondition Termination(int budget, double time_limit, std::shared_ptr<std::atomic<int>> used) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(time_limit);
  return ob::PlannerTerminationCondition([budget, deadline, used] {
    if (budget > 0 && *used >= budget) return true;
    ++*used;
    return std::chrono::steady_clock::now() >= deadline;
  });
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
    throw std::invalid_argument("planner time_limit = " + FormatForMessage(options_.time_limit) + " must be > 0");
  }
  if (options_.max_iterations < 0) {
    throw std::invalid_argument("planner max_iterations = " + std::to_string(options_.max_iterations) +
                                " must be >= 0 (0: run until the time limit)");
  }
  if (!(options_.check_step > 0.0)) throw std::invalid_argument("planner check_step = " + FormatForMessage(options_.check_step) + " must be > 0");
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
                            FormatForMessage(scene.standoff) + " m along the approach) is " + FormatForMessage(d) +
                            " m from the shoulder, the arm reaches from " + FormatForMessage(std::abs(p.link1_length - p.link2_length)) +
                            " to " + FormatForMessage(p.link1_length + p.link2_length) + " m");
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
      rejected += "\n  " + Q(q2) + ": " + world_.pairs()[pair].name + " at distance " + FormatForMessage(slack + margins_[pair]) +
                  " m < margin " + FormatForMessage(margins_[pair]) + " m";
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

namespace {

// Refuses a start or goal outside the joint limits or the clearance margins.
void CheckEndpoint(const CollisionWorld& world, const Eigen::VectorXd& margins, const Eigen::Vector3d& q,
                   const char* what) {
  const Scene& scene = world.scene();
  if (!q.allFinite() || (q.array() < scene.joint_lower.array()).any() || (q.array() > scene.joint_upper.array()).any()) {
    throw std::invalid_argument(std::string("the ") + what + " " + Q(q) + " is outside the joint limits");
  }
  int pair = 0;
  const double slack = world.MinSlack(q, margins, &pair);
  if (slack < 0.0) {
    const double d = slack + margins[pair];
    throw PlanningError(std::string(what) == "start" ? PlanningError::Kind::kStartInCollision
                                                     : PlanningError::Kind::kGoalInCollision,
                        std::string("the ") + what + " configuration " + Q(q) + " rad is " +
                            (d < 0.0 ? "in collision" : "too close") + ": " + world.pairs()[pair].name +
                            " at signed distance " + FormatForMessage(d) + " m, margin " + FormatForMessage(margins[pair]) + " m");
  }
}

// The joint space within the scene's limits, its samplers seeded from `seeds`.
std::shared_ptr<ob::RealVectorStateSpace> JointSpace(const Scene& scene, const std::shared_ptr<SeedStream>& seeds) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int j = 0; j < 3; ++j) {
    bounds.setLow(j, scene.joint_lower[j]);
    bounds.setHigh(j, scene.joint_upper[j]);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seeds](const ob::StateSpace* sp) { return std::make_shared<SeededSampler>(sp, seeds->Next()); });
  return space;
}

// The plan's waypoints, length and smallest slack along its segments.
void ReadSolution(const og::PathGeometric& path, const CollisionWorld& world, const Eigen::VectorXd& margins,
                  PlannedPath* out) {
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    out->waypoints.emplace_back(v->values[0], v->values[1], v->values[2]);
  }
  out->min_slack = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < out->waypoints.size(); ++i) {
    out->length += (out->waypoints[i + 1] - out->waypoints[i]).norm();
    out->min_slack =
        std::min(out->min_slack, SegmentSlack(world, margins, out->waypoints[i], out->waypoints[i + 1], 0.002));
  }
}

}  // namespace

PlannedPath ArmPathPlanner::Plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) const {
  CheckEndpoint(world_, margins_, start, "start");
  CheckEndpoint(world_, margins_, goal, "goal");
  // Everything random in the plan has a local seed from `seeds` (OMPL's process-wide
  // seed is left alone), and OMPL's info messages are silenced for the plan only.
  const OmplLogLevelGuard quiet(ompl::msg::LOG_WARN);
  auto seeds = std::make_shared<SeedStream>(options_.seed);
  const auto space = JointSpace(world_.scene(), seeds);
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
  ss.setOptimizationObjective(std::make_shared<SeededPathLength>(si));
  ss.setPlanner(MakePlanner(options_.planner, si, *seeds));
  ss.setup();

  PlannedPath out;
  out.planner = options_.planner;
  const auto t0 = std::chrono::steady_clock::now();
  const auto used = std::make_shared<std::atomic<int>>(0);
  const ob::PlannerStatus status = ss.solve(Termination(options_.max_iterations, options_.time_limit, used));
  const auto t1 = std::chrono::steady_clock::now();
  out.iterations = *used;
  const bool budget_spent = options_.max_iterations > 0 && out.iterations >= options_.max_iterations;
  out.stopped_by_time = !budget_spent && std::chrono::duration<double>(t1 - t0).count() >= options_.time_limit;
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !ss.haveExactSolutionPath()) {
    const std::string budget = options_.max_iterations > 0 && !out.stopped_by_time
                                   ? std::to_string(options_.max_iterations) + " iterations"
                                   : FormatForMessage(options_.time_limit) + " s";
    throw PlanningError(PlanningError::Kind::kNoPath,
                        "no collision-free path from " + Q(start) + " to " + Q(goal) + " rad within " + budget +
                            " with " + options_.planner + " (OMPL status: " + status.asString() + ")");
  }
  if (options_.simplify) {
    // The same shortcuts as SimpleSetup::simplifySolution, from the plan's seeds; with
    // an iteration budget, until no shortcut helps (no clock: reproducible).
    SeededSimplifier simplifier(ss, seeds->Next());
    og::PathGeometric& solution = ss.getSolutionPath();
    if (options_.max_iterations > 0) {
      simplifier.simplifyMax(solution);
    } else {
      simplifier.simplify(solution, options_.simplify_time);
    }
  }
  const auto t2 = std::chrono::steady_clock::now();
  out.solve_time = std::chrono::duration<double>(t2 - t0).count();
  out.simplify_time = std::chrono::duration<double>(t2 - t1).count();
  ReadSolution(ss.getSolutionPath(), world_, margins_, &out);
  return out;
}

}  // namespace safedock
