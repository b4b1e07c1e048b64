#pragma once
// A mass-spring-damper written as a user would write a block (docs/writing-a-block.md
// shows this file): m x'' + c x' + k x = force.
#include "safedock/systems/framework/leaf_system.h"

namespace safedock::test {

class MassSpringDamper final : public LeafSystem {
 public:
  MassSpringDamper(double mass, double stiffness, double damping) : LeafSystem("mass_spring_damper") {
    force_ = &DeclareVectorInputPort("force", 1);                        // N
    DeclareContinuousState(2);                                            // position m, velocity m/s
    params_ = DeclareNumericParameter("m_k_c", Eigen::Vector3d(mass, stiffness, damping));
    DeclareVectorOutputPort("position", 1, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
      y[0] = c.get_continuous_state_vector()[0];
    });
  }

 protected:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    const auto x = c.get_continuous_state_vector();
    const Eigen::VectorXd& p = c.get_numeric_parameter(params_);  // m, k, c
    xdot << x[1], (force_->Eval(c)[0] - p[1] * x[0] - p[2] * x[1]) / p[0];
  }

 private:
  const InputPort* force_;
  int params_;
};

/// The free response x(t) of m x'' + c x' + k x = 0 (underdamped), from x0, v0.
inline double MassSpringDamperPosition(double m, double k, double c, double x0, double v0, double t) {
  const double wn = std::sqrt(k / m);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return std::exp(-zeta * wn * t) * (x0 * std::cos(wd * t) + (v0 + zeta * wn * x0) / wd * std::sin(wd * t));
}

}  // namespace safedock::test
