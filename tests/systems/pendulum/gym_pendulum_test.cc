#include "safedock/systems/pendulum/gym_pendulum.h"

#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"

namespace safedock {
namespace {

TEST_CASE("GymPendulum steps as Gymnasium's Pendulum-v1 does") {
  GymPendulum p;
  Simulator sim(p);
  Context& c = sim.get_mutable_context();
  c.SetDiscreteState(Eigen::Vector2d(0.5, -1.0));
  p.get_input_port(0).FixValue(&c, Eigen::VectorXd::Constant(1, 3.0));  // clipped to 2
  // The reward of the step from (0.5, -1) with u = 2, by hand.
  CHECK(p.GetOutputPort("reward").Eval(c)[0] == Approx(-(0.25 + 0.1 + 0.004)).epsilon(1e-15));
  sim.AdvanceTo(0.01);  // the update at t = 0
  const double theta_dot = -1.0 + (3.0 * 10.0 / 2.0 * std::sin(0.5) + 3.0 * 2.0) * 0.05;
  const auto x = sim.get_context().get_discrete_state_vector();
  CHECK(x[1] == Approx(theta_dot).epsilon(1e-15));
  CHECK(x[0] == Approx(0.5 + theta_dot * 0.05).epsilon(1e-15));
  const auto obs = p.GetOutputPort("observation").Eval(sim.get_context());
  CHECK(obs[0] == Approx(std::cos(x[0])));
  CHECK(obs[2] == x[1]);
  // 200 steps are 10 s; the speed never exceeds 8 rad/s.
  c.SetDiscreteState(Eigen::Vector2d(3.0, 7.9));
  for (int k = 0; k < 200; ++k) {
    sim.AdvanceTo(0.01 + 0.05 * (k + 1));
    CHECK(std::abs(sim.get_context().get_discrete_state_vector()[1]) <= 8.0);
  }
}

TEST_CASE("Angles wrap to [-pi, pi) as in Gymnasium's angle_normalize") {
  constexpr double pi = std::numbers::pi;
  CHECK(GymPendulum::WrapAngle(0.0) == 0.0);
  CHECK(GymPendulum::WrapAngle(pi) == Approx(-pi));
  CHECK(GymPendulum::WrapAngle(3 * pi + 0.25) == Approx(-pi + 0.25));
  CHECK(GymPendulum::WrapAngle(-0.5) == Approx(-0.5));
  CHECK(GymPendulum::WrapAngle(-7.0) == Approx(-7.0 + 2 * pi));
}

}  // namespace
}  // namespace safedock
