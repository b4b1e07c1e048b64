#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/framework/leaf_system.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/vector_log_sink.h"
#include "safedock/systems/primitives/zero_order_hold.h"

namespace safedock {
namespace {

const std::vector<IntegratorScheme> kAllSchemes = {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams,
                                                   IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4,
                                                   IntegratorScheme::kDopri5};

SimulatorConfig Tight(IntegratorScheme scheme) {
  SimulatorConfig c;
  c.integrator = scheme;
  c.rtol = 1e-10;
  c.atol = 1e-12;
  c.fixed_step = 1e-3;
  return c;
}

// A clock x' = 1 that records, at each periodic event, the context's time and x.
struct EventClock final : LeafSystem {
  EventClock(double period, double offset) : LeafSystem("clock") {
    DeclareContinuousState(1);
    DeclareDiscreteState(1);
    record_ = DeclareAbstractState(std::vector<Eigen::Vector2d>{});
    DeclarePeriodicUnrestrictedUpdateEvent(period, offset, [this](Context* c) {
      c->get_mutable_abstract_state<std::vector<Eigen::Vector2d>>(record_).emplace_back(
          c->get_time(), c->get_continuous_state_vector()[0]);
    });
    DeclarePeriodicDiscreteUpdateEvent(period, offset, [](const Context& c, Eigen::Ref<Eigen::VectorXd> next) {
      next[0] = c.get_discrete_state_vector()[0] + 1.0;
    });
  }
  void DoCalcTimeDerivatives(const Context&, Eigen::Ref<Eigen::VectorXd> xdot) const override { xdot[0] = 1.0; }
  int record_;
};

TEST_CASE("Periodic events fire exactly at offset + k * period, with the integrator stopped there") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    const double period = 0.1, offset = 0.05;
    EventClock clock(period, offset);
    Simulator sim(clock, nullptr, Tight(scheme));
    long monitored = 0;
    sim.set_monitor([&](const Context&) { ++monitored; });
    sim.Initialize();
    monitored = 0;
    // Several calls, so that stop times are set anew after each return.
    for (double t : {0.33, 0.5, 1.0, 2.0}) sim.AdvanceTo(t);
    const auto& record = sim.get_context().get_abstract_state<std::vector<Eigen::Vector2d>>(clock.record_);
    // Events at 0.05, 0.15, ..., 1.95: twenty of them (none at t = 2 yet).
    REQUIRE(record.size() == 20);
    for (size_t k = 0; k < record.size(); ++k) {
      CHECK(record[k][0] == offset + static_cast<double>(k) * period);  // exactly
      CHECK(record[k][1] == Approx(record[k][0]).margin(1e-9));        // x = t there
    }
    CHECK(sim.get_context().get_discrete_state_vector()[0] == 20.0);
    const SimulatorStatistics s = sim.get_statistics();
    // Counters survive the 20 restarts (SUNDIALS zeroes its own on each re-init).
    CHECK(s.steps == monitored);
    CHECK(s.discrete_updates == 20);
    CHECK(s.unrestricted_updates == 20);
    CHECK(s.integrator_restarts == 20);
  }
}

TEST_CASE("Discrete updates at one instant all see the state from before the instant") {
  // Two holds sample each other: a swap, not a copy.
  DiagramBuilder b("swap");
  auto* a = b.AddSystem<ZeroOrderHold>(1.0, 1, 0.0, "a");
  auto* c = b.AddSystem<ZeroOrderHold>(1.0, 1, 0.0, "c");
  b.Connect(*a, *c);
  b.Connect(*c, *a);
  auto d = b.Build();
  Simulator sim(*d);
  d->GetMutableSubsystemContext(*a, &sim.get_mutable_context()).SetDiscreteState(Eigen::VectorXd::Constant(1, 1.0));
  d->GetMutableSubsystemContext(*c, &sim.get_mutable_context()).SetDiscreteState(Eigen::VectorXd::Constant(1, 2.0));
  sim.AdvanceTo(0.5);  // the update at t = 0
  CHECK(d->GetSubsystemContext(*a, sim.get_context()).get_discrete_state_vector()[0] == 2.0);
  CHECK(d->GetSubsystemContext(*c, sim.get_context()).get_discrete_state_vector()[0] == 1.0);
}

TEST_CASE("A zero-order hold outputs the last sample of its input") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    DiagramBuilder b("zoh");
    auto* one = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "one");
    auto* clock = b.AddSystem<Integrator>(1, "clock");  // output t
    auto* zoh = b.AddSystem<ZeroOrderHold>(0.25, 1, 0.0, "zoh");
    b.Connect(*one, *clock);
    b.Connect(*clock, *zoh);
    b.ExportOutput(zoh->get_output_port(0), "held");
    auto d = b.Build();
    Simulator sim(*d, nullptr, Tight(scheme));
    for (int i = 0; i < 30; ++i) {
      const double t = 0.07 + 0.1 * i;  // never near a sample time
      sim.AdvanceTo(t);
      const double expected = 0.25 * std::floor(t / 0.25);
      CHECK(d->get_output_port(0).Eval(sim.get_context())[0] == Approx(expected).margin(1e-9));
    }
  }
}

// A ball h'' = -g bouncing with restitution e; the witness h = 0 records the impact
// times. With `nudge`, the handler leaves the ball a hair below the floor, as an
// inexact root would, so that the crossing just handled is seen again at restart.
struct BouncingBall final : LeafSystem {
  BouncingBall(WitnessDirection direction, bool nudge) : LeafSystem("ball") {
    DeclareContinuousState(Eigen::Vector2d(kH0, 0.0));
    impacts_ = DeclareAbstractState(std::vector<double>{});
    DeclareWitnessFunction(
        "impact", direction, [](const Context& c) { return c.get_continuous_state_vector()[0]; },
        [this, nudge](Context* c) {
          auto x = c->get_mutable_continuous_state_vector();
          x[1] = -kE * x[1];
          if (nudge) x[0] = -1e-13;
          c->get_mutable_abstract_state<std::vector<double>>(impacts_).push_back(c->get_time());
        });
  }
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot << c.get_continuous_state_vector()[1], -kG;
  }
  static constexpr double kH0 = 1.0, kG = 9.81, kE = 0.8;
  int impacts_;
};

std::vector<double> AnalyticImpacts(int count) {
  std::vector<double> t;
  const double t1 = std::sqrt(2.0 * BouncingBall::kH0 / BouncingBall::kG);
  double at = t1, flight = 2.0 * t1;
  for (int k = 0; k < count; ++k) {
    t.push_back(at);
    flight *= BouncingBall::kE;
    at += flight;
  }
  return t;
}

TEST_CASE("A witness finds the bouncing ball's impact times to 1e-8") {
  const std::vector<double> exact = AnalyticImpacts(6);
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    BouncingBall ball(WitnessDirection::kPositiveToNegative, false);
    Simulator sim(ball, nullptr, Tight(scheme));
    sim.AdvanceTo(exact[5] + 0.01);
    const auto& impacts = sim.get_context().get_abstract_state<std::vector<double>>(ball.impacts_);
    REQUIRE(impacts.size() == 6);
    for (int k = 0; k < 6; ++k) CHECK(impacts[k] == Approx(exact[k]).margin(1e-8));
    CHECK(sim.get_statistics().witness_triggers == 6);
  }
}

TEST_CASE("The crossing just handled is not reported again after the restart") {
  const std::vector<double> exact = AnalyticImpacts(8);
  for (auto scheme : kAllSchemes) {
    for (bool nudge : {false, true}) {
      INFO(to_string(scheme) << (nudge ? " nudged" : ""));
      // Either direction counts, so a repeated report would bounce the ball back down.
      BouncingBall ball(WitnessDirection::kCrossesZero, nudge);
      Simulator sim(ball, nullptr, Tight(scheme));
      sim.AdvanceTo(exact[7] + 0.01);
      const auto& impacts = sim.get_context().get_abstract_state<std::vector<double>>(ball.impacts_);
      REQUIRE(impacts.size() == 8);
      for (int k = 0; k < 8; ++k) CHECK(impacts[k] == Approx(exact[k]).margin(1e-8));
    }
  }
}

TEST_CASE("A log sink records the initial state and every step, or a fixed period") {
  DiagramBuilder b("logged");
  auto* one = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "one");
  auto* clock = b.AddSystem<Integrator>(1, "clock");
  auto* every_step = b.AddSystem<VectorLogSink>(1, 0.0, "every_step");
  auto* periodic = b.AddSystem<VectorLogSink>(1, 0.5, "periodic");
  b.Connect(*one, *clock);
  b.Connect(*clock, *every_step);
  b.Connect(*clock, *periodic);
  auto d = b.Build();
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kRk4;
  config.fixed_step = 0.1;
  Simulator sim(*d, nullptr, config);
  sim.AdvanceTo(2.0);
  const VectorLog& steps = every_step->GetLog(d->GetSubsystemContext(*every_step, sim.get_context()));
  const VectorLog& half = periodic->GetLog(d->GetSubsystemContext(*periodic, sim.get_context()));
  REQUIRE(steps.num_samples() == 21);
  for (int i = 0; i < 21; ++i) CHECK(steps.value(i)[0] == Approx(steps.time(i)).margin(1e-12));
  REQUIRE(half.num_samples() == 5);  // 0, 0.5, 1, 1.5 and 2: events at the end time fire too
  CHECK(half.time(4) == 2.0);
  CHECK_THAT(steps.ToCsv({"clock"}), Catch::StartsWith("t,clock\n0,0\n"));
}

}  // namespace
}  // namespace safedock

namespace safedock {
namespace {

// x'' = -x from x = 1, v = 0: x(t) = cos t.
struct Oscillator final : LeafSystem {
  Oscillator() : LeafSystem("oscillator") {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0));
    DeclareVectorOutputPort(
        "x", 1, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y[0] = c.get_continuous_state_vector()[0]; },
        OutputDependencies::None());
  }
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot << c.get_continuous_state_vector()[1], -c.get_continuous_state_vector()[0];
  }
};

TEST_CASE("A periodic log is sampled from the dense output at its exact times, without stopping the integrator") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    DiagramBuilder b("logged_oscillator");
    auto* oscillator = b.AddSystem<Oscillator>();
    auto* log = b.AddSystem<VectorLogSink>(1, 0.01, "log");
    b.Connect(*oscillator, *log);
    auto d = b.Build();
    Simulator sim(*d, nullptr, Tight(scheme));
    sim.AdvanceTo(10.0);
    const VectorLog& samples = log->GetLog(d->GetSubsystemContext(*log, sim.get_context()));
    REQUIRE(samples.num_samples() == 1001);
    for (int i = 0; i < samples.num_samples(); ++i) {
      CHECK(samples.time(i) == 0.01 * i);  // exactly the event's times
      CHECK(samples.value(i)[0] == Approx(std::cos(samples.time(i))).margin(1e-7));
    }
    // RK4 (h = 1 ms) needs more steps than samples anyway; the adaptive methods far fewer.
    if (scheme != IntegratorScheme::kRk4) CHECK(sim.get_statistics().steps < 1000);
    CHECK(sim.get_statistics().integrator_restarts == 0);
  }
}

}  // namespace
}  // namespace safedock

namespace safedock {
namespace {

// A clock x' = 1 whose witness |x - 0.49| - 0.02 is negative on (0.47, 0.51) only.
struct ShortDip final : LeafSystem {
  ShortDip() : LeafSystem("short_dip") {
    DeclareContinuousState(1);
    crossings_ = DeclareAbstractState(std::vector<double>{});
    DeclareWitnessFunction(
        "dip", WitnessDirection::kCrossesZero,
        [](const Context& c) { return std::abs(c.get_continuous_state_vector()[0] - 0.49) - 0.02; },
        [this](Context* c) { c->get_mutable_abstract_state<std::vector<double>>(crossings_).push_back(c->get_time()); });
  }
  void DoCalcTimeDerivatives(const Context&, Eigen::Ref<Eigen::VectorXd> xdot) const override { xdot[0] = 1.0; }
  int crossings_;
};

TEST_CASE("DOPRI5 sees a witness excursion shorter than its step but longer than half of it") {
  ShortDip dip;
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kDopri5;
  // Steps of 0.05 s end at ..., 0.4656, 0.5156, ...: the 40 ms dip lies inside one
  // step, whose ends both have g > 0.
  config.max_step = 0.05;
  Simulator sim(dip, nullptr, config);
  sim.AdvanceTo(1.0);
  const auto& crossings = sim.get_context().get_abstract_state<std::vector<double>>(dip.crossings_);
  REQUIRE(crossings.size() == 2);
  CHECK(crossings[0] == Approx(0.47).margin(1e-10));
  CHECK(crossings[1] == Approx(0.51).margin(1e-10));
}

}  // namespace
}  // namespace safedock

namespace safedock {
namespace {

TEST_CASE("DOPRI5 keeps its step size across events that leave the continuous state alone") {
  // x' = 1 with a discrete update every 0.1 s: after the first steps, each interval
  // between two events is one step, and each restart costs one evaluation (f at the
  // restart) instead of a fresh start and a ramp-up.
  EventClock clock(0.1, 0.05);
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kDopri5;
  Simulator sim(clock, nullptr, config);
  sim.AdvanceTo(0.55);
  const SimulatorStatistics before = sim.get_statistics();
  sim.AdvanceTo(2.05);  // 15 more intervals of 0.1 s
  const SimulatorStatistics s = sim.get_statistics();
  CHECK(s.discrete_updates - before.discrete_updates == 15);
  CHECK(s.integrator_restarts - before.integrator_restarts == 15);
  CHECK(s.steps - before.steps == 15);
  CHECK(s.derivative_evaluations - before.derivative_evaluations == 15 * 6 + 15);
  CHECK(sim.get_context().get_continuous_state_vector()[0] == Approx(2.05).margin(1e-12));
}

}  // namespace
}  // namespace safedock
