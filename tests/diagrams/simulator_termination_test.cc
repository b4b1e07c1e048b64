// Termination as a value: a witness handler returning EventStatus::ReachedTermination()
// ends AdvanceTo() at the crossing with a SimulatorStatus, for every method.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/framework/leaf_system.h"

namespace safedock {
namespace {

using Catch::Contains;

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

constexpr double kGravity = 9.81;  // m/s^2
constexpr double kHeight = 1.0;    // m
// The ball dropped from kHeight at rest reaches the ground at sqrt(2 h / g).
const double kTouchdown = std::sqrt(2.0 * kHeight / kGravity);

// A ball falling from rest at kHeight: state (h [m], v [m/s]), h' = v, v' = -g. The
// witness "touchdown" on h (falling) does what `mode` says.
class FallingBall final : public LeafSystem {
 public:
  enum class Mode { kTerminate, kThrow, kCountTerminateCount };

  explicit FallingBall(Mode mode) : LeafSystem("ball") {
    DeclareContinuousState(Eigen::Vector2d(kHeight, 0.0));
    counts_ = DeclareAbstractState(std::vector<int>{});
    auto height = [](const Context& c) { return c.get_continuous_state_vector()[0]; };
    auto count = [this](int k) {
      return [this, k](Context* c) { c->get_mutable_abstract_state<std::vector<int>>(counts_).push_back(k); };
    };
    if (mode == Mode::kCountTerminateCount) DeclareWitnessFunction("before", WitnessDirection::kPositiveToNegative, height, count(1));
    DeclareWitnessFunction("touchdown", WitnessDirection::kPositiveToNegative, height, [this, mode](Context* c) {
      if (mode == Mode::kThrow) throw std::runtime_error("ball: the ground is lava");
      const double v = c->get_continuous_state_vector()[1];
      return EventStatus::ReachedTermination(*this, "hit the ground at " + std::to_string(-v) + " m/s", v);
    });
    if (mode == Mode::kCountTerminateCount) DeclareWitnessFunction("after", WitnessDirection::kPositiveToNegative, height, count(2));
  }

  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot[0] = c.get_continuous_state_vector()[1];
    xdot[1] = -kGravity;
  }

  const std::vector<int>& counts(const Context& c) const { return c.get_abstract_state<std::vector<int>>(counts_); }

 private:
  int counts_ = -1;
};

std::unique_ptr<Diagram> Drop(FallingBall::Mode mode, const FallingBall** ball) {
  DiagramBuilder b("drop");
  *ball = b.AddSystem<FallingBall>(mode);
  return b.Build();
}

TEST_CASE("A witness that requests termination ends AdvanceTo at the analytic crossing, for every method") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    const FallingBall* ball = nullptr;
    const auto drop = Drop(FallingBall::Mode::kTerminate, &ball);
    Simulator sim(*drop, nullptr, Tight(scheme));
    double last_monitored = -1.0;
    sim.set_monitor([&](const Context& c) { last_monitored = c.get_time(); });
    const SimulatorStatus status = sim.AdvanceTo(2.0);
    INFO(FormatSimulatorStatus(status));
    REQUIRE(status.terminated());
    CHECK_FALSE(status.reached_time());
    CHECK(status.time == Approx(kTouchdown).margin(1e-7));
    CHECK(sim.get_context().get_time() == status.time);
    CHECK(status.system_path == "drop/ball");
    CHECK(status.event_name == "touchdown");
    CHECK_THAT(status.message, Contains("hit the ground at 4.4"));
    CHECK_THAT(FormatSimulatorStatus(status),
               Contains("terminated at t = 0.4515") && Contains(" s by 'drop/ball' (touchdown): hit the ground at"));
    // The typed payload: the velocity at the crossing, no parsing.
    REQUIRE(status.maybe_get_payload<double>() != nullptr);
    CHECK(*status.maybe_get_payload<double>() == Approx(-kGravity * kTouchdown).margin(1e-6));
    CHECK(status.maybe_get_payload<int>() == nullptr);
    // The context holds the state at the crossing.
    const auto x = drop->GetSubsystemContext(*ball, sim.get_context()).get_continuous_state_vector();
    CHECK(x[0] == Approx(0.0).margin(1e-6));
    CHECK(x[1] == Approx(-kGravity * kTouchdown).margin(1e-6));
    CHECK(sim.get_statistics().witness_triggers == 1);
    // The monitor does not run at the termination point.
    CHECK(last_monitored < status.time);
  }
}

TEST_CASE("Without a crossing AdvanceTo returns kReachedTime at t_final") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    const FallingBall* ball = nullptr;
    const auto drop = Drop(FallingBall::Mode::kTerminate, &ball);
    Simulator sim(*drop, nullptr, Tight(scheme));
    const SimulatorStatus status = sim.AdvanceTo(0.3);
    CHECK(status.reached_time());
    CHECK_FALSE(status.terminated());
    CHECK(status.time == 0.3);
    CHECK(sim.get_context().get_time() == 0.3);
    CHECK(status.system_path.empty());
    CHECK(status.event_name.empty());
    CHECK(status.payload == nullptr);
    CHECK(FormatSimulatorStatus(status) == "reached t = 0.3 s");
  }
}

TEST_CASE("A further AdvanceTo after a termination continues from the crossing") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    const FallingBall* ball = nullptr;
    const auto drop = Drop(FallingBall::Mode::kTerminate, &ball);
    Simulator sim(*drop, nullptr, Tight(scheme));
    REQUIRE(sim.AdvanceTo(2.0).terminated());
    // The ball falls on through the ground; the falling witness does not cross again.
    const SimulatorStatus status = sim.AdvanceTo(1.0);
    CHECK(status.reached_time());
    CHECK(status.time == 1.0);
    const auto x = drop->GetSubsystemContext(*ball, sim.get_context()).get_continuous_state_vector();
    CHECK(x[0] == Approx(kHeight - 0.5 * kGravity).margin(1e-6));
    CHECK(x[1] == Approx(-kGravity).margin(1e-6));
  }
}

TEST_CASE("An exception thrown by a witness handler still propagates as an exception") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    const FallingBall* ball = nullptr;
    const auto drop = Drop(FallingBall::Mode::kThrow, &ball);
    Simulator sim(*drop, nullptr, Tight(scheme));
    CHECK_THROWS_WITH(sim.AdvanceTo(2.0), "ball: the ground is lava");
  }
}

TEST_CASE("Of witnesses crossing together, those after the terminating one do not run") {
  for (auto scheme : kAllSchemes) {
    INFO(to_string(scheme));
    const FallingBall* ball = nullptr;
    const auto drop = Drop(FallingBall::Mode::kCountTerminateCount, &ball);
    Simulator sim(*drop, nullptr, Tight(scheme));
    const SimulatorStatus status = sim.AdvanceTo(2.0);
    REQUIRE(status.terminated());
    CHECK(status.event_name == "touchdown");
    CHECK(ball->counts(drop->GetSubsystemContext(*ball, sim.get_context())) == std::vector<int>{1});
  }
}

TEST_CASE("EventStatus: what a handler reports") {
  const FallingBall ball(FallingBall::Mode::kTerminate);
  CHECK(EventStatus::DidNothing().severity() == EventStatus::Severity::kDidNothing);
  const EventStatus ok = EventStatus::Succeeded();
  CHECK(ok.severity() == EventStatus::Severity::kSucceeded);
  CHECK_FALSE(ok.reached_termination());
  CHECK(ok.system() == nullptr);
  CHECK(ok.message().empty());
  CHECK(ok.payload() == nullptr);
  const EventStatus plain = EventStatus::ReachedTermination(ball, "done");
  CHECK(plain.reached_termination());
  CHECK(plain.system() == &ball);
  CHECK(plain.message() == "done");
  CHECK(plain.payload() == nullptr);
  const EventStatus typed = EventStatus::ReachedTermination(ball, "done", std::string("why"));
  REQUIRE(typed.payload() != nullptr);
  REQUIRE(typed.payload()->maybe_get_value<std::string>() != nullptr);
  CHECK(*typed.payload()->maybe_get_value<std::string>() == "why");
  CHECK(typed.payload()->maybe_get_value<double>() == nullptr);
}

TEST_CASE("FormatSimulatorStatus without a message") {
  SimulatorStatus s;
  s.reason = SimulatorStatus::Reason::kTerminated;
  s.time = 1.5;
  s.system_path = "a/b";
  s.event_name = "stop";
  CHECK(FormatSimulatorStatus(s) == "terminated at t = 1.5 s by 'a/b' (stop)");
}

}  // namespace
}  // namespace safedock
