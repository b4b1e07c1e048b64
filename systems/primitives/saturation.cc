#include "safedock/systems/primitives/saturation.h"

#include <stdexcept>

namespace safedock {

Saturation::Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, std::string name)
    : LeafSystem(std::move(name)), lower_(lower), upper_(upper) {
  if (lower.size() != upper.size()) throw std::invalid_argument("Saturation: lower and upper limits differ in size");
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!(lower[i] <= upper[i])) {
      throw std::invalid_argument("Saturation: lower limit " + std::to_string(lower[i]) + " of element " +
                                  std::to_string(i) + " is not <= upper limit " + std::to_string(upper[i]));
    }
  }
  const InputPort& u = DeclareVectorInputPort("u", static_cast<int>(lower.size()));
  DeclareVectorOutputPort(
      "y", static_cast<int>(lower.size()),
      [this, &u](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = u.Eval(c).cwiseMax(lower_).cwiseMin(upper_); },
      OutputDependencies::AllInputs());
}

}  // namespace safedock
