#include "safedock/systems/control/funnel_controller.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_violation.h"
#include "safedock/systems/control/trajectory_source.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"

namespace safedock {
namespace {

using Catch::Contains;

// The control law written out element by element from its definition.
struct HandLaw {
  std::vector<double> u;
  double e1_norm = 0, e2_norm = 0;
};

HandLaw ByHand(double phi, const std::vector<double>& e, const std::vector<double>& e_dot) {
  HandLaw r;
  const size_t m = e.size();
  std::vector<double> e1(m), e2(m);
  double s1 = 0;
  for (size_t i = 0; i < m; ++i) {
    e1[i] = phi * e[i];
    s1 += e1[i] * e1[i];
  }
  double s2 = 0;
  for (size_t i = 0; i < m; ++i) {
    e2[i] = phi * e_dot[i] + e1[i] / (1 - s1);
    s2 += e2[i] * e2[i];
  }
  r.e1_norm = std::sqrt(s1);
  r.e2_norm = std::sqrt(s2);
  for (size_t i = 0; i < m; ++i) r.u.push_back(-e2[i] / (1 - s2));
  return r;
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()); }

void FixInputs(const FunnelController& c, Context* context, const Eigen::VectorXd& y, const Eigen::VectorXd& y_dot,
               const Eigen::VectorXd& y_ref, const Eigen::VectorXd& y_ref_dot) {
  c.get_y_input_port().FixValue(context, y);
  c.get_y_dot_input_port().FixValue(context, y_dot);
  c.get_y_ref_input_port().FixValue(context, y_ref);
  c.get_y_ref_dot_input_port().FixValue(context, y_ref_dot);
}

TEST_CASE("FunnelController: ports") {
  FunnelController c(3, FunnelFunction::Constant(1.0));
  CHECK(c.get_name() == "funnel_controller");
  REQUIRE(c.num_input_ports() == 4);
  REQUIRE(c.num_output_ports() == 4);
  const char* inputs[] = {"y", "y_dot", "y_ref", "y_ref_dot"};
  for (int i = 0; i < 4; ++i) {
    CHECK(c.get_input_port(i).get_name() == inputs[i]);
    CHECK(c.get_input_port(i).size() == 3);
  }
  CHECK(c.GetOutputPort("u_funnel").size() == 3);
  CHECK(c.GetOutputPort("e").size() == 3);
  CHECK(c.GetOutputPort("e1_norm").size() == 1);
  CHECK(c.GetOutputPort("e2_norm").size() == 1);
  CHECK(c.num_continuous_states() == 0);
  CHECK(c.witness_functions().size() == 2);
  CHECK(c.witness_functions()[0].name == "funnel_e1");
  CHECK(c.witness_functions()[1].name == "funnel_e2");
  CHECK_THROWS_WITH(FunnelController(0, FunnelFunction::Constant(1.0)), Contains("m must be >= 1, got 0"));
}

TEST_CASE("FunnelController: outputs match the control law computed by hand for random errors") {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), positive(0.2, 5.0);
  int tested = 0;
  for (int trial = 0; trial < 200 && tested < 60; ++trial) {
    const int m = 1 + trial % 4;
    const double phi = positive(rng);
    std::vector<double> y(m), y_dot(m), r(m), r_dot(m), e(m), e_dot(m);
    for (int i = 0; i < m; ++i) {
      r[i] = 3 * uniform(rng);
      r_dot[i] = 3 * uniform(rng);
      e[i] = 0.6 / phi * uniform(rng) / std::sqrt(m);
      e_dot[i] = 0.4 / phi * uniform(rng) / std::sqrt(m);
      y[i] = r[i] + e[i];
      y_dot[i] = r_dot[i] + e_dot[i];
      e[i] = y[i] - r[i];  // the error the block sees, rounding included
      e_dot[i] = y_dot[i] - r_dot[i];
    }
    const HandLaw expected = ByHand(phi, e, e_dot);
    if (!(expected.e1_norm < 1 && expected.e2_norm < 1)) continue;
    ++tested;
    const double t = 0.1 * trial;
    // A time-varying funnel: phi(t) as drawn, at the drawn time.
    FunnelController c(m, FunnelFunction::Custom([=](double s) { return phi + (s - t); }, [](double) { return 1.0; }));
    auto context = c.CreateDefaultContext();
    context->SetTime(t);
    FixInputs(c, context.get(), ToEigen(y), ToEigen(y_dot), ToEigen(r), ToEigen(r_dot));
    const Eigen::VectorXd& u = c.get_u_funnel_output_port().Eval(*context);
    const Eigen::VectorXd& e_out = c.get_e_output_port().Eval(*context);
    INFO("trial " << trial << ", m = " << m << ", phi = " << phi);
    for (int i = 0; i < m; ++i) {
      CHECK(u[i] == Approx(expected.u[i]).epsilon(1e-12).margin(1e-14));
      CHECK(e_out[i] == e[i]);
    }
    CHECK(c.get_e1_norm_output_port().Eval(*context)[0] == Approx(expected.e1_norm).epsilon(1e-13));
    CHECK(c.get_e2_norm_output_port().Eval(*context)[0] == Approx(expected.e2_norm).epsilon(1e-13));
    // The static helper agrees.
    Eigen::VectorXd u_static(m);
    const FunnelController::ErrorNorms n = FunnelController::Compute(phi, ToEigen(e), ToEigen(e_dot), u_static);
    CHECK(n.inside());
    CHECK(n.e1_norm == Approx(expected.e1_norm).epsilon(1e-13));
    for (int i = 0; i < m; ++i) CHECK(u_static[i] == Approx(expected.u[i]).epsilon(1e-12).margin(1e-14));
  }
  CHECK(tested == 60);
}

TEST_CASE("FunnelController: a small case by hand") {
  // m = 1, phi = 2, e = 0.25, e_dot = 0.1: e1 = 0.5, e2 = 0.2 + 0.5/0.75 = 13/15,
  // u = -(13/15) / (1 - 169/225) = -(13/15)(225/56) = -195/56.
  FunnelController c(1, FunnelFunction::Constant(2.0));
  auto context = c.CreateDefaultContext();
  FixInputs(c, context.get(), Eigen::VectorXd::Constant(1, 1.25), Eigen::VectorXd::Constant(1, 0.6),
            Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 0.5));
  CHECK(c.get_u_funnel_output_port().Eval(*context)[0] == Approx(-195.0 / 56.0).epsilon(1e-14));
  CHECK(c.get_e1_norm_output_port().Eval(*context)[0] == Approx(0.5).epsilon(1e-15));
  CHECK(c.get_e2_norm_output_port().Eval(*context)[0] == Approx(13.0 / 15.0).epsilon(1e-14));
}

TEST_CASE("FunnelController: everything is computed once per context change") {
  auto calls = std::make_shared<std::atomic<int>>(0);
  FunnelController c(2, FunnelFunction::Custom(
                            [calls](double) {
                              ++*calls;
                              return 1.0;
                            },
                            [](double) { return 0.0; }));
  auto context = c.CreateDefaultContext();
  const Eigen::Vector2d zero(0, 0), small(0.1, -0.2);
  FixInputs(c, context.get(), small, zero, zero, zero);
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (int k = 0; k < 4; ++k) c.get_output_port(k).Eval(*context);
  }
  CHECK(*calls == 1);
  context->SetTime(1.0);
  for (int k = 0; k < 4; ++k) c.get_output_port(k).Eval(*context);
  CHECK(*calls == 2);
}

TEST_CASE("FunnelController: outside the funnel the outputs throw FunnelViolation, not garbage") {
  FunnelController c(2, FunnelFunction::Constant(2.0), "fc");
  auto context = c.CreateDefaultContext();
  context->SetTime(3.5);
  const Eigen::Vector2d zero(0, 0);
  // |e| = 0.6: |e1| = 1.2.
  FixInputs(c, context.get(), Eigen::Vector2d(0.6, 0.0), zero, zero, zero);
  try {
    c.get_u_funnel_output_port().Eval(*context);
    FAIL("no exception");
  } catch (const FunnelViolation& v) {
    CHECK(v.which() == "e1");
    CHECK(v.time() == 3.5);
    CHECK(v.value() == Approx(1.2));
    CHECK_THAT(v.what(), Contains("funnel controller 'fc' left the funnel at t = 3.5: |e1| = 1.2000 >= 1"));
  }
  // e = 0, phi e_dot = (0.8, 0.8): |e1| = 0, |e2| = 0.8 sqrt(2) = 1.1314.
  FixInputs(c, context.get(), zero, Eigen::Vector2d(0.4, 0.4), zero, zero);
  try {
    c.get_e1_norm_output_port().Eval(*context);
    FAIL("no exception");
  } catch (const FunnelViolation& v) {
    CHECK(v.which() == "e2");
    CHECK(v.value() == Approx(0.8 * std::sqrt(2.0)));
    CHECK_THAT(v.what(), Contains("|e2| = 1.1314 >= 1"));
  }
  // The witnesses' guards stay defined there, and their handlers request
  // termination (no exception) with a FunnelExit saying which error left.
  CHECK(c.witness_functions()[0].guard(*context) == Approx(1.0));
  CHECK(c.witness_functions()[1].guard(*context) == Approx(1.0 - 0.8 * std::sqrt(2.0)));
  const EventStatus e2_exit = c.witness_functions()[1].handler(context.get());
  CHECK(e2_exit.reached_termination());
  CHECK(e2_exit.system() == &c);
  CHECK(e2_exit.message() == "|e2| = 1.1314 >= 1");
  REQUIRE(e2_exit.payload() != nullptr);
  const FunnelExit* exit = e2_exit.payload()->maybe_get_value<FunnelExit>();
  REQUIRE(exit != nullptr);
  CHECK(exit->time == 3.5);
  CHECK(exit->which == "e2");
  CHECK(exit->value == Approx(0.8 * std::sqrt(2.0)));
  FixInputs(c, context.get(), Eigen::Vector2d(0.6, 0.0), zero, zero, zero);
  CHECK(c.witness_functions()[0].guard(*context) == Approx(1.0 - 1.2));
  CHECK(c.witness_functions()[1].guard(*context) == -1.0);
  for (int w : {0, 1}) {  // e2 is undefined once |e1| >= 1: both report e1
    INFO("witness " << w);
    const EventStatus e1_exit = c.witness_functions()[w].handler(context.get());
    CHECK(e1_exit.reached_termination());
    CHECK(e1_exit.message() == "|e1| = 1.2000 >= 1");
    REQUIRE(e1_exit.payload() != nullptr);
    REQUIRE(e1_exit.payload()->maybe_get_value<FunnelExit>() != nullptr);
    CHECK(e1_exit.payload()->maybe_get_value<FunnelExit>()->which == "e1");
    CHECK(e1_exit.payload()->maybe_get_value<FunnelExit>()->value == Approx(1.2));
  }
}

TEST_CASE("FunnelExitTermination accepts e1 and e2 only") {
  FunnelController c(1, FunnelFunction::Constant(1.0), "fc");
  CHECK(FunnelExitTermination(c, 1.0, "e1", 1.0).reached_termination());
  CHECK_THROWS_AS(FunnelExitTermination(c, 1.0, "e3", 1.0), std::invalid_argument);
}

TEST_CASE("FunnelController: the e2 witness ends a simulation at the exit time") {
  // y = t (an integrator of 1), y_dot = 1, y_ref = y_ref_dot = 0, phi = 1/2:
  // e1 = t/2, e2 = 1/2 + (t/2) / (1 - t^2/4), and |e2| = 1 at t^2 + 4t - 4 = 0,
  // t* = 2 sqrt(2) - 2 (while |e1| = t*/2 < 1).
  const double t_exit = 2.0 * std::sqrt(2.0) - 2.0;
  for (IntegratorScheme scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams,
                                  IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4, IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    DiagramBuilder b("ramp");
    auto* one = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "one");
    auto* zero = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "zero");
    auto* clock = b.AddSystem<Integrator>(1, "clock");
    auto* fc = b.AddSystem<FunnelController>(1, FunnelFunction::Constant(0.5));
    b.Connect(*one, *clock);
    b.Connect(clock->get_output_port(0), fc->get_y_input_port());
    b.Connect(one->get_output_port(0), fc->get_y_dot_input_port());
    b.Connect(zero->get_output_port(0), fc->get_y_ref_input_port());
    b.Connect(zero->get_output_port(0), fc->get_y_ref_dot_input_port());
    auto d = b.Build();
    SimulatorConfig config;
    config.integrator = scheme;
    config.rtol = 1e-10;
    config.atol = 1e-12;
    config.fixed_step = 1e-2;
    Simulator sim(*d, nullptr, config);
    const SimulatorStatus status = sim.AdvanceTo(5.0);
    INFO(FormatSimulatorStatus(status));
    REQUIRE(status.terminated());
    CHECK(status.system_path == "ramp/funnel_controller");
    CHECK(status.event_name == "funnel_e2");
    CHECK(status.message == "|e2| = 1.0000 >= 1");
    CHECK(status.time == Approx(t_exit).margin(1e-7));
    CHECK(sim.get_context().get_time() == status.time);
    CHECK_THAT(FormatSimulatorStatus(status),
               Contains("terminated at t = ") && Contains(" s by 'ramp/funnel_controller' (funnel_e2): |e2| = 1.0000 >= 1"));
    const FunnelExit* exit = status.maybe_get_payload<FunnelExit>();
    REQUIRE(exit != nullptr);
    CHECK(exit->which == "e2");
    CHECK(exit->time == status.time);
    CHECK(exit->value == Approx(1.0).margin(1e-6));
  }
}

// y'' = u with y in R^2: state (y, y_dot); outputs "y" and "y_dot".
class DoubleIntegrator final : public LeafSystem {
 public:
  explicit DoubleIntegrator(const Eigen::Vector4d& x0) : LeafSystem("plant") {
    u_ = &DeclareVectorInputPort("u", 2);
    DeclareContinuousState(x0);
    DeclareVectorOutputPort(
        "y", 2, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_continuous_state_vector().head(2); },
        OutputDependencies::None());
    DeclareVectorOutputPort(
        "y_dot", 2,
        [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = c.get_continuous_state_vector().tail(2); },
        OutputDependencies::None());
  }

 protected:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot.head(2) = c.get_continuous_state_vector().tail(2);
    xdot.tail(2) = u_->Eval(c);
  }

 private:
  const InputPort* u_;
};

// y_ref = (sin t, cos t).
class Circle final : public Trajectory {
 public:
  int size() const override { return 2; }
  double start_time() const override { return 0.0; }
  double end_time() const override { return 1e9; }
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> d,
                Eigen::Ref<Eigen::VectorXd> dd) const override {
    v << std::sin(t), std::cos(t);
    d << std::cos(t), -std::sin(t);
    dd << -std::sin(t), -std::cos(t);
  }
};

struct Loop {
  std::unique_ptr<Diagram> diagram;
  const DoubleIntegrator* plant;
};

// The double integrator under funnel control, tracking the circle; with
// `wrong_sign` the plant receives -u.
Loop MakeLoop(bool wrong_sign, double r0, double r_inf, double c) {
  DiagramBuilder b("loop");
  // At t = 0 (phi = 1/r0 = 1/2): e = (1.3, 0.2), e_dot = (-0.5, 0), |e1| = 0.658,
  // |e2| = 0.912: inside, near the boundary.
  auto* plant = b.AddSystem<DoubleIntegrator>(Eigen::Vector4d(1.3, 1.2, 0.5, 0.0));
  auto* ref = b.AddSystem<TrajectorySource>(std::make_shared<Circle>(), "reference");
  auto* fc = b.AddSystem<FunnelController>(2, FunnelFunction::ExponentiallyShrinking(r0, r_inf, c));
  b.Connect(plant->GetOutputPort("y"), fc->get_y_input_port());
  b.Connect(plant->GetOutputPort("y_dot"), fc->get_y_dot_input_port());
  b.Connect(ref->GetOutputPort("y_ref"), fc->get_y_ref_input_port());
  b.Connect(ref->GetOutputPort("y_ref_dot"), fc->get_y_ref_dot_input_port());
  if (wrong_sign) {
    auto* flip = b.AddSystem<Gain>(-1.0, 2, "flip");
    b.Connect(fc->get_u_funnel_output_port(), flip->get_input_port(0));
    b.Connect(flip->get_output_port(0), plant->get_input_port(0));
  } else {
    b.Connect(fc->get_u_funnel_output_port(), plant->get_input_port(0));
  }
  b.ExportOutput(fc->get_e1_norm_output_port(), "e1_norm");
  return {b.Build(), plant};
}

TEST_CASE("FunnelController: a double integrator stays inside a shrinking funnel") {
  const double r0 = 2.0, r_inf = 0.05, c = 2.0;
  const IntegratorScheme scheme = GENERATE(IntegratorScheme::kCvodeBdf, IntegratorScheme::kArkodeErk, IntegratorScheme::kDopri5);
  INFO(to_string(scheme));
  Loop loop = MakeLoop(false, r0, r_inf, c);
  SimulatorConfig config;
  config.integrator = scheme;
  Simulator sim(*loop.diagram, nullptr, config);
  long samples = 0;
  double worst = 0.0;  // max over samples of |e(t)| / radius(t)
  sim.set_monitor([&](const Context& root) {
    const double t = root.get_time();
    const auto x = loop.diagram->GetSubsystemContext(*loop.plant, root).get_continuous_state_vector();
    const double ex = x[0] - std::sin(t), ey = x[1] - std::cos(t);
    const double radius = (r0 - r_inf) * std::exp(-c * t) + r_inf;
    const double ratio = std::hypot(ex, ey) / radius;
    worst = std::max(worst, ratio);
    CHECK(ratio < 1.0);
    CHECK(loop.diagram->get_output_port(0).Eval(root)[0] == Approx(ratio).epsilon(1e-9));
    ++samples;
  });
  sim.AdvanceTo(15.0);
  CHECK(sim.get_context().get_time() == 15.0);
  CHECK(samples > 50);
  INFO("worst |e| / radius = " << worst);
  CHECK(worst < 1.0);
  // The error has shrunk with the funnel.
  const auto x = loop.diagram->GetSubsystemContext(*loop.plant, sim.get_context()).get_continuous_state_vector();
  CHECK(std::hypot(x[0] - std::sin(15.0), x[1] - std::cos(15.0)) < r_inf + (r0 - r_inf) * std::exp(-c * 15.0));
}

TEST_CASE("FunnelController: a plant with the wrong input sign is driven out and the simulation stops") {
  // In the loop, u_funnel = -e2 / (1 - |e2|^2) is unbounded at the boundary: the
  // exit is a singularity of the closed loop. A method whose stages stay inside
  // while the step's end lands outside lets the witness locate it (a termination);
  // one that cannot step across creeps up to it and fails with the block's
  // FunnelViolation (an error). Either way the run stops at the exit.
  for (IntegratorScheme scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams,
                                  IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4, IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    Loop loop = MakeLoop(true, 2.0, 0.05, 2.0);
    SimulatorConfig config;
    config.integrator = scheme;
    Simulator sim(*loop.diagram, nullptr, config);
    double t_exit = 0.0, value = 0.0;
    try {
      const SimulatorStatus status = sim.AdvanceTo(15.0);
      INFO(FormatSimulatorStatus(status));
      REQUIRE(status.terminated());
      CHECK(status.system_path == "loop/funnel_controller");
      CHECK(sim.get_context().get_time() == status.time);
      const FunnelExit* exit = status.maybe_get_payload<FunnelExit>();
      REQUIRE(exit != nullptr);
      CHECK(exit->time == status.time);
      CHECK(status.event_name == (exit->which == "e1" ? "funnel_e1" : "funnel_e2"));
      t_exit = exit->time;
      value = exit->value;
    } catch (const FunnelViolation& v) {
      INFO(v.what());
      CHECK_THAT(v.what(), Contains("funnel controller 'loop/funnel_controller' left the funnel at t = "));
      CHECK(sim.get_context().get_time() <= v.time() + 1e-9);
      t_exit = v.time();
      value = v.value();
    }
    CHECK(t_exit == Approx(0.0079).margin(1e-3));
    CHECK(value >= 1.0 - 1e-6);
  }
}

}  // namespace
}  // namespace safedock
