#pragma once
/// @file
/// FunnelController: the funnel control law for plants of relative degree two.

#include <string>

#include <Eigen/Core>

#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// The funnel controller for a plant of relative degree two with output y in R^m
/// (any units; the funnel function's phi is in 1/those units). With the tracking
/// error e = y - y_ref and its derivative e_dot = y_dot - y_ref_dot:
///
///   e1 = phi(t) e,
///   e2 = phi(t) e_dot + e1 / (1 - |e1|^2),
///   u_funnel = -e2 / (1 - |e2|^2),
///
/// |.| the Euclidean norm. Defined while |e1| < 1 and |e2| < 1 (inside the funnel).
///
/// Inputs "y", "y_dot", "y_ref", "y_ref_dot" (each m). Outputs "u_funnel" (m), "e"
/// (m), "e1_norm" (1) and "e2_norm" (1), all computed once per context change in one
/// cache entry; every output depends directly on every input. No state.
///
/// Leaving the funnel ends a simulation: witnesses "funnel_e1" (guard 1 - |e1|) and
/// "funnel_e2" (guard 1 - |e2|, and -1 where |e1| >= 1), both kPositiveToNegative,
/// locate the exit time and request termination there (FunnelExitTermination: the
/// Simulator's status carries a FunnelExit saying which error and its norm).
/// Computing the outputs at a point outside the funnel (e.g. at an integrator's
/// trial step) throws FunnelViolation instead, an error there being undefined
/// (recoverable: an adaptive integrator retries the step shorter, and the witness
/// then finds the exit). A method that cannot retry fails with it, type included.
class FunnelController final : public LeafSystem {
 public:
  /// A controller for outputs of size `m` >= 1 with funnel `phi`.
  FunnelController(int m, FunnelFunction phi, std::string name = "funnel_controller");

  /// |e1| and |e2| (dimensionless).
  struct ErrorNorms {
    double e1_norm = 0.0;  ///< |e1| = phi |e|
    double e2_norm = 0.0;  ///< |e2|; +inf when |e1| >= 1 (e2 is undefined there)
    /// Whether the error is inside the funnel: |e1| < 1 and |e2| < 1.
    bool inside() const { return e1_norm < 1.0 && e2_norm < 1.0; }
  };

  /// The control law for one phi (> 0), e and e_dot (size m each): writes u_funnel
  /// (size m, must not alias e or e_dot) and returns |e1|, |e2|. Outside the funnel
  /// u_funnel is left unspecified. Allocates nothing.
  static ErrorNorms Compute(double phi, const Eigen::Ref<const Eigen::VectorXd>& e,
                            const Eigen::Ref<const Eigen::VectorXd>& e_dot, Eigen::Ref<Eigen::VectorXd> u_funnel);

  /// Output size m.
  int output_size() const { return m_; }
  /// The funnel function.
  const FunnelFunction& funnel() const { return phi_; }

  /// Input "y": the plant output.
  const InputPort& get_y_input_port() const { return *y_; }
  /// Input "y_dot": its time derivative.
  const InputPort& get_y_dot_input_port() const { return *y_dot_; }
  /// Input "y_ref": the reference.
  const InputPort& get_y_ref_input_port() const { return *y_ref_; }
  /// Input "y_ref_dot": the reference's time derivative.
  const InputPort& get_y_ref_dot_input_port() const { return *y_ref_dot_; }
  /// Output "u_funnel" (m).
  const OutputPort& get_u_funnel_output_port() const { return get_output_port(0); }
  /// Output "e" = y - y_ref (m).
  const OutputPort& get_e_output_port() const { return get_output_port(1); }
  /// Output "e1_norm" = |e1| (1).
  const OutputPort& get_e1_norm_output_port() const { return get_output_port(2); }
  /// Output "e2_norm" = |e2| (1).
  const OutputPort& get_e2_norm_output_port() const { return get_output_port(3); }

 private:
  double CheckedPhi(const Context& context) const;
  ErrorNorms NormsFromInputs(const Context& context) const;
  void CalcSignals(const Context& context, Eigen::Ref<Eigen::VectorXd> signals) const;
  [[noreturn]] void ThrowViolation(const Context& context, const ErrorNorms& norms, bool e2_witness) const;
  EventStatus ExitTermination(const Context& context, const ErrorNorms& norms, bool e2_witness) const;

  int m_;
  FunnelFunction phi_;
  const InputPort* y_ = nullptr;
  const InputPort* y_dot_ = nullptr;
  const InputPort* y_ref_ = nullptr;
  const InputPort* y_ref_dot_ = nullptr;
  int signals_ = -1;  // cache entry [u_funnel (m); e (m); e_dot (m); |e1|; |e2|]
};

}  // namespace safedock
