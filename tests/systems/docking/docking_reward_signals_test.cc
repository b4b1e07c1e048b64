#include "safedock/systems/docking/docking_reward_signals.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/integrator.h"

namespace safedock {
namespace {

TEST_CASE("DockingRewardSignals with the funnel: ports, dependencies and hand values") {
  DockingRewardSignals s(2, true);
  CHECK(s.get_name() == "reward_signals");
  CHECK(s.funnel_enabled());
  CHECK(s.size() == 2);
  REQUIRE(s.num_input_ports() == 4);
  CHECK(s.get_input_port(0).get_name() == "e");
  CHECK(s.get_input_port(0).size() == 2);
  CHECK(s.get_input_port(1).get_name() == "alpha");
  CHECK(s.get_input_port(1).size() == 1);
  CHECK(s.get_input_port(2).get_name() == "u_funnel");
  CHECK(s.get_input_port(2).size() == 2);
  CHECK(s.get_input_port(3).get_name() == "u_rl");
  CHECK(s.get_input_port(3).size() == 2);
  REQUIRE(s.num_output_ports() == 3);
  CHECK(s.get_tracking_reward_output_port().get_name() == "tracking_reward");
  CHECK(s.get_intervention_rate_output_port().get_name() == "intervention_rate");
  CHECK(s.get_funnel_input_norm_output_port().get_name() == "funnel_input_norm");
  for (int i = 0; i < 3; ++i) CHECK(s.get_output_port(i).size() == 1);
  // Inputs e, alpha, u_funnel, u_rl.
  CHECK(s.DirectFeedthroughInputs(0) == std::vector<bool>{true, false, false, false});
  CHECK(s.DirectFeedthroughInputs(1) == std::vector<bool>{false, true, true, true});
  CHECK(s.DirectFeedthroughInputs(2) == std::vector<bool>{false, true, true, false});

  auto c = s.CreateDefaultContext();
  c->FixInputPort(0, Eigen::Vector2d(0.3, -0.4));  // |e| = 0.5
  c->FixInputPort(1, Eigen::VectorXd::Constant(1, 0.5));
  c->FixInputPort(2, Eigen::Vector2d(1.0, 2.0));
  c->FixInputPort(3, Eigen::Vector2d(-2.0, -2.0));  // u_funnel - u_rl = (3, 4), norm 5
  CHECK(s.get_tracking_reward_output_port().Eval(*c)[0] == Approx(0.05).epsilon(1e-15));
  CHECK(s.get_intervention_rate_output_port().Eval(*c)[0] == Approx(2.5).epsilon(1e-15));
  CHECK(s.get_funnel_input_norm_output_port().Eval(*c)[0] == Approx(0.5 * std::sqrt(5.0)).epsilon(1e-15));

  c->FixInputPort(0, Eigen::Vector2d(1.2, 1.6));  // |e| = 2: a negative reward
  c->FixInputPort(1, Eigen::VectorXd::Constant(1, 0.0));  // funnel off: no penalty, no share
  CHECK(s.get_tracking_reward_output_port().Eval(*c)[0] == Approx(-0.1).epsilon(1e-15));
  CHECK(s.get_intervention_rate_output_port().Eval(*c)[0] == 0.0);
  CHECK(s.get_funnel_input_norm_output_port().Eval(*c)[0] == 0.0);

  c->FixInputPort(0, Eigen::Vector2d::Zero());
  c->FixInputPort(1, Eigen::VectorXd::Constant(1, 1.0));
  c->FixInputPort(3, Eigen::Vector2d(1.0, 2.0));  // the policy agrees with the funnel
  CHECK(s.get_tracking_reward_output_port().Eval(*c)[0] == 0.1);
  CHECK(s.get_intervention_rate_output_port().Eval(*c)[0] == 0.0);
  CHECK(s.get_funnel_input_norm_output_port().Eval(*c)[0] == Approx(std::sqrt(5.0)).epsilon(1e-15));
}

TEST_CASE("DockingRewardSignals without the funnel: input e only, the funnel terms are zero") {
  DockingRewardSignals s(3, false, "pure_rl_reward");
  CHECK(s.get_name() == "pure_rl_reward");
  CHECK_FALSE(s.funnel_enabled());
  REQUIRE(s.num_input_ports() == 1);
  CHECK(s.get_input_port(0).get_name() == "e");
  CHECK(s.get_input_port(0).size() == 3);
  CHECK_FALSE(s.HasInputPort("alpha"));
  REQUIRE(s.num_output_ports() == 3);
  CHECK(s.HasOutputPort("intervention_rate"));
  CHECK(s.HasOutputPort("funnel_input_norm"));
  CHECK(s.DirectFeedthroughInputs(0) == std::vector<bool>{true});
  CHECK(s.DirectFeedthroughInputs(1) == std::vector<bool>{false});
  CHECK(s.DirectFeedthroughInputs(2) == std::vector<bool>{false});
  auto c = s.CreateDefaultContext();
  c->FixInputPort(0, Eigen::Vector3d(0.2, 0.4, -0.4));  // |e| = 0.6
  CHECK(s.GetOutputPort("tracking_reward").Eval(*c)[0] == Approx(0.04).epsilon(1e-14));
  CHECK(s.GetOutputPort("intervention_rate").Eval(*c)[0] == 0.0);
  CHECK(s.GetOutputPort("funnel_input_norm").Eval(*c)[0] == 0.0);
  CHECK_THROWS_WITH(DockingRewardSignals(0, false),
                    Catch::Contains("DockingRewardSignals") && Catch::Contains("got 0"));
}

TEST_CASE("DockingRewardSignals: the integrated intervention rate is the step's penalty") {
  constexpr double kAlpha = 0.7;
  const Eigen::Vector3d u_funnel(0.2, -1.1, 0.05), u_rl(-0.3, 0.4, 0.9);
  const double rate = kAlpha * std::sqrt(0.5 * 0.5 + 1.5 * 1.5 + 0.85 * 0.85);
  DiagramBuilder b("penalty");
  auto* e = b.AddSystem<ConstantVectorSource>(Eigen::Vector3d(0.1, 0.0, 0.0), "e");
  auto* alpha = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Constant(1, kAlpha), "alpha");
  auto* uf = b.AddSystem<ConstantVectorSource>(u_funnel, "u_funnel");
  auto* ur = b.AddSystem<ConstantVectorSource>(u_rl, "u_rl");
  auto* signals = b.AddSystem<DockingRewardSignals>(3, true);
  auto* penalty = b.AddSystem<Integrator>(1, "penalty");
  b.Connect(e->get_output_port(0), signals->GetInputPort("e"));
  b.Connect(alpha->get_output_port(0), signals->GetInputPort("alpha"));
  b.Connect(uf->get_output_port(0), signals->GetInputPort("u_funnel"));
  b.Connect(ur->get_output_port(0), signals->GetInputPort("u_rl"));
  b.Connect(signals->get_intervention_rate_output_port(), penalty->get_input_port(0));
  b.ExportOutput(penalty->get_output_port(0), "penalty");
  const std::unique_ptr<Diagram> diagram = b.Build();
  for (auto scheme : {IntegratorScheme::kRk4, IntegratorScheme::kCvodeBdf, IntegratorScheme::kDopri5}) {
    SimulatorConfig config;
    config.integrator = scheme;
    config.fixed_step = 1e-3;
    config.rtol = 1e-12;
    config.atol = 1e-14;
    Simulator sim(*diagram, nullptr, config);
    sim.AdvanceTo(2.0);
    INFO(to_string(scheme));
    CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == Approx(2.0 * rate).epsilon(1e-12));
  }
}

}  // namespace
}  // namespace safedock
