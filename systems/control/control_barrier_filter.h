#pragma once
/// @file
/// ControlBarrierFilter: an exponential control-barrier-function filter on the funnel.

#include <memory>
#include <string>

#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/output_acceleration_model.h"
#include "safedock/systems/control/safety_filter.h"

namespace safedock {

/// Gains of the exponential CBF condition h_ddot + k1 h_dot + k0 h >= 0. With k0 = p1 p2
/// and k1 = p1 + p2 for poles p1, p2 > 0 the comparison system decays no faster than
/// e^{-p t}, so h stays positive if it starts positive with h_dot(0) + p1 h(0) >= 0.
struct ControlBarrierGains {
  double k0 = 1.0;  ///< [1/s^2]
  double k1 = 2.0;  ///< [1/s]
  /// The filter keeps |e| <= (1 - margin) / phi, in [0, 1): h = (1 - margin)^2 - phi^2 |e|^2.
  /// Where the condition binds, h decays to 0 like e^{-p t} and an integrator's error
  /// could carry it across; a margin keeps the true funnel strictly out of reach.
  double margin = 0.05;
};

/// Keeps the tracking error e = y - y_ref inside the funnel |e| < 1/phi(t) with the
/// barrier h = rho^2 - phi^2 |e|^2, rho = 1 - margin (h > 0 strictly inside the
/// funnel), which has relative degree two:
///
///   h_dot  = -2 phi phi' |e|^2 - 2 phi^2 e.e_dot,
///   h_ddot = L_f^2 h + A u,   A = -2 phi^2 e^T G(x),
///   L_f^2 h = -2 (phi'^2 + phi phi'') |e|^2 - 8 phi phi' e.e_dot - 2 phi^2 (|e_dot|^2 + e.(a(x) - y_ref_ddot)),
///
/// with y_ddot = a(x) + G(x) u from the model. The applied input is the closest one to
/// u_rl (Euclidean) that satisfies the condition, a quadratic program with one
/// constraint A u >= b, b = -(L_f^2 h + k1 h_dot + k0 h), in closed form:
///
///   u = u_rl                                  if A u_rl >= b  (activity 0),
///   u = u_rl + (b - A u_rl) A^T / |A|^2        otherwise      (activity 1).
///
/// Where A = 0 (e = 0, or e orthogonal to every input direction) the condition does
/// not depend on u and u = u_rl; at e = 0, h = rho^2 is as far from the boundary as it gets.
/// The input is not bounded: under saturation the condition may be infeasible.
class ControlBarrierFilter final : public SafetyFilter {
 public:
  /// A filter for the plant `model` (not null) and funnel `phi` (with phi_ddot),
  /// gains k0, k1 > 0. Throws std::invalid_argument otherwise.
  ControlBarrierFilter(std::shared_ptr<const OutputAccelerationModel> model, FunnelFunction phi,
                       ControlBarrierGains gains = {}, std::string name = "control_barrier_filter");

  /// The name given at construction (the registered filter's, in a docking loop).
  std::string name() const override { return name_; }
  int state_size() const override { return model_->state_size(); }
  int output_size() const override { return model_->output_size(); }
  int input_size() const override { return model_->input_size(); }
  /// The closed-form QP above; returns 1 where the constraint binds, else 0.
  double Filter(const SafetyFilterInput& input, Eigen::Ref<Eigen::VectorXd> u) const override;

  /// The barrier h = (1 - margin)^2 - phi(t)^2 |e|^2 (dimensionless).
  double Barrier(double t, const Eigen::Ref<const Eigen::VectorXd>& e) const;
  /// The gains.
  const ControlBarrierGains& gains() const { return gains_; }

 private:
  std::shared_ptr<const OutputAccelerationModel> model_;
  FunnelFunction phi_;
  ControlBarrierGains gains_;
  std::string name_;
};

}  // namespace safedock
