// DwellTimeActivation against a brute-force evaluation of its definition,
// alpha(t) = max(0, max_{s in [t - t_d, t]} |e2(s)| - lambda), on a known signal.
#include "safedock/systems/control/dwell_time_activation.h"

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/constant_vector_source.h"

namespace safedock {
namespace {

double Signal(double t) { return 0.55 + 0.35 * std::sin(1.3 * t) + 0.12 * std::sin(5.1 * t); }

// |e2|(t) = Signal(t), from time alone.
struct SignalSource final : LeafSystem {
  SignalSource() : LeafSystem("signal") {
    DeclareVectorOutputPort(
        "y", 1, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y[0] = Signal(c.get_time()); },
        OutputDependencies::None());
  }
};

constexpr double kLambda = 0.8, kDwell = 1.0;

// The definition evaluated by brute force: the signal on a 1e-4 s grid, the window
// maximum by scanning the grid points inside [max(0, t - t_d), t] plus both ends.
class BruteForce {
 public:
  explicit BruteForce(double horizon) : step_(1e-4) {
    for (int i = 0; i * step_ <= horizon + kDwell; ++i) grid_.push_back(Signal(i * step_));
  }
  double Alpha(double t) const {
    const double start = std::max(0.0, t - kDwell);
    double best = std::max(Signal(start), Signal(t));
    for (int i = static_cast<int>(std::ceil(start / step_)); i * step_ <= t; ++i) best = std::max(best, grid_[i]);
    return std::max(0.0, best - kLambda);
  }

 private:
  double step_;
  std::vector<double> grid_;
};

struct Setup {
  std::unique_ptr<Diagram> diagram;
  const DwellTimeActivation* activation;
};

Setup Make() {
  DiagramBuilder b("activation_test");
  auto* signal = b.AddSystem<SignalSource>();
  auto* activation = b.AddSystem<DwellTimeActivation>(kLambda, kDwell);
  // Something to integrate, so that the integrator takes steps.
  auto* one = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "one");
  auto* clock = b.AddSystem<Integrator>(1, "clock");
  b.Connect(*one, *clock);
  b.Connect(*signal, *activation);
  b.ExportOutput(activation->get_alpha_output_port(), "alpha");
  return {b.Build(), activation};
}

TEST_CASE("alpha(t) matches a brute-force evaluation of the definition") {
  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4,
                      IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    Setup s = Make();
    SimulatorConfig config;
    config.integrator = scheme;
    config.max_step = 0.01;
    config.fixed_step = 0.01;
    Simulator sim(*s.diagram, nullptr, config);
    const BruteForce brute(21.0);
    double worst = 0.0;
    int active_samples = 0;
    for (int i = 1; i <= 1500; ++i) {
      const double t = 0.0137 * i;
      sim.AdvanceTo(t);
      const double alpha = s.diagram->get_output_port(0).Eval(sim.get_context())[0];
      const double expected = brute.Alpha(t);
      worst = std::max(worst, std::abs(alpha - expected));
      active_samples += expected > 0.0;
    }
    // Sampling |e2| at steps h = 0.01 misses at most h^2 max|e2''| / 8 = 4.6e-5.
    INFO("worst |alpha - brute force| = " << worst);
    CHECK(worst < 1e-4);
    CHECK(active_samples > 100);  // the test exercises the active region
  }
}

TEST_CASE("Onsets are located where the brute-force alpha leaves zero, at least a dwell time apart") {
  Setup s = Make();
  SimulatorConfig config;
  config.max_step = 0.01;
  Simulator sim(*s.diagram, nullptr, config);
  const double horizon = 40.0;
  sim.AdvanceTo(horizon);
  const auto record = s.activation->GetInterventions(s.diagram->GetSubsystemContext(*s.activation, sim.get_context()));
  // Brute force: where alpha leaves 0 on a fine grid.
  const BruteForce brute(horizon);
  std::vector<double> expected;
  double previous = brute.Alpha(0.0);
  for (double t = 0.002; t <= horizon; t += 0.002) {
    const double a = brute.Alpha(t);
    if (previous == 0.0 && a > 0.0) expected.push_back(t);
    previous = a;
  }
  REQUIRE(expected.size() >= 5);
  REQUIRE(record.onsets.size() == expected.size());
  for (size_t k = 0; k < expected.size(); ++k) CHECK(record.onsets[k] == Approx(expected[k]).margin(3e-3));
  for (size_t k = 1; k < record.onsets.size(); ++k) CHECK(record.onsets[k] - record.onsets[k - 1] >= kDwell);
  REQUIRE(record.releases.size() >= record.onsets.size() - 1);
  for (size_t k = 0; k < record.releases.size(); ++k) CHECK(record.releases[k] - record.onsets[k] >= kDwell);
  // Active time from the record equals the brute-force measure of {alpha > 0}.
  double active = 0.0;
  for (double t = 0.001; t < horizon; t += 0.002) active += (brute.Alpha(t) > 0.0) * 0.002;
  CHECK(record.ActiveTime(horizon) == Approx(active).margin(0.02));
}

TEST_CASE("Bad activation parameters are refused") {
  CHECK_THROWS_WITH(DwellTimeActivation(1.0, 1.0), Catch::Contains("lambda"));
  CHECK_THROWS_WITH(DwellTimeActivation(0.5, 0.0), Catch::Contains("dwell_time"));
}

}  // namespace
}  // namespace safedock
