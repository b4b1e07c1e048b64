#pragma once
/// @file
/// PendulumEnvironment: Gymnasium's Pendulum-v1 task over a GymPendulum diagram.

#include <cstdint>
#include <memory>

#include "safedock/learning/environments/diagram_environment.h"
#include "safedock/systems/pendulum/gym_pendulum.h"

namespace safedock::rl {

/// Pendulum-v1 as Gymnasium defines the episode: theta ~ U(-pi, pi), theta_dot ~
/// U(-1, 1) at reset (from the seed, nn::UniformUnit draws), one step = dt (0.05 s)
/// with the torque held, reward -(theta^2 + 0.1 theta_dot^2 + 0.001 u^2) of the
/// state left and the torque applied, 200 steps then truncation (a time limit: the
/// learner bootstraps). Observation (cos theta, sin theta, theta_dot); the action in
/// [-1, 1] is the torque / max_torque.
class PendulumEnvironment final : public DiagramEnvironment {
 public:
  /// Over `diagram` (from MakeDiagram, shared by all instances).
  explicit PendulumEnvironment(std::shared_ptr<const Diagram> diagram);
  /// The diagram: a GymPendulum (updates at k dt, k >= 1) with input "action" and
  /// outputs "observation" and "reward" exported.
  static std::shared_ptr<const Diagram> MakeDiagram(const GymPendulumParameters& parameters = {});
  /// Steps per episode (Gymnasium's TimeLimit).
  static constexpr int kEpisodeSteps = 200;

 private:
  void SetInitialConditions(Context* context, std::uint64_t seed) override;
};


}  // namespace safedock::rl
