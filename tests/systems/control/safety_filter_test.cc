#include "safedock/systems/control/safety_filter.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("SafetyFilter: u = alpha u_funnel + u_rl") {
  SafetyFilter f(3);
  CHECK(f.get_name() == "safety_filter");
  CHECK(f.funnel_enabled());
  REQUIRE(f.num_input_ports() == 3);
  CHECK(f.get_input_port(0).get_name() == "alpha");
  CHECK(f.get_input_port(0).size() == 1);
  CHECK(f.get_input_port(1).get_name() == "u_funnel");
  CHECK(f.get_input_port(1).size() == 3);
  CHECK(f.get_input_port(2).get_name() == "u_rl");
  CHECK(f.get_input_port(2).size() == 3);
  REQUIRE(f.num_output_ports() == 1);
  CHECK(f.get_output_port(0).get_name() == "u");
  for (int i = 0; i < 3; ++i) CHECK(f.HasDirectFeedthrough(i, 0));
  auto context = f.CreateDefaultContext();
  f.GetInputPort("alpha").FixValue(context.get(), Eigen::VectorXd::Constant(1, 0.5));
  f.GetInputPort("u_funnel").FixValue(context.get(), Eigen::Vector3d(2.0, -4.0, 1.0));
  f.GetInputPort("u_rl").FixValue(context.get(), Eigen::Vector3d(0.25, 0.5, -0.75));
  // 0.5 * (2, -4, 1) + (0.25, 0.5, -0.75) = (1.25, -1.5, -0.25), exact in binary.
  CHECK(f.get_output_port(0).Eval(*context) == Eigen::Vector3d(1.25, -1.5, -0.25));
  f.GetInputPort("alpha").FixValue(context.get(), Eigen::VectorXd::Constant(1, 0.0));
  CHECK(f.get_output_port(0).Eval(*context) == Eigen::Vector3d(0.25, 0.5, -0.75));
  f.GetInputPort("alpha").FixValue(context.get(), Eigen::VectorXd::Constant(1, -2.0));
  CHECK(f.get_output_port(0).Eval(*context) == Eigen::Vector3d(-3.75, 8.5, -2.75));
}

TEST_CASE("SafetyFilter without the funnel: one input, u = u_rl") {
  SafetyFilter f(2, false, "pure_rl");
  CHECK_FALSE(f.funnel_enabled());
  REQUIRE(f.num_input_ports() == 1);
  CHECK(f.get_input_port(0).get_name() == "u_rl");
  CHECK_FALSE(f.HasInputPort("alpha"));
  CHECK_FALSE(f.HasInputPort("u_funnel"));
  auto context = f.CreateDefaultContext();
  f.get_input_port(0).FixValue(context.get(), Eigen::Vector2d(0.3, -0.1));
  CHECK(f.GetOutputPort("u").Eval(*context) == Eigen::Vector2d(0.3, -0.1));
  CHECK_THROWS_WITH(SafetyFilter(0), Catch::Contains("m must be >= 1"));
}

}  // namespace
}  // namespace safedock
