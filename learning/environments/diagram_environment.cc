#include "safedock/learning/environments/diagram_environment.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "safedock/diagrams/simulator.h"

namespace safedock::rl {

namespace {

std::string Where(const Diagram& diagram) { return "DiagramEnvironment over '" + diagram.get_name() + "'"; }

int FindOutput(const Diagram& diagram, const std::string& name, const char* role, int size) {
  if (!diagram.HasOutputPort(name)) {
    throw std::invalid_argument(Where(diagram) + ": the " + role + " port '" + name +
                                "' is not an exported output of the diagram");
  }
  const OutputPort& port = diagram.GetOutputPort(name);
  if (size > 0 && port.size() != size) {
    throw std::invalid_argument(Where(diagram) + ": the " + role + " port '" + name + "' has size " +
                                std::to_string(port.size()) + ", expected " + std::to_string(size));
  }
  return port.get_index();
}

void RequireFinite(const Eigen::Ref<const Eigen::VectorXd>& v, const Diagram& diagram, const std::string& port,
                   double t) {
  if (v.allFinite()) return;
  std::ostringstream os;
  os << Where(diagram) << ": output '" << port << "' is not finite at t = " << t << " s: [" << v.transpose() << "]";
  throw std::runtime_error(os.str());
}

}  // namespace

DiagramEnvironment::DiagramEnvironment(std::shared_ptr<const Diagram> diagram, DiagramEnvironmentConfig config)
    : diagram_(std::move(diagram)), config_(std::move(config)) {
  if (!diagram_) throw std::invalid_argument("DiagramEnvironment: the diagram is null");
  const Diagram& d = *diagram_;
  if (!d.HasInputPort(config_.action_port)) {
    throw std::invalid_argument(Where(d) + ": the action port '" + config_.action_port +
                                "' is not an exported input of the diagram");
  }
  const InputPort& action = d.GetInputPort(config_.action_port);
  action_index_ = action.get_index();
  action_size_ = action.size();
  for (int i = 0; i < d.num_input_ports(); ++i) {
    if (i != action_index_) {
      throw std::invalid_argument(Where(d) + ": exported input '" + d.get_input_port(i).get_name() +
                                  "' would be left unconnected (only the action port may be exported)");
    }
  }
  observation_index_ = FindOutput(d, config_.observation_port, "observation", 0);
  observation_size_ = d.get_output_port(observation_index_).size();
  reward_index_ = FindOutput(d, config_.reward_port, "reward", 1);
  if (!config_.running_reward_port.empty()) {
    running_reward_index_ = FindOutput(d, config_.running_reward_port, "running reward", 1);
  }
  if (!(config_.step_period > 0.0) || !std::isfinite(config_.step_period)) {
    throw std::invalid_argument(Where(d) + ": step_period must be finite and > 0, got " +
                                std::to_string(config_.step_period));
  }
  const double ratio = config_.horizon / config_.step_period;
  if (!std::isfinite(ratio) || ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw std::invalid_argument(Where(d) + ": horizon (" + std::to_string(config_.horizon) +
                                " s) must be a positive whole number of step periods (" +
                                std::to_string(config_.step_period) + " s)");
  }
  max_steps_ = static_cast<int>(std::round(ratio));
  if (config_.action_lower.size() != action_size_ || config_.action_upper.size() != action_size_) {
    throw std::invalid_argument(Where(d) + ": action bounds must have " + std::to_string(action_size_) +
                                " entries (the size of port '" + config_.action_port + "'), got " +
                                std::to_string(config_.action_lower.size()) + " and " +
                                std::to_string(config_.action_upper.size()));
  }
  for (int i = 0; i < action_size_; ++i) {
    if (!(config_.action_lower[i] < config_.action_upper[i]) || !std::isfinite(config_.action_lower[i]) ||
        !std::isfinite(config_.action_upper[i])) {
      throw std::invalid_argument(Where(d) + ": action bound " + std::to_string(i) + " must satisfy lower < upper, got [" +
                                  std::to_string(config_.action_lower[i]) + ", " +
                                  std::to_string(config_.action_upper[i]) + "]");
    }
  }
  scaled_action_ = Eigen::VectorXd::Zero(action_size_);
}

DiagramEnvironment::~DiagramEnvironment() = default;

const Context& DiagramEnvironment::context() const {
  if (!simulator_) throw std::logic_error(Where(*diagram_) + ": no episode yet (call Reset)");
  return simulator_->get_context();
}

double DiagramEnvironment::time() const { return simulator_ ? simulator_->get_context().get_time() : 0.0; }

void DiagramEnvironment::ScaleAction(const Eigen::Ref<const Eigen::VectorXd>& normalized,
                                     Eigen::Ref<Eigen::VectorXd> scaled) const {
  if (normalized.size() != action_size_ || scaled.size() != action_size_) {
    throw std::invalid_argument(Where(*diagram_) + ": action must have " + std::to_string(action_size_) +
                                " entries, got " + std::to_string(normalized.size()));
  }
  for (int i = 0; i < action_size_; ++i) {
    const double a = normalized[i];
    if (std::isnan(a)) {
      throw std::invalid_argument(Where(*diagram_) + ": action entry " + std::to_string(i) + " is NaN");
    }
    const double c = a < -1.0 ? -1.0 : (a > 1.0 ? 1.0 : a);
    scaled[i] = config_.action_lower[i] + 0.5 * (c + 1.0) * (config_.action_upper[i] - config_.action_lower[i]);
  }
}

void DiagramEnvironment::SetInitialConditions(Context*, std::uint64_t) {}

double DiagramEnvironment::StepReward(const Context& c, double reward_before, double running_before) const {
  double reward = reward_before;
  if (config_.reward_timing == RewardTiming::kAfterStep) reward = diagram_->get_output_port(reward_index_).Eval(c)[0];
  if (running_reward_index_ >= 0) {
    reward += diagram_->get_output_port(running_reward_index_).Eval(c)[0] - running_before;
  }
  return reward;
}

DiagramEnvironment::StepAdvance DiagramEnvironment::AdvanceStep(Simulator* simulator, int k) {
  const Context& before = simulator->get_context();
  double running_before = 0.0;
  if (running_reward_index_ >= 0) running_before = diagram_->get_output_port(running_reward_index_).Eval(before)[0];
  double reward_before = 0.0;
  if (config_.reward_timing == RewardTiming::kBeforeStep) {
    reward_before = diagram_->get_output_port(reward_index_).Eval(before)[0];
  }
  // Written as a periodic event's time offset + k period with offset = period, so a
  // block updating every step period from t = step_period fires exactly at step ends.
  const double t_next = config_.step_period + static_cast<double>(k) * config_.step_period;
  const SimulatorStatus status = simulator->AdvanceTo(t_next);
  StepAdvance advance;
  advance.reward = StepReward(simulator->get_context(), reward_before, running_before);
  advance.terminated = status.terminated();
  return advance;
}

void DiagramEnvironment::Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) {
  if (observation.size() != observation_size_) {
    throw std::invalid_argument(Where(*diagram_) + ": observation buffer has " + std::to_string(observation.size()) +
                                " entries, expected " + std::to_string(observation_size_));
  }
  auto context = diagram_->CreateDefaultContext();
  context->SetTime(0.0);
  context->FixInputPort(action_index_, Eigen::VectorXd::Zero(action_size_));
  SetInitialConditions(context.get(), seed);
  simulator_ = std::make_unique<Simulator>(*diagram_, std::move(context), config_.integrator);
  steps_ = 0;
  episode_return_ = 0.0;
  done_ = false;
  const Context& c = simulator_->get_context();
  observation = diagram_->get_output_port(observation_index_).Eval(c);
  RequireFinite(observation, *diagram_, config_.observation_port, c.get_time());
}

StepResult DiagramEnvironment::Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                                    Eigen::Ref<Eigen::VectorXd> observation) {
  if (!simulator_) throw std::logic_error(Where(*diagram_) + ": Step before Reset");
  if (done_) throw std::logic_error(Where(*diagram_) + ": Step after the episode ended (call Reset)");
  if (observation.size() != observation_size_) {
    throw std::invalid_argument(Where(*diagram_) + ": observation buffer has " + std::to_string(observation.size()) +
                                " entries, expected " + std::to_string(observation_size_));
  }
  ScaleAction(action, scaled_action_);
  simulator_->get_mutable_context().FixInputPort(action_index_, scaled_action_);
  const StepAdvance advance = AdvanceStep(simulator_.get(), steps_);
  ++steps_;
  StepResult result;
  result.reward = advance.reward;
  result.terminated = advance.terminated;
  if (!result.terminated && steps_ >= max_steps_) {
    if (config_.horizon_is_terminal) {
      result.terminated = true;
    } else {
      result.truncated = true;
    }
  }
  const Context& c = simulator_->get_context();
  if (!std::isfinite(result.reward)) {
    throw std::runtime_error(Where(*diagram_) + ": reward is not finite at t = " + std::to_string(c.get_time()) +
                             " s (port '" + config_.reward_port + "')");
  }
  observation = diagram_->get_output_port(observation_index_).Eval(c);
  RequireFinite(observation, *diagram_, config_.observation_port, c.get_time());
  episode_return_ += result.reward;
  done_ = result.done();
  return result;
}

}  // namespace safedock::rl
