#pragma once
/// @file
/// DiagramEnvironment: an Environment over any diagram, one Context per instance.

#include <cstdint>
#include <exception>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/simulator_config.h"
#include "safedock/learning/environments/environment.h"

namespace safedock {
class Simulator;
struct SimulatorStatus;
}

namespace safedock::rl {

/// When the reward port is read in a step.
enum class RewardTiming {
  kAfterStep,   ///< at t_{k+1}, after the step (a reward of the state reached)
  kBeforeStep,  ///< at t_k with the new action applied (a reward of the state left and the action)
};

/// Which ports of the diagram the environment uses, and the step and episode lengths.
struct DiagramEnvironmentConfig {
  std::string action_port = "action";            ///< exported input: the (scaled) action, held over a step
  std::string observation_port = "observation";  ///< exported output, read after every step and at reset
  std::string reward_port = "reward";            ///< exported output (size 1), read as reward_timing says
  RewardTiming reward_timing = RewardTiming::kAfterStep;
  /// Optional exported output (size 1), e.g. an Integrator's running integral: its
  /// increment over the step, value(t_{k+1}) - value(t_k), is added to the reward.
  std::string running_reward_port;
  /// Delta h [s], > 0: step k advances the diagram to t = Delta h + k Delta h (the
  /// exact time of a periodic event with offset and period Delta h).
  double step_period = 1.0;
  double horizon = 60.0;     ///< episode length T [s], >= step_period: the step reaching T ends the episode
  /// The time limit terminates (a finite-horizon task whose observation includes the
  /// time) rather than truncates (a cut-off of an unbounded task: bootstrap).
  bool horizon_is_terminal = false;
  /// The normalised action a in [-1, 1]^d drives the action port with
  /// lower + (a + 1) / 2 (upper - lower) (units of that port); lower < upper.
  Eigen::VectorXd action_lower;
  Eigen::VectorXd action_upper;
  SimulatorConfig integrator;  ///< method and tolerances of the Simulator
};

/// An Environment that owns one Context and Simulator of a shared, immutable diagram:
/// several instances over one diagram can be stepped on different threads.
///
/// Reset(seed): a default context at t = 0, SetInitialConditions(context, seed), the
/// observation port. Step(a): the scaled action is fixed on the action port,
/// AdvanceStep() advances by step_period and gives the reward (by default the reward
/// port plus the running reward's increment), and the episode ends at the horizon,
/// or earlier where AdvanceStep() says so (by default at a termination status, e.g.
/// a witness's). Exceptions are errors and propagate.
class DiagramEnvironment : public Environment {
 public:
  /// Over `diagram` (not null, shared, never modified) with `config`. Throws
  /// std::invalid_argument naming the diagram and port for a missing port, a size
  /// mismatch or invalid bounds, periods or horizon.
  DiagramEnvironment(std::shared_ptr<const Diagram> diagram, DiagramEnvironmentConfig config);
  ~DiagramEnvironment() override;

  int observation_size() const override { return observation_size_; }
  int action_size() const override { return action_size_; }
  void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override;
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> observation) override;

  /// The diagram.
  const Diagram& diagram() const { return *diagram_; }
  /// The configuration.
  const DiagramEnvironmentConfig& config() const { return config_; }
  /// The current episode's context (after Reset). Throws std::logic_error before.
  const Context& context() const;
  /// Time of the current episode [s] (0 before Reset).
  double time() const;
  /// Steps taken in the current episode.
  int steps() const { return steps_; }
  /// Sum of the current episode's rewards.
  double episode_return() const { return episode_return_; }
  /// Whether the current episode is over.
  bool done() const { return done_; }
  /// The action-port value `normalized` maps to (clipped to [-1, 1] first).
  void ScaleAction(const Eigen::Ref<const Eigen::VectorXd>& normalized, Eigen::Ref<Eigen::VectorXd> scaled) const;

 protected:
  /// Writes the episode's initial conditions into `context` (a default context at
  /// t = 0) from `seed`. Default: nothing (the diagram's defaults).
  virtual void SetInitialConditions(Context* context, std::uint64_t seed);
  /// What advancing one step gave: its reward and whether it ended the episode.
  struct StepAdvance {
    double reward = 0.0;
    bool terminated = false;  ///< the episode ends here (before the horizon, or at it)
  };
  /// Advances `simulator` through step `k` (to t_{k+1} = step_period + k
  /// step_period), the action already fixed on the action port. Default: AdvanceTo();
  /// a termination status ends the episode; the reward is read as reward_timing
  /// says (plus the running reward's increment) before and after the step, or at
  /// the termination. Exceptions are errors. A subclass with a driver of its own
  /// (DockingEnvironment) overrides it.
  virtual StepAdvance AdvanceStep(Simulator* simulator, int k);

 private:
  // The step's reward at `c` (after it), given the one read before it and the
  // running reward at its start.
  double StepReward(const Context& c, double reward_before, double running_before) const;

  std::shared_ptr<const Diagram> diagram_;
  DiagramEnvironmentConfig config_;
  int action_index_ = -1;
  int observation_index_ = -1;
  int reward_index_ = -1;
  int running_reward_index_ = -1;
  int observation_size_ = 0;
  int action_size_ = 0;
  std::unique_ptr<Simulator> simulator_;
  Eigen::VectorXd scaled_action_;
  int steps_ = 0;
  int max_steps_ = 0;
  double episode_return_ = 0.0;
  bool done_ = true;
};

}  // namespace safedock::rl
