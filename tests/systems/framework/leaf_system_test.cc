#include "safedock/systems/framework/leaf_system.h"

#include <catch2/catch.hpp>

#include "tests/support/mass_spring_damper.h"

namespace safedock {
namespace {

// Reads input "a" always and input "b" never; a state-only output; a counted output.
class Probe final : public LeafSystem {
 public:
  explicit Probe(int* calls) : LeafSystem("probe") {
    const InputPort& a = DeclareVectorInputPort("a", 2);
    DeclareVectorInputPort("b", 1);
    DeclareContinuousState(Eigen::Vector2d(1.0, 2.0));
    DeclareVectorOutputPort("reads_a", 2, [&a, calls](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
      ++*calls;
      y = 2.0 * a.Eval(c);
    });
    DeclareVectorOutputPort("state", 2, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
      y = c.get_continuous_state_vector();
    });
    DeclareVectorOutputPort(
        "declared", 1, [](const Context&, Eigen::Ref<Eigen::VectorXd> y) { y[0] = 1.0; },
        OutputDependencies::Inputs({1}));
  }
};

TEST_CASE("Ports are declared with names, sizes and indices") {
  int calls = 0;
  Probe p(&calls);
  CHECK(p.num_input_ports() == 2);
  CHECK(p.num_output_ports() == 3);
  CHECK(p.GetInputPort("b").get_index() == 1);
  CHECK(p.GetInputPort("a").size() == 2);
  CHECK(p.GetOutputPort("state").get_index() == 1);
  CHECK(p.num_continuous_states() == 2);
  CHECK_THROWS_WITH(p.GetInputPort("c"), Catch::Contains("no input port 'c'") && Catch::Contains("'a', 'b'"));
  CHECK_THROWS_WITH(p.get_output_port(7), Catch::Contains("probe") && Catch::Contains("no output port 7"));
}

TEST_CASE("Direct feedthrough is inferred from what the calculator reads, or declared") {
  int calls = 0;
  Probe p(&calls);
  CHECK(p.HasDirectFeedthrough(0, 0));
  CHECK_FALSE(p.HasDirectFeedthrough(1, 0));
  CHECK_FALSE(p.HasDirectFeedthrough(0, 1));
  CHECK_FALSE(p.HasDirectFeedthrough(1, 1));
  CHECK_FALSE(p.HasDirectFeedthrough(0, 2));
  CHECK(p.HasDirectFeedthrough(1, 2));
  test::MassSpringDamper msd(1.0, 4.0, 0.1);
  CHECK_FALSE(msd.HasDirectFeedthrough(0, 0));
}

TEST_CASE("An output is computed once per change of the context, however often it is read") {
  int calls = 0;
  Probe p(&calls);
  auto context = p.CreateDefaultContext();
  p.get_input_port(0).FixValue(context.get(), Eigen::Vector2d(1.0, -3.0));
  p.get_input_port(1).FixValue(context.get(), Eigen::VectorXd::Zero(1));
  calls = 0;
  for (int i = 0; i < 5; ++i) CHECK(p.get_output_port(0).Eval(*context) == Eigen::Vector2d(2.0, -6.0));
  CHECK(calls == 1);
  context->SetTime(1.0);
  p.get_output_port(0).Eval(*context);
  CHECK(calls == 2);
  p.get_input_port(0).FixValue(context.get(), Eigen::Vector2d(0.5, 0.5));
  CHECK(p.get_output_port(0).Eval(*context) == Eigen::Vector2d(1.0, 1.0));
  CHECK(calls == 3);
}

TEST_CASE("Reading an input that is neither connected nor fixed names the port") {
  int calls = 0;
  Probe p(&calls);
  auto context = p.CreateDefaultContext();
  CHECK_THROWS_WITH(p.get_output_port(0).Eval(*context),
                    Catch::Contains("input port 'a' of system 'probe'") && Catch::Contains("neither connected nor fixed"));
}

TEST_CASE("Declaration errors are reported with the system's name") {
  struct Bad : LeafSystem {
    explicit Bad(int which) : LeafSystem("bad") {
      DeclareVectorInputPort("u", 1);
      if (which == 0) DeclareVectorInputPort("u", 2);
      if (which == 1) DeclarePeriodicDiscreteUpdateEvent(0.0, 0.0, [](const Context&, Eigen::Ref<Eigen::VectorXd>) {});
      if (which == 2) {
        DeclareContinuousState(1);
        DeclareContinuousState(1);
      }
    }
  };
  CHECK_THROWS_WITH(Bad(0), Catch::Contains("'bad' already has an input port 'u'"));
  CHECK_THROWS_WITH(Bad(1), Catch::Contains("'bad'") && Catch::Contains("period > 0"));
  CHECK_THROWS_WITH(Bad(2), Catch::Contains("'bad' declared continuous state twice"));
}

TEST_CASE("A non-finite output is an error naming the system, the port and the time") {
  struct Nan : LeafSystem {
    Nan() : LeafSystem("nan_source") {
      DeclareVectorOutputPort("y", 1, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y[0] = 1.0 / (c.get_time() - 2.0) * 0.0 / 0.0; });
    }
  } s;
  auto context = s.CreateDefaultContext();
  context->SetTime(2.0);
  CHECK_THROWS_WITH(s.get_output_port(0).Eval(*context),
                    Catch::Contains("nan_source") && Catch::Contains("'y'") && Catch::Contains("t = 2"));
}

TEST_CASE("The mass-spring-damper block computes m x'' + c x' + k x = f") {
  test::MassSpringDamper msd(2.0, 8.0, 0.4);
  auto context = msd.CreateDefaultContext();
  context->SetContinuousState(Eigen::Vector2d(0.5, -1.0));
  msd.get_input_port(0).FixValue(context.get(), Eigen::VectorXd::Constant(1, 3.0));
  Eigen::VectorXd xdot(2);
  msd.CalcTimeDerivatives(*context, xdot);
  CHECK(xdot[0] == -1.0);
  CHECK(xdot[1] == Approx((3.0 - 8.0 * 0.5 - 0.4 * -1.0) / 2.0).epsilon(1e-15));
  CHECK(msd.get_output_port(0).Eval(*context)[0] == 0.5);
}

}  // namespace
}  // namespace safedock
