// The guarded control loop (reference, funnel controller, sampled random policy,
// safety filter, plant) simulates without heap allocation per step or per event.
// Counts malloc, calloc and realloc, as tests/diagrams/simulator_allocation_test.cc.
#include <atomic>
#include <cstddef>
#include <memory>
#include <numbers>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/docking/paper_reference.h"
#include "safedock/systems/control/funnel_blend.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/control/trajectory_source.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/primitives/constant_vector_source.h"

#include "tests/support/allocation_counter.h"

namespace safedock {
namespace {

// y'' = u, y in R^n: state (y, y_dot), outputs "y" and "y_dot".
class DoubleIntegrator final : public LeafSystem {
 public:
  explicit DoubleIntegrator(int n) : LeafSystem("plant"), n_(n) {
    u_ = &DeclareVectorInputPort("u", n);
    DeclareContinuousState(2 * n);
    DeclareVectorOutputPort(
        "y", n, [n](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_continuous_state_vector().head(n); },
        OutputDependencies::None());
    DeclareVectorOutputPort(
        "y_dot", n,
        [n](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_continuous_state_vector().tail(n); },
        OutputDependencies::None());
  }

 protected:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot.head(n_) = c.get_continuous_state_vector().tail(n_);
    xdot.tail(n_) = u_->Eval(c);
  }

 private:
  int n_;
  const InputPort* u_;
};

std::unique_ptr<Diagram> MakeGuardedLoop() {
  const auto [lower, upper] = SampledPolicy::SeedActionBounds();
  DiagramBuilder b("guarded_loop");
  auto* plant = b.AddSystem<DoubleIntegrator>(9);
  auto* ref = b.AddSystem<TrajectorySource>(std::make_shared<PaperReference>(), "reference");
  auto* fc = b.AddSystem<FunnelController>(9, FunnelFunction::Constant(8.0 / std::numbers::pi));
  auto* rl = b.AddSystem<SampledPolicy>(std::make_shared<UniformRandomPolicy>(9, lower, upper), 1.0, lower, upper, 11);
  auto* filter = b.AddSystem<FunnelBlend>(9);
  auto* alpha = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "alpha");
  b.Connect(plant->GetOutputPort("y"), fc->get_y_input_port());
  b.Connect(plant->GetOutputPort("y_dot"), fc->get_y_dot_input_port());
  b.Connect(ref->GetOutputPort("y_ref"), fc->get_y_ref_input_port());
  b.Connect(ref->GetOutputPort("y_ref_dot"), fc->get_y_ref_dot_input_port());
  b.Connect(fc->get_e_output_port(), rl->get_observation_input_port());
  b.Connect(alpha->get_output_port(0), filter->GetInputPort("alpha"));
  b.Connect(fc->get_u_funnel_output_port(), filter->GetInputPort("u_funnel"));
  b.Connect(rl->get_action_output_port(), filter->GetInputPort("u_rl"));
  b.Connect(filter->GetOutputPort("u"), plant->get_input_port(0));
  b.ExportOutput(fc->get_e1_norm_output_port(), "e1_norm");
  return b.Build();
}

TEST_CASE("The guarded loop allocates no heap memory per step or per event") {
  g_allocations = 0;  // the counter itself works
  g_counting = true;
  g_escape = new double[4];
  g_counting = false;
  delete[] g_escape;
  REQUIRE(g_allocations.load() == 1);

  const auto diagram = MakeGuardedLoop();
  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams, IntegratorScheme::kArkodeErk,
                      IntegratorScheme::kRk4, IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    SimulatorConfig config;
    config.integrator = scheme;
    Simulator sim(*diagram, nullptr, config);
    sim.AdvanceTo(1.5);  // warm up: initialisation may allocate
    const auto before = sim.get_statistics();
    g_allocations = 0;
    g_counting = true;
    sim.AdvanceTo(30.0);
    g_counting = false;
    const auto after = sim.get_statistics();
    CHECK(g_allocations.load() == 0);
    CHECK(after.steps - before.steps > 50);
    CHECK(after.unrestricted_updates - before.unrestricted_updates == 29);  // t = 2, ..., 30
    CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] < 1.0);  // still in the funnel
  }
}

}  // namespace
}  // namespace safedock
