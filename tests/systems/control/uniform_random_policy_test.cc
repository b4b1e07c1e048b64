#include "safedock/systems/control/uniform_random_policy.h"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("UniformRandomPolicy: actions lie in the box, are uniform, and follow the documented draw") {
  const Eigen::Vector3d lower(-0.75, 0.0, 10.0), upper(0.75, 0.15, 10.5);
  const UniformRandomPolicy p(2, lower, upper);
  CHECK(p.observation_size() == 2);
  CHECK(p.action_size() == 3);
  std::mt19937_64 rng(42), reference(42);
  Eigen::VectorXd a(3);
  const int n = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), lo = upper, hi = lower;
  for (int k = 0; k < n; ++k) {
    p.Act(Eigen::Vector2d(k, -k), rng, a);  // the observation is ignored
    for (int i = 0; i < 3; ++i) {
      REQUIRE(a[i] >= lower[i]);
      REQUIRE(a[i] <= upper[i]);
      // The documented draw: u = (rng() >> 11) 2^-53, a = lower + u (upper - lower).
      const double u = std::ldexp(static_cast<double>(reference() >> 11), -53);
      REQUIRE(a[i] == Approx(lower[i] + u * (upper[i] - lower[i])).epsilon(1e-15).margin(1e-15));
    }
    sum += a;
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(a);
  }
  // Mean of U(l, u) is (l + u)/2 with standard error (u - l)/sqrt(12 n); allow 5.
  for (int i = 0; i < 3; ++i) {
    const double width = upper[i] - lower[i];
    CHECK(std::abs(sum[i] / n - 0.5 * (lower[i] + upper[i])) < 5 * width / std::sqrt(12.0 * n));
    CHECK(lo[i] - lower[i] < 1e-3 * width);  // reaches both ends of the box
    CHECK(upper[i] - hi[i] < 1e-3 * width);
  }
}

TEST_CASE("UniformRandomPolicy: a degenerate box gives its point, and bad boxes are rejected") {
  std::mt19937_64 rng(1);
  Eigen::VectorXd a(1);
  UniformRandomPolicy(0, Eigen::VectorXd::Constant(1, 0.3), Eigen::VectorXd::Constant(1, 0.3))
      .Act(Eigen::VectorXd(0), rng, a);
  CHECK(a[0] == 0.3);
  using Catch::Contains;
  CHECK_THROWS_WITH(UniformRandomPolicy(1, Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0)), Contains("at i = 1"));
  CHECK_THROWS_WITH(UniformRandomPolicy(1, Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)),
                    Contains("lower has size 2 but upper has size 3"));
  CHECK_THROWS_AS(UniformRandomPolicy(1, Eigen::VectorXd::Constant(1, -std::numeric_limits<double>::infinity()),
                                      Eigen::VectorXd::Constant(1, 0.0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(UniformRandomPolicy(-1, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)), std::invalid_argument);
  const UniformRandomPolicy p(2, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
  CHECK_THROWS_WITH(p.Act(Eigen::VectorXd::Zero(3), rng, a), Contains("observation of size 3"));
}

}  // namespace
}  // namespace safedock
