#pragma once
/// @file
/// Private helpers shared by the SUNDIALS-based solvers (not installed).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include <nvector/nvector_serial.h>

#include "safedock/diagrams/integrators/ode_solver.h"
#include "safedock/systems/framework/recoverable_evaluation_error.h"
#include <sundials/sundials_context.h>

namespace safedock::internal {

/// Owns a SUNContext and one serial N_Vector; collects SUNDIALS error messages and
/// exceptions thrown by user callbacks (which must not cross the C code).
class SundialsResources {
 public:
  explicit SundialsResources(int n) {
    if (SUNContext_Create(nullptr, &context_) != 0) throw OdeSolverError("SUNContext_Create failed");
    y_ = N_VNew_Serial(n > 0 ? n : 1, context_);
    if (y_ == nullptr) {
      SUNContext_Free(&context_);
      throw OdeSolverError("N_VNew_Serial failed");
    }
  }
  SundialsResources(const SundialsResources&) = delete;
  SundialsResources& operator=(const SundialsResources&) = delete;
  ~SundialsResources() {
    N_VDestroy(y_);
    SUNContext_Free(&context_);
  }

  SUNContext context() const { return context_; }
  N_Vector y() const { return y_; }
  double* y_data() const { return N_VGetArrayPointer(y_); }

  /// Runs `f`; a RecoverableEvaluationError becomes SUNDIALS' "recoverable" return
  /// code 1 (the method retries with a smaller step), any other exception the
  /// unrecoverable -1. The latest exception is kept for AfterCall().
  template <class F>
  int Guarded(F&& f) noexcept {
    try {
      f();
      return 0;
    } catch (const RecoverableEvaluationError&) {
      pending_ = std::current_exception();
      return 1;
    } catch (...) {
      pending_ = std::current_exception();
      return -1;
    }
  }
  /// After a SUNDIALS call that returned `flag`: on success,
  /// forgets errors the method recovered from; on failure, rethrows the block's
  /// exception (same type, the method's verdict appended if it was recoverable) or,
  /// without one, throws OdeSolverError with `method`, `t`, the flag and SUNDIALS'
  /// message.
  /// `flag_name(flag)` is SUNDIALS' *GetReturnFlagName, called only on failure (it
  /// returns a string allocated with malloc, freed here).
  template <class NameFn>
  void AfterCall(int flag, NameFn flag_name_of, const std::string& method, double t) {
    if (flag >= 0) {
      if (pending_) pending_ = nullptr;
      if (!last_message_.empty()) last_message_.clear();
      return;
    }
    char* raw_name = flag_name_of(flag);
    const std::string flag_name = raw_name != nullptr ? raw_name : "unknown flag";
    std::free(raw_name);
    const std::string verdict = " (" + method + " gave up with " + flag_name + ", flag " + std::to_string(flag) + ")";
    if (pending_) {
      std::exception_ptr e = pending_;
      pending_ = nullptr;
      try {
        std::rethrow_exception(e);
      } catch (RecoverableEvaluationError& recoverable) {
        recoverable.AppendContext(verdict);
        throw;
      }
    }
    std::string msg = method + " failed at t = " + std::to_string(t) + " with " + flag_name + " (flag " +
                      std::to_string(flag) + ")";
    if (!last_message_.empty()) msg += ": " + TakeMessage();
    throw OdeSolverError(msg);
  }
  /// SUNDIALS' error handler: keeps the last message for our exception text.
  static void ErrorHandler(int, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<SundialsResources*>(data);
    self->last_message_ = std::string(module) + "::" + function + ": " + msg;
  }
  std::string TakeMessage() {
    std::string m = std::move(last_message_);
    last_message_.clear();
    return m;
  }

 private:
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  std::exception_ptr pending_;
  std::string last_message_;
};

/// Turns a successful one-step return of CVODE or ARKODE into an OdeStepResult:
/// `stop_return` / `root_return` say whether the method reported reaching the stop
/// time or a root; `read_roots(int*)` fills the crossings for a root. A stop-time
/// return must land on t_stop (checked: SUNDIALS 6.4 interpolates there).
template <class ReadRoots>
OdeStepResult ClassifyStep(bool stop_return, bool root_return, double t_reached, double t_stop,
                           const std::string& method, ReadRoots read_roots, std::vector<int>* crossings) {
  OdeStepResult result;
  std::fill(crossings->begin(), crossings->end(), 0);
  if (stop_return) {
    if (std::abs(t_reached - t_stop) > 1e-12 * std::max(1.0, std::abs(t_stop))) {
      throw OdeSolverError(method + " reported reaching the stop time " + std::to_string(t_stop) + " at t = " +
                           std::to_string(t_reached));
    }
    t_reached = t_stop;
    result.reached_stop = true;
  } else if (root_return) {
    read_roots(crossings->data());
    result.root_found = true;
  } else if (t_reached >= t_stop) {
    t_reached = t_stop;
    result.reached_stop = true;
  }
  result.t = t_reached;
  result.crossings = crossings;
  return result;
}

/// Throws std::runtime_error if a SUNDIALS set-up call returned a failure flag.
inline void CheckFlag(int flag, const char* call) {
  if (flag < 0) throw OdeSolverError(std::string(call) + " failed with flag " + std::to_string(flag));
}

}  // namespace safedock::internal
