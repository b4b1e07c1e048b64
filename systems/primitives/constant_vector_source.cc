#include "safedock/systems/primitives/constant_vector_source.h"

namespace safedock {

ConstantVectorSource::ConstantVectorSource(const Eigen::VectorXd& value, std::string name)
    : LeafSystem(std::move(name)) {
  value_ = DeclareNumericParameter("value", value);
  DeclareVectorOutputPort(
      "y", static_cast<int>(value.size()),
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_numeric_parameter(value_); },
      OutputDependencies::None());
}

}  // namespace safedock
