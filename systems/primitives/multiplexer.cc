#include "safedock/systems/primitives/multiplexer.h"

#include <numeric>
#include <stdexcept>

namespace safedock {

Multiplexer::Multiplexer(const std::vector<int>& sizes, std::string name) : LeafSystem(std::move(name)) {
  if (sizes.empty()) throw std::invalid_argument("Multiplexer needs at least one input");
  for (size_t i = 0; i < sizes.size(); ++i) DeclareVectorInputPort("u" + std::to_string(i), sizes[i]);
  DeclareVectorOutputPort(
      "y", std::accumulate(sizes.begin(), sizes.end(), 0),
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
        Eigen::Index at = 0;
        for (int i = 0; i < num_input_ports(); ++i) {
          const Eigen::VectorXd& u = get_input_port(i).Eval(c);
          y.segment(at, u.size()) = u;
          at += u.size();
        }
      },
      OutputDependencies::AllInputs());
}

}  // namespace safedock
