#include "safedock/learning/pendulum/pendulum_environment.h"

#include <numbers>
#include <random>
#include <stdexcept>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/learning/nn/dense.h"

namespace safedock::rl {

namespace {

const GymPendulum& FindPendulum(const Diagram& diagram) {
  for (int i = 0; i < diagram.num_subsystems(); ++i) {
    if (const auto* p = dynamic_cast<const GymPendulum*>(&diagram.get_subsystem(i))) return *p;
  }
  throw std::invalid_argument("PendulumEnvironment: diagram '" + diagram.get_name() + "' has no GymPendulum");
}

DiagramEnvironmentConfig PendulumConfig(const Diagram& diagram) {
  const GymPendulumParameters& p = FindPendulum(diagram).parameters();
  DiagramEnvironmentConfig c;
  c.reward_timing = RewardTiming::kBeforeStep;
  c.step_period = p.dt;
  c.horizon = p.dt * PendulumEnvironment::kEpisodeSteps;
  c.horizon_is_terminal = false;
  c.action_lower = Eigen::VectorXd::Constant(1, -p.max_torque);
  c.action_upper = Eigen::VectorXd::Constant(1, p.max_torque);
  return c;
}

}  // namespace

PendulumEnvironment::PendulumEnvironment(std::shared_ptr<const Diagram> diagram)
    : DiagramEnvironment(diagram, PendulumConfig(*diagram)) {}

std::shared_ptr<const Diagram> PendulumEnvironment::MakeDiagram(const GymPendulumParameters& parameters) {
  DiagramBuilder b("pendulum_v1");
  auto* pendulum = b.AddSystem<GymPendulum>(parameters, "pendulum", parameters.dt);
  b.ExportInput(pendulum->GetInputPort("u"), "action");
  b.ExportOutput(pendulum->GetOutputPort("observation"), "observation");
  b.ExportOutput(pendulum->GetOutputPort("reward"), "reward");
  return std::shared_ptr<const Diagram>(b.Build());
}

void PendulumEnvironment::SetInitialConditions(Context* context, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double theta = std::numbers::pi * (2.0 * nn::UniformUnit(rng) - 1.0);
  const double theta_dot = 2.0 * nn::UniformUnit(rng) - 1.0;
  Eigen::Vector2d x(theta, theta_dot);
  diagram().GetMutableSubsystemContext(FindPendulum(diagram()), context).SetDiscreteState(x);
}

}  // namespace safedock::rl
