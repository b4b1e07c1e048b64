#include "safedock/systems/control/funnel_blend.h"

#include <catch2/catch.hpp>
#include <cmath>

namespace safedock {
namespace {

TEST_CASE("FunnelBlend: u = alpha u_funnel + u_rl, correction = alpha u_funnel, and the paper's intervention rate") {
  FunnelBlend f(3);
  CHECK(f.get_name() == "funnel_blend");
  REQUIRE(f.num_input_ports() == 3);
  CHECK(f.get_input_port(0).get_name() == "alpha");
  CHECK(f.get_input_port(0).size() == 1);
  CHECK(f.get_input_port(1).get_name() == "u_funnel");
  CHECK(f.get_input_port(1).size() == 3);
  CHECK(f.get_input_port(2).get_name() == "u_rl");
  CHECK(f.get_input_port(2).size() == 3);
  REQUIRE(f.num_output_ports() == 4);
  CHECK(f.get_output_port(0).get_name() == "u");
  CHECK(f.get_output_port(1).get_name() == "correction");
  CHECK(f.get_output_port(2).get_name() == "intervention_rate");
  CHECK(f.get_output_port(3).get_name() == "correction_norm");
  CHECK(f.HasDirectFeedthrough(2, 2));
  CHECK_FALSE(f.HasDirectFeedthrough(2, 3));
  for (int i = 0; i < 3; ++i) CHECK(f.HasDirectFeedthrough(i, 0));
  CHECK(f.HasDirectFeedthrough(0, 1));
  CHECK(f.HasDirectFeedthrough(1, 1));
  CHECK_FALSE(f.HasDirectFeedthrough(2, 1));
  auto context = f.CreateDefaultContext();
  f.GetInputPort("alpha").FixValue(context.get(), Eigen::VectorXd::Constant(1, 0.5));
  f.GetInputPort("u_funnel").FixValue(context.get(), Eigen::Vector3d(2.0, -4.0, 1.0));
  f.GetInputPort("u_rl").FixValue(context.get(), Eigen::Vector3d(0.25, 0.5, -0.75));
  // 0.5 * (2, -4, 1) + (0.25, 0.5, -0.75) = (1.25, -1.5, -0.25), exact in binary.
  CHECK(f.get_output_port(0).Eval(*context) == Eigen::Vector3d(1.25, -1.5, -0.25));
  CHECK(f.get_output_port(1).Eval(*context) == Eigen::Vector3d(1.0, -2.0, 0.5));
  // alpha |u_funnel - u_rl| = 0.5 |(1.75, -4.5, 1.75)| and |alpha u_funnel| = |(1, -2, 0.5)|.
  CHECK(f.get_output_port(2).Eval(*context)[0] == Approx(0.5 * std::sqrt(1.75 * 1.75 * 2 + 4.5 * 4.5)).epsilon(1e-15));
  CHECK(f.get_output_port(3).Eval(*context)[0] == Approx(std::sqrt(5.25)).epsilon(1e-15));
  f.GetInputPort("alpha").FixValue(context.get(), Eigen::VectorXd::Constant(1, 0.0));
  CHECK(f.get_output_port(0).Eval(*context) == Eigen::Vector3d(0.25, 0.5, -0.75));
  CHECK(f.get_output_port(1).Eval(*context) == Eigen::Vector3d::Zero());
  CHECK(f.get_output_port(2).Eval(*context)[0] == 0.0);  // off: no cost, no share
  CHECK(f.get_output_port(3).Eval(*context)[0] == 0.0);
  CHECK_THROWS_WITH(FunnelBlend(0), Catch::Contains("m must be >= 1"));
}

}  // namespace
}  // namespace safedock
