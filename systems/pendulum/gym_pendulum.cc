#include "safedock/systems/pendulum/gym_pendulum.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace safedock {

double GymPendulum::WrapAngle(double theta) {
  constexpr double pi = std::numbers::pi;
  return std::fmod(std::fmod(theta + pi, 2.0 * pi) + 2.0 * pi, 2.0 * pi) - pi;
}

GymPendulum::GymPendulum(const GymPendulumParameters& parameters, std::string name, double first_update)
    : LeafSystem(std::move(name)), p_(parameters) {
  for (double v : {p_.g, p_.m, p_.l, p_.dt, p_.max_speed, p_.max_torque}) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument("GymPendulum: every parameter must be > 0");
  }
  if (!(first_update >= 0.0) || !std::isfinite(first_update)) {
    throw std::invalid_argument("GymPendulum: first_update must be finite and >= 0, got " + std::to_string(first_update));
  }
  DeclareVectorInputPort("u", 1);
  DeclareDiscreteState(2);
  DeclarePeriodicDiscreteUpdateEvent(p_.dt, first_update, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> next) {
    const auto x = c.get_discrete_state_vector();
    const double u = ClippedInput(c);
    const double theta_dot = std::clamp(
        x[1] + (3.0 * p_.g / (2.0 * p_.l) * std::sin(x[0]) + 3.0 / (p_.m * p_.l * p_.l) * u) * p_.dt, -p_.max_speed,
        p_.max_speed);
    next << x[0] + theta_dot * p_.dt, theta_dot;
  });
  DeclareVectorOutputPort(
      "observation", 3,
      [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
        const auto x = c.get_discrete_state_vector();
        y << std::cos(x[0]), std::sin(x[0]), x[1];
      },
      OutputDependencies::None());
  DeclareVectorOutputPort("reward", 1, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> r) {
    const auto x = c.get_discrete_state_vector();
    const double th = WrapAngle(x[0]), u = ClippedInput(c);
    r[0] = -(th * th + 0.1 * x[1] * x[1] + 0.001 * u * u);
  });
}

double GymPendulum::ClippedInput(const Context& context) const {
  return std::clamp(get_input_port(0).Eval(context)[0], -p_.max_torque, p_.max_torque);
}

}  // namespace safedock
