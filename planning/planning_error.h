#pragma once
/// @file
/// PlanningError: why a reference could not be planned.

#include <stdexcept>
#include <string>

namespace safedock {

/// Thrown by the planner, smoother and pipeline when no reference can be produced.
/// The message says what failed with the numbers involved (pair names, distances,
/// time limits, constraint names).
class PlanningError : public std::runtime_error {
 public:
  /// What went wrong.
  enum class Kind {
    kStartInCollision,  ///< the start configuration violates the clearance margin
    kGoalInCollision,   ///< the goal (given, or every IK solution) violates the margin
    kGoalUnreachable,   ///< the grasp's pre-grasp point is out of the arm's reach or joint limits
    kNoPath,            ///< no exact path within the time limit
    kSmoothingFailed,   ///< Ipopt did not find a feasible spline (the message names the constraint)
  };
  /// An error of `kind` with `message`.
  PlanningError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  /// What went wrong.
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

}  // namespace safedock
