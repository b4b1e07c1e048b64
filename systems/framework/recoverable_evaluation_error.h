#pragma once
/// @file
/// RecoverableEvaluationError: a block was asked to evaluate outside its domain.

#include <stdexcept>
#include <string>

namespace safedock {

/// Thrown by a block asked to evaluate at a point outside its domain: a derivative
/// or output that is not finite, a funnel controller outside its funnel. An adaptive
/// integrator treats it as a rejected trial step and retries with a smaller one; if
/// it cannot recover, the simulation fails with this error (same type), its message
/// extended with the integrator's verdict. Elsewhere it is an ordinary error.
class RecoverableEvaluationError : public std::runtime_error {
 public:
  /// An error with message `what` (name the block and the time).
  explicit RecoverableEvaluationError(const std::string& what) : std::runtime_error(what) {}
  /// Appends `more` to the message (used by integrators to add their flag). The
  /// message stays in std::runtime_error's storage, so copies never throw.
  void AppendContext(const std::string& more) {
    static_cast<std::runtime_error&>(*this) = std::runtime_error(std::string(what()) + more);
  }
};

}  // namespace safedock
