#include "safedock/systems/primitives/gain.h"

namespace safedock {

Gain::Gain(double k, int size, std::string name) : Gain(Eigen::VectorXd::Constant(size, k), std::move(name)) {}

Gain::Gain(const Eigen::VectorXd& k, std::string name) : LeafSystem(std::move(name)), k_(k) {
  const int n = static_cast<int>(k.size());
  const InputPort& u = DeclareVectorInputPort("u", n);
  DeclareVectorOutputPort(
      "y", n, [this, &u](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = k_.cwiseProduct(u.Eval(c)); },
      OutputDependencies::AllInputs());
}

}  // namespace safedock
