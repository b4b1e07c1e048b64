#include "safedock/systems/primitives/integrator.h"

namespace safedock {

Integrator::Integrator(int size, std::string name) : Integrator(Eigen::VectorXd::Zero(size), std::move(name)) {}

Integrator::Integrator(const Eigen::VectorXd& initial, std::string name) : LeafSystem(std::move(name)) {
  DeclareVectorInputPort("u", static_cast<int>(initial.size()));
  DeclareContinuousState(initial);
  DeclareVectorOutputPort(
      "y", static_cast<int>(initial.size()),
      [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_continuous_state_vector(); },
      OutputDependencies::None());
}

void Integrator::DoCalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const {
  derivatives = get_input_port(0).Eval(context);
}

}  // namespace safedock
