#include "safedock/systems/primitives/demultiplexer.h"

#include <numeric>
#include <stdexcept>

namespace safedock {

Demultiplexer::Demultiplexer(const std::vector<int>& sizes, std::string name) : LeafSystem(std::move(name)) {
  if (sizes.empty()) throw std::invalid_argument("Demultiplexer needs at least one output");
  const InputPort& u = DeclareVectorInputPort("u", std::accumulate(sizes.begin(), sizes.end(), 0));
  int start = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const int n = sizes[i];
    DeclareVectorOutputPort(
        "y" + std::to_string(i), n,
        [&u, start, n](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = u.Eval(c).segment(start, n); },
        OutputDependencies::AllInputs());
    start += n;
  }
}

}  // namespace safedock
