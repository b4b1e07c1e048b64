#include "safedock/systems/control/zero_policy.h"

#include <random>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("ZeroPolicy acts with zeros and draws nothing") {
  const ZeroPolicy p(4, 3);
  const Policy& policy = p;  // through the interface
  CHECK(policy.observation_size() == 4);
  CHECK(policy.action_size() == 3);
  std::mt19937_64 rng(7), untouched(7);
  Eigen::VectorXd action = Eigen::VectorXd::Constant(3, 9.0);
  policy.Act(Eigen::Vector4d(1, 2, 3, 4), rng, action);
  CHECK(action == Eigen::VectorXd::Zero(3));
  CHECK(rng == untouched);
  Eigen::VectorXd wrong(2);
  CHECK_THROWS_WITH(policy.Act(Eigen::Vector4d::Zero(), rng, wrong), Catch::Contains("action of size 2"));
  CHECK_THROWS_AS(ZeroPolicy(-1, 2), std::invalid_argument);
}

}  // namespace
}  // namespace safedock
