#pragma once
/// @file
/// Private helpers shared by the SUNDIALS-based solvers (not installed).

#include <exception>
#include <stdexcept>
#include <string>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

namespace safedock::internal {

/// Owns a SUNContext and one serial N_Vector; collects SUNDIALS error messages and
/// exceptions thrown by user callbacks (which must not cross the C code).
class SundialsResources {
 public:
  explicit SundialsResources(int n) {
    if (SUNContext_Create(nullptr, &context_) != 0) throw std::runtime_error("SUNContext_Create failed");
    y_ = N_VNew_Serial(n > 0 ? n : 1, context_);
    if (y_ == nullptr) {
      SUNContext_Free(&context_);
      throw std::runtime_error("N_VNew_Serial failed");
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

  /// Runs `f` and turns an exception into the return code -1 (kept for Rethrow()).
  template <class F>
  int Guarded(F&& f) noexcept {
    try {
      f();
      return 0;
    } catch (...) {
      if (!pending_) pending_ = std::current_exception();
      return -1;
    }
  }
  /// Rethrows an exception caught in a callback, if any.
  void RethrowPending() {
    if (pending_) {
      std::exception_ptr e = pending_;
      pending_ = nullptr;
      std::rethrow_exception(e);
    }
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

/// Throws std::runtime_error if a SUNDIALS set-up call returned a failure flag.
inline void CheckFlag(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed with flag " + std::to_string(flag));
}

}  // namespace safedock::internal
