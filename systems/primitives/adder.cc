#include "safedock/systems/primitives/adder.h"

#include <stdexcept>

namespace safedock {

Adder::Adder(int num_inputs, int size, std::string name) : LeafSystem(std::move(name)) {
  if (num_inputs < 1) throw std::invalid_argument("Adder needs at least one input, got " + std::to_string(num_inputs));
  for (int i = 0; i < num_inputs; ++i) DeclareVectorInputPort("u" + std::to_string(i), size);
  DeclareVectorOutputPort(
      "sum", size,
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
        y = get_input_port(0).Eval(c);
        for (int i = 1; i < num_input_ports(); ++i) y += get_input_port(i).Eval(c);
      },
      OutputDependencies::AllInputs());
}

}  // namespace safedock
