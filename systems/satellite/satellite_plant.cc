#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock {

SatellitePlant::SatellitePlant(const SatelliteParameters& parameters, std::string name)
    : LeafSystem(std::move(name)), dynamics_(parameters) {
  u_ = &DeclareVectorInputPort("u", 9);
  DeclareContinuousState(18);
  DeclareVectorOutputPort(
      "state", 18, [](const Context& c, Eigen::Ref<Eigen::VectorXd> s) { s = c.get_continuous_state_vector(); },
      OutputDependencies::None());
  DeclareVectorOutputPort(
      "y", 9, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_continuous_state_vector().head<9>(); },
      OutputDependencies::None());
  DeclareVectorOutputPort(
      "y_dot", 9,
      [](const Context& c, Eigen::Ref<Eigen::VectorXd> v) { v = c.get_continuous_state_vector().tail<9>(); },
      OutputDependencies::None());
}

void SatellitePlant::DoCalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const {
  const auto s = context.get_continuous_state_vector();
  const Vector9d q = s.head<9>();
  const Vector9d qdot = s.tail<9>();
  const Vector9d u = u_->Eval(context);
  derivatives.head<9>() = qdot;
  derivatives.tail<9>() = dynamics_.Acceleration(q, qdot, u);
}

const std::array<std::string, 18>& SatellitePlant::StateNames() {
  static const std::array<std::string, 18> names = {
      "x",     "y",     "z",     "phi",     "theta",     "psi",     "theta1",     "psi1",     "theta2",
      "x_dot", "y_dot", "z_dot", "phi_dot", "theta_dot", "psi_dot", "theta1_dot", "psi1_dot", "theta2_dot"};
  return names;
}

const std::array<std::string, 9>& SatellitePlant::InputNames() {
  static const std::array<std::string, 9> names = {"u1", "u2", "u3", "u4", "u5", "u6", "u7", "u8", "u9"};
  return names;
}

}  // namespace safedock
