#include "safedock/systems/primitives/multiplier.h"

#include <stdexcept>

namespace safedock {

Multiplier::Multiplier(int num_inputs, int size, std::string name)
    : Multiplier(Mode::kElementwise, num_inputs, size, std::move(name)) {}

std::unique_ptr<Multiplier> Multiplier::ScalarTimesVector(int size, std::string name) {
  return std::unique_ptr<Multiplier>(new Multiplier(Mode::kScalarTimesVector, 2, size, std::move(name)));
}

Multiplier::Multiplier(Mode mode, int num_inputs, int size, std::string name)
    : LeafSystem(std::move(name)), mode_(mode) {
  if (num_inputs < 1) throw std::invalid_argument("Multiplier needs at least one input");
  if (mode == Mode::kScalarTimesVector) {
    const InputPort& s = DeclareVectorInputPort("scalar", 1);
    const InputPort& v = DeclareVectorInputPort("vector", size);
    DeclareVectorOutputPort(
        "product", size,
        [&s, &v](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = s.Eval(c)[0] * v.Eval(c); },
        OutputDependencies::AllInputs());
    return;
  }
  for (int i = 0; i < num_inputs; ++i) DeclareVectorInputPort("u" + std::to_string(i), size);
  DeclareVectorOutputPort(
      "product", size,
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
        y = get_input_port(0).Eval(c);
        for (int i = 1; i < num_input_ports(); ++i) y.array() *= get_input_port(i).Eval(c).array();
      },
      OutputDependencies::AllInputs());
}

}  // namespace safedock
