// SafetyFilterBlock runs any SafetyFilter with the loop's ports; NoSafetyFilter passes u_rl.
#include "safedock/systems/control/safety_filter_block.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

// Clips the proposed input element-wise to [-1, 1]: activity 1 when it clipped.
class ClipFilter final : public SafetyFilter {
 public:
  std::string name() const override { return "clip"; }
  int state_size() const override { return 4; }
  int output_size() const override { return 2; }
  int input_size() const override { return 2; }
  double Filter(const SafetyFilterInput& in, Eigen::Ref<Eigen::VectorXd> u) const override {
    u = in.u_rl.cwiseMax(-1.0).cwiseMin(1.0);
    last_time = in.time;
    last_y_ref_ddot = in.y_ref_ddot[1];
    return u == in.u_rl ? 0.0 : 1.0;
  }
  mutable double last_time = 0.0, last_y_ref_ddot = 0.0;  // test probes only
};

TEST_CASE("SafetyFilterBlock: the loop's ports, outputs from one Filter() call") {
  auto filter = std::make_shared<ClipFilter>();
  SafetyFilterBlock block(filter, "guard");
  REQUIRE(block.num_input_ports() == 7);
  const char* inputs[7] = {"state", "y", "y_dot", "y_ref", "y_ref_dot", "y_ref_ddot", "u_rl"};
  const int sizes[7] = {4, 2, 2, 2, 2, 2, 2};
  for (int i = 0; i < 7; ++i) {
    CHECK(block.get_input_port(i).get_name() == inputs[i]);
    CHECK(block.get_input_port(i).size() == sizes[i]);
  }
  REQUIRE(block.num_output_ports() == 4);
  CHECK(block.GetOutputPort("u").size() == 2);
  CHECK(block.GetOutputPort("correction").size() == 2);
  CHECK(block.GetOutputPort("activity").size() == 1);
  CHECK(block.GetOutputPort("intervention_rate").size() == 1);
  auto c = block.CreateDefaultContext();
  c->SetTime(2.5);
  for (int i = 0; i < 6; ++i) block.get_input_port(i).FixValue(c.get(), Eigen::VectorXd::Constant(sizes[i], 0.25));
  block.GetInputPort("y_ref_ddot").FixValue(c.get(), Eigen::Vector2d(0.0, -7.0));
  block.GetInputPort("u_rl").FixValue(c.get(), Eigen::Vector2d(0.5, 4.0));
  CHECK(block.GetOutputPort("u").Eval(*c) == Eigen::Vector2d(0.5, 1.0));
  CHECK(block.GetOutputPort("correction").Eval(*c) == Eigen::Vector2d(0.0, -3.0));
  CHECK(block.GetOutputPort("activity").Eval(*c)[0] == 1.0);
  CHECK(block.GetOutputPort("intervention_rate").Eval(*c)[0] == 3.0);
  CHECK(filter->last_time == 2.5);
  CHECK(filter->last_y_ref_ddot == -7.0);
  block.GetInputPort("u_rl").FixValue(c.get(), Eigen::Vector2d(0.5, -0.5));
  CHECK(block.GetOutputPort("activity").Eval(*c)[0] == 0.0);
  CHECK(block.GetOutputPort("intervention_rate").Eval(*c)[0] == 0.0);
}

TEST_CASE("NoSafetyFilter lets u_rl through, and bad filters are refused") {
  SafetyFilterBlock block(std::make_shared<NoSafetyFilter>(3, 1, 2));
  auto c = block.CreateDefaultContext();
  for (int i = 0; i < 6; ++i) block.get_input_port(i).FixValue(c.get(), Eigen::VectorXd::Ones(i == 0 ? 3 : 1));
  block.GetInputPort("u_rl").FixValue(c.get(), Eigen::Vector2d(-0.3, 0.7));
  CHECK(block.GetOutputPort("u").Eval(*c) == Eigen::Vector2d(-0.3, 0.7));
  CHECK(block.GetOutputPort("activity").Eval(*c)[0] == 0.0);
  CHECK_THROWS_WITH(SafetyFilterBlock(nullptr), Catch::Contains("null"));
  CHECK_THROWS_WITH(NoSafetyFilter(0, 1, 1), Catch::Contains("sizes must be >= 1"));
}

}  // namespace
}  // namespace safedock
