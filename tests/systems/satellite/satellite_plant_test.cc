// SatellitePlant as a block, simulated by the framework: conservation laws hold to
// the integrator's precision.
#include "safedock/systems/satellite/satellite_plant.h"

#include <random>

#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"

namespace safedock {
namespace {

Eigen::Matrix<double, 18, 1> MovingState() {
  Eigen::Matrix<double, 18, 1> s;
  s << 0.5, -0.2, 0.1, 0.1, -0.2, 0.3, 0.4, -0.6, 0.8,  // q
      0.05, -0.02, 0.01, 0.02, -0.01, 0.03, 0.1, -0.05, 0.08;  // qdot
  return s;
}

TEST_CASE("SatellitePlant has the documented ports and computes qddot from the dynamics") {
  SatellitePlant plant;
  CHECK(plant.GetInputPort("u").size() == 9);
  CHECK(plant.GetOutputPort("state").size() == 18);
  CHECK(plant.GetOutputPort("y").size() == 9);
  CHECK(plant.GetOutputPort("y_dot").size() == 9);
  CHECK(plant.num_continuous_states() == 18);
  for (int o = 0; o < 3; ++o) CHECK_FALSE(plant.HasDirectFeedthrough(0, o));
  auto context = plant.CreateDefaultContext();
  const Eigen::Matrix<double, 18, 1> s = MovingState();
  context->SetContinuousState(s);
  Vector9d u;
  u << 1, -2, 3, 0.4, -0.5, 0.6, 0.07, -0.08, 0.09;
  plant.get_input_port(0).FixValue(context.get(), u);
  Eigen::VectorXd xdot(18);
  plant.CalcTimeDerivatives(*context, xdot);
  CHECK(xdot.head<9>() == s.tail<9>());
  CHECK(xdot.tail<9>() == plant.dynamics().Acceleration(s.head<9>(), s.tail<9>(), u));
  CHECK(xdot.tail<3>() == u.tail<3>());  // the joints follow the commanded accelerations
  CHECK(plant.get_output_port(1).Eval(*context) == s.head<9>());
  CHECK(plant.get_output_port(2).Eval(*context) == s.tail<9>());
}

TEST_CASE("With no body force or torque, 20 s of random arm accelerations conserve both momenta to 1e-8") {
  SatellitePlant plant;
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kCvodeBdf;
  config.rtol = 1e-12;
  config.atol = 1e-12;
  Simulator sim(plant, nullptr, config);
  Context& context = sim.get_mutable_context();
  const Eigen::Matrix<double, 18, 1> s0 = MovingState();
  context.SetContinuousState(s0);
  const SatelliteDynamics& d = plant.dynamics();
  const Eigen::Vector3d p0 = d.LinearMomentum(s0.head<9>(), s0.tail<9>());
  const Eigen::Vector3d l0 = d.AngularMomentum(s0.head<9>(), s0.tail<9>());
  REQUIRE(p0.norm() > 1.0);
  REQUIRE(l0.norm() > 1.0);
  const Eigen::Vector3d com0 = d.CenterOfMass(s0.head<9>());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> accel(-0.15, 0.15);
  double worst_p = 0.0, worst_l = 0.0, worst_com = 0.0;
  for (int k = 1; k <= 40; ++k) {
    Vector9d u = Vector9d::Zero();
    for (int j = 6; j < 9; ++j) u[j] = accel(rng);
    plant.get_input_port(0).FixValue(&context, u);
    sim.AdvanceTo(0.5 * k);
    const auto s = sim.get_context().get_continuous_state_vector();
    const Vector9d q = s.head<9>(), qdot = s.tail<9>();
    worst_p = std::max(worst_p, (d.LinearMomentum(q, qdot) - p0).norm() / p0.norm());
    worst_l = std::max(worst_l, (d.AngularMomentum(q, qdot) - l0).norm() / l0.norm());
    // The system's centre of mass moves at constant velocity p0 / m.
    const Eigen::Vector3d com_expected = com0 + p0 / d.TotalMass() * sim.get_context().get_time();
    worst_com = std::max(worst_com, (d.CenterOfMass(q) - com_expected).norm());
  }
  INFO("relative drift: linear " << worst_p << ", angular " << worst_l << "; CoM error " << worst_com << " m");
  CHECK(worst_p < 1e-8);
  CHECK(worst_l < 1e-8);
  CHECK(worst_com < 1e-8);
  // The arm really moved the body: its attitude changed.
  CHECK((sim.get_context().get_continuous_state_vector().segment<3>(3) - s0.segment<3>(3)).norm() > 1e-2);
}

TEST_CASE("With u = 0 and the arm locked, the kinetic energy stays constant") {
  SatellitePlant plant;
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kCvodeAdams;
  config.rtol = 1e-12;
  config.atol = 1e-12;
  Simulator sim(plant, nullptr, config);
  Eigen::Matrix<double, 18, 1> s0 = MovingState();
  s0.tail<3>().setZero();  // q2dot = 0: one rigid body
  sim.get_mutable_context().SetContinuousState(s0);
  plant.get_input_port(0).FixValue(&sim.get_mutable_context(), Vector9d::Zero());
  const double e0 = plant.dynamics().KineticEnergy(s0.head<9>(), s0.tail<9>());
  double worst = 0.0;
  for (double t = 1.0; t <= 20.0; t += 1.0) {
    sim.AdvanceTo(t);
    const auto s = sim.get_context().get_continuous_state_vector();
    worst = std::max(worst, std::abs(plant.dynamics().KineticEnergy(s.head<9>(), s.tail<9>()) - e0) / e0);
  }
  INFO("relative energy drift " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE("Bad plant parameters are refused with the field's name") {
  SatelliteParameters p;
  p.link1_mass = 0.0;
  CHECK_THROWS_WITH(SatellitePlant(p), Catch::Contains("link1_mass"));
}

}  // namespace
}  // namespace safedock
