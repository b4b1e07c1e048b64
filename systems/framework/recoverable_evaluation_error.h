#pragma once
/// @file
/// RecoverableEvaluationError: a block was asked to evaluate outside its domain.

#include <memory>
#include <stdexcept>
#include <string>

#include "safedock/systems/framework/abstract_value.h"

namespace safedock {

/// Thrown by a block asked to evaluate at a point outside its domain: a derivative
/// or output that is not finite, a funnel controller outside its funnel. An adaptive
/// integrator treats it as a rejected trial step and retries with a smaller one; if
/// it cannot recover, the simulation fails with this error (same type), its message
/// extended with the integrator's verdict. Elsewhere it is an ordinary error.
/// Simulator::TryAdvanceTo() returns such an unrecovered error as a failed status
/// instead, carrying the error's typed payload (e.g. a funnel's FunnelExit), so that
/// a caller that knows the block's domain can read where the run stopped as a value.
class RecoverableEvaluationError : public std::runtime_error {
 public:
  /// An error with message `what` (name the block and the time) and an optional
  /// typed `payload` describing where the domain ended.
  explicit RecoverableEvaluationError(const std::string& what, std::shared_ptr<const AbstractValue> payload = nullptr)
      : std::runtime_error(what), payload_(std::move(payload)) {}
  /// The block's typed description of the point (null if none).
  const std::shared_ptr<const AbstractValue>& payload() const noexcept { return payload_; }
  /// Appends `more` to the message (used by integrators to add their flag). The
  /// message stays in std::runtime_error's storage, so copies never throw.
  void AppendContext(const std::string& more) {
    static_cast<std::runtime_error&>(*this) = std::runtime_error(std::string(what()) + more);
  }

 private:
  std::shared_ptr<const AbstractValue> payload_;
};

}  // namespace safedock
