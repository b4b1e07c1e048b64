#include "safedock/learning/envs/pendulum_environment.h"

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

PpoTrainerConfig ZooPendulumConfig(std::uint64_t seed) {
  PpoTrainerConfig c;
  c.gamma = 0.9;
  c.lambda = 0.95;
  c.model.hidden = {64, 64};
  c.update.num_epochs = 10;
  c.update.minibatch_size = 256;
  c.update.learning_rate = 1e-3;
  c.update.loss.clip_param = 0.2;
  c.update.loss.kl_coeff = 0.0;
  c.update.loss.vf_clip_param = 1e9;
  c.update.max_grad_norm = 0.5;
  c.seed = seed;
  return c;
}

}  // namespace safedock::rl
