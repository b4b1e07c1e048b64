#include "safedock/diagrams/simulator.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "safedock/systems/framework/leaf_system.h"
#include "safedock/systems/framework/recoverable_evaluation_error.h"
#include "tests/support/mass_spring_damper.h"

namespace safedock {
namespace {

constexpr double kM = 1.5, kK = 6.0, kC = 0.3, kX0 = 0.8, kV0 = -0.4;

double MsdError(SimulatorConfig config, double t_final) {
  test::MassSpringDamper msd(kM, kK, kC);
  Simulator sim(msd, nullptr, config);
  sim.get_mutable_context().SetContinuousState(Eigen::Vector2d(kX0, kV0));
  msd.get_input_port(0).FixValue(&sim.get_mutable_context(), Eigen::VectorXd::Zero(1));
  double worst = 0.0;
  for (double t = 0.5; t <= t_final + 1e-12; t += 0.5) {
    sim.AdvanceTo(t);
    const double exact = test::MassSpringDamperPosition(kM, kK, kC, kX0, kV0, t);
    worst = std::max(worst, std::abs(sim.get_context().get_continuous_state_vector()[0] - exact));
  }
  return worst;
}

TEST_CASE("Every integrator matches the mass-spring-damper's analytic solution within its tolerance") {
  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams, IntegratorScheme::kArkodeErk}) {
    for (double rtol : {1e-6, 1e-9}) {
      SimulatorConfig config;
      config.integrator = scheme;
      config.rtol = rtol;
      config.atol = rtol * 1e-2;
      const double error = MsdError(config, 10.0);
      INFO(to_string(scheme) << " rtol " << rtol << " max error " << error);
      // Global error of a local-error-controlled method over ~4 periods: a modest
      // multiple of the tolerance times the amplitude (0.8).
      CHECK(error < 100.0 * rtol);
    }
  }
  SimulatorConfig rk4;
  rk4.integrator = IntegratorScheme::kRk4;
  rk4.fixed_step = 1e-3;
  // RK4's global error ~ C h^4; C for this oscillator is O(w^4 t) ~ 1e2.
  CHECK(MsdError(rk4, 10.0) < 1e-9);
}

TEST_CASE("RK4 converges with order four") {
  double previous = 0.0;
  for (double h : {0.04, 0.02, 0.01, 0.005}) {
    SimulatorConfig config;
    config.integrator = IntegratorScheme::kRk4;
    config.fixed_step = h;
    const double error = MsdError(config, 5.0);
    if (previous > 0.0) {
      const double order = std::log2(previous / error);
      INFO("h " << h << " error " << error << " observed order " << order);
      CHECK(order == Approx(4.0).margin(0.15));
    }
    previous = error;
  }
}

TEST_CASE("Statistics: steps match the monitor, derivative evaluations are counted") {
  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams, IntegratorScheme::kArkodeErk,
                      IntegratorScheme::kRk4, IntegratorScheme::kDopri5}) {
    test::MassSpringDamper msd(kM, kK, kC);
    SimulatorConfig config;
    config.integrator = scheme;
    config.fixed_step = 0.01;
    Simulator sim(msd, nullptr, config);
    sim.get_mutable_context().SetContinuousState(Eigen::Vector2d(kX0, kV0));
    msd.get_input_port(0).FixValue(&sim.get_mutable_context(), Eigen::VectorXd::Zero(1));
    long monitored = 0;
    sim.set_monitor([&](const Context&) { ++monitored; });
    sim.Initialize();
    monitored = 0;  // the initial publish is not a step
    sim.AdvanceTo(3.0);
    const SimulatorStatistics s = sim.get_statistics();
    INFO(to_string(scheme));
    CHECK(s.steps == monitored);
    CHECK(s.steps > 10);
    CHECK(s.derivative_evaluations >= s.steps);
    if (scheme == IntegratorScheme::kRk4) {
      CHECK(s.steps == 300);
      CHECK(s.derivative_evaluations == 4 * 300);
    }
  }
}

// x' = x^2 from x(0) = 1 blows up at t = 1.
struct BlowUp final : LeafSystem {
  BlowUp() : LeafSystem("blow_up") { DeclareContinuousState(Eigen::VectorXd::Ones(1)); }
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot[0] = c.get_continuous_state_vector()[0] * c.get_continuous_state_vector()[0];
  }
};

TEST_CASE("An integrator failure names the system, the time and the SUNDIALS flag") {
  BlowUp s;
  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kArkodeErk}) {
    SimulatorConfig config;
    config.integrator = scheme;
    Simulator sim(s, nullptr, config);
    try {
      sim.AdvanceTo(2.0);
      FAIL("integrating through a blow-up succeeded");
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      INFO(m);
      CHECK_THAT(m, Catch::Contains("blow_up"));
      CHECK_THAT(m, Catch::Contains("t = "));
      // Either the method gives up (a flag) or a derivative overflows first.
      CHECK((m.find("flag") != std::string::npos || m.find("non-finite") != std::string::npos));
    }
  }
}

struct NanAt final : LeafSystem {
  NanAt() : LeafSystem("nan_at_one") { DeclareContinuousState(1); }
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot[0] = c.get_time() >= 1.0 ? std::nan("") : 1.0;
  }
};

TEST_CASE("A non-finite derivative is an error with the block and the time") {
  NanAt s;
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kRk4;
  config.fixed_step = 0.25;
  Simulator sim(s, nullptr, config);
  CHECK_THROWS_WITH(sim.AdvanceTo(2.0), Catch::Contains("system 'nan_at_one' produced a non-finite time derivative") &&
                                            Catch::Contains("t = 1"));
  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams, IntegratorScheme::kArkodeErk}) {
    config.integrator = scheme;
    Simulator adaptive(s, nullptr, config);
    CHECK_THROWS_WITH(adaptive.AdvanceTo(2.0), Catch::Contains("'nan_at_one' produced a non-finite time derivative"));
  }
}

// x' = 1, defined for x < 1 only: beyond it the block says so with a typed payload.
struct Domain final : LeafSystem {
  Domain() : LeafSystem("domain") { DeclareContinuousState(1); }
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    const double x = c.get_continuous_state_vector()[0];
    if (x >= 1.0) {
      throw RecoverableEvaluationError("domain: x = " + std::to_string(x) + " >= 1",
                                       std::make_shared<const Value<double>>(x));
    }
    xdot[0] = 1.0;
  }
};

TEST_CASE("TryAdvanceTo returns an unrecovered evaluation error and a method failure as values") {
  Domain s;
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kRk4;
  config.fixed_step = 0.3;  // steps land at 0.3, 0.6, 0.9: the next stages evaluate x >= 1
  {
    Simulator sim(s, nullptr, config);
    CHECK_THROWS_AS(sim.AdvanceTo(2.0), RecoverableEvaluationError);  // AdvanceTo: an error, as before
  }
  Simulator sim(s, nullptr, config);
  const SimulatorStatus status = sim.TryAdvanceTo(2.0);
  REQUIRE(status.failed());
  CHECK_FALSE(status.method_failed);
  CHECK(status.time >= 0.9);  // where the method stood (a stage of the failed step)
  CHECK(status.time < 1.2);
  CHECK(status.system_path == "domain");
  CHECK_THAT(status.message, Catch::Contains("domain: x = "));
  REQUIRE(status.maybe_get_payload<double>() != nullptr);
  CHECK(*status.maybe_get_payload<double>() >= 1.0);
  CHECK_THROWS_AS(std::rethrow_exception(status.error), RecoverableEvaluationError);
  CHECK_THAT(FormatSimulatorStatus(status), Catch::StartsWith("failed at t = "));
  // An adaptive method retries shorter at the domain's end, down to min_step: then the
  // block's error comes back, with its payload, the method's verdict appended.
  SimulatorConfig adaptive;
  adaptive.integrator = IntegratorScheme::kDopri5;
  adaptive.min_step = 1e-6;
  Simulator retried(s, nullptr, adaptive);
  const SimulatorStatus at_edge = retried.TryAdvanceTo(2.0);
  REQUIRE(at_edge.failed());
  CHECK_FALSE(at_edge.method_failed);
  REQUIRE(at_edge.maybe_get_payload<double>() != nullptr);
  CHECK_THAT(at_edge.message, Catch::Contains("min_step"));
  // A method that gives up on its own (tolerances no step above min_step meets) is a
  // method failure, flagged so, without payload.
  test::MassSpringDamper msd(kM, kK, kC);
  adaptive.rtol = 1e-14;
  adaptive.atol = 1e-16;
  adaptive.min_step = 0.01;
  Simulator gives_up(msd, nullptr, adaptive);
  gives_up.get_mutable_context().SetContinuousState(Eigen::Vector2d(kX0, kV0));
  msd.get_input_port(0).FixValue(&gives_up.get_mutable_context(), Eigen::VectorXd::Zero(1));
  const SimulatorStatus gave_up = gives_up.TryAdvanceTo(2.0);
  REQUIRE(gave_up.failed());
  CHECK(gave_up.method_failed);
  CHECK(gave_up.payload == nullptr);
  CHECK_THROWS_AS(std::rethrow_exception(gave_up.error), IntegrationFailure);
  // Other errors propagate.
  struct Broken final : LeafSystem {
    Broken() : LeafSystem("broken") { DeclareContinuousState(1); }
    void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
      if (c.get_time() > 0.5) throw std::logic_error("broken: a bug, not a domain");
      xdot[0] = 1.0;
    }
  } broken;
  Simulator other(broken, nullptr, config);
  CHECK_THROWS_WITH(other.TryAdvanceTo(2.0), Catch::Contains("a bug, not a domain"));
}

TEST_CASE("Bad configurations and times are refused") {
  test::MassSpringDamper msd(kM, kK, kC);
  SimulatorConfig config;
  config.rtol = 0.0;
  CHECK_THROWS_WITH(Simulator(msd, nullptr, config), Catch::Contains("rtol"));
  CHECK_THROWS_WITH(ParseIntegratorScheme("euler"), Catch::Contains("cvode-bdf, cvode-adams, arkode-erk, rk4"));
  CHECK(ParseIntegratorScheme("arkode-erk") == IntegratorScheme::kArkodeErk);
  Simulator sim(msd);
  msd.get_input_port(0).FixValue(&sim.get_mutable_context(), Eigen::VectorXd::Zero(1));
  sim.AdvanceTo(1.0);
  CHECK_THROWS_WITH(sim.AdvanceTo(0.5), Catch::Contains("before the current time"));
}

}  // namespace
}  // namespace safedock
