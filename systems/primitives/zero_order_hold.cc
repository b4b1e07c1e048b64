#include "safedock/systems/primitives/zero_order_hold.h"

namespace safedock {

ZeroOrderHold::ZeroOrderHold(double period, int size, double offset, std::string name)
    : LeafSystem(std::move(name)), period_(period) {
  const InputPort& u = DeclareVectorInputPort("u", size);
  DeclareDiscreteState(size);
  DeclarePeriodicDiscreteUpdateEvent(
      period, offset, [&u](const Context& c, Eigen::Ref<Eigen::VectorXd> next) { next = u.Eval(c); });
  DeclareVectorOutputPort(
      "y", size, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_discrete_state_vector(); },
      OutputDependencies::None());
}

}  // namespace safedock
