#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"
#include "tests/support/controlled_oscillators.h"

namespace safedock {
namespace {

Eigen::VectorXd RunOne(const Diagram& diagram, int k, IntegratorScheme scheme) {
  SimulatorConfig config;
  config.integrator = scheme;
  Simulator sim(diagram, nullptr, config);
  Eigen::VectorXd x0(diagram.num_continuous_states());
  for (int i = 0; i < x0.size(); ++i) x0[i] = 0.1 * (k + 1) * (i % 2 ? -1.0 : 1.0);
  sim.get_mutable_context().SetContinuousState(x0);
  sim.AdvanceTo(5.0);
  Eigen::VectorXd out(x0.size() + 1);
  out << sim.get_context().get_continuous_state_vector(), static_cast<double>(sim.get_statistics().steps);
  return out;
}

TEST_CASE("Eight contexts of one diagram on eight threads give bit-identical results to a serial run") {
  const auto diagram = test::MakeControlledOscillators();
  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4,
                      IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    std::vector<Eigen::VectorXd> serial(8), parallel(8);
    for (int k = 0; k < 8; ++k) serial[k] = RunOne(*diagram, k, scheme);
    std::vector<std::thread> threads;
    for (int k = 0; k < 8; ++k) threads.emplace_back([&, k] { parallel[k] = RunOne(*diagram, k, scheme); });
    for (auto& t : threads) t.join();
    for (int k = 0; k < 8; ++k) CHECK(serial[k] == parallel[k]);
    CHECK(serial[0] != serial[1]);  // the runs really differ
  }
}

}  // namespace
}  // namespace safedock
