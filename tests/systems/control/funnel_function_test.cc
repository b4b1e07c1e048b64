#include "safedock/systems/control/funnel_function.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("FunnelFunction::Constant: the seed's 8/pi, phi_dot = 0") {
  const FunnelFunction f = FunnelFunction::Constant(8.0 / std::numbers::pi);
  for (double t : {0.0, 3.0, 60.0}) {
    CHECK(f.phi(t) == 8.0 / std::numbers::pi);
    CHECK(f.phi_dot(t) == 0.0);
    CHECK(f.radius(t) == Approx(std::numbers::pi / 8.0).epsilon(1e-15));
  }
  const FunnelFunction copy = f;  // a value type
  CHECK(copy.phi(1.0) == f.phi(1.0));
}

TEST_CASE("FunnelFunction::ExponentiallyShrinking: radius r0 at 0, tends to r_inf, phi_dot matches differences") {
  const double r0 = 2.0, r_inf = 0.1, c = 0.7;
  const FunnelFunction f = FunnelFunction::ExponentiallyShrinking(r0, r_inf, c);
  CHECK(f.radius(0.0) == Approx(r0).epsilon(1e-15));
  CHECK(f.phi(0.0) == Approx(1.0 / r0).epsilon(1e-15));
  CHECK(f.radius(100.0) == Approx(r_inf).epsilon(1e-12));
  // Radius at t = 1/c is (r0 - r_inf)/e + r_inf.
  CHECK(f.radius(1.0 / c) == Approx((r0 - r_inf) / std::exp(1.0) + r_inf).epsilon(1e-14));
  double previous = f.radius(0.0);
  for (double t = 0.05; t < 20.0; t += 0.05) {
    CHECK(f.radius(t) < previous);  // strictly shrinking
    previous = f.radius(t);
    const double h = 1e-4;  // roundoff ~ 1e-16 phi / h, truncation ~ h^2 |phi'''|
    const double fd = (f.phi(t + h) - f.phi(t - h)) / (2 * h);
    INFO("t = " << t);
    CHECK(f.phi_dot(t) == Approx(fd).epsilon(1e-6).margin(1e-10));
    CHECK(f.phi_dot(t) > 0.0);
  }
  // c = 0 is a constant funnel of radius r0; r0 = r_inf too.
  CHECK(FunnelFunction::ExponentiallyShrinking(2.0, 0.5, 0.0).radius(7.0) == Approx(2.0));
  CHECK(FunnelFunction::ExponentiallyShrinking(0.5, 0.5, 3.0).radius(7.0) == Approx(0.5));
  CHECK(FunnelFunction::ExponentiallyShrinking(0.5, 0.5, 3.0).phi_dot(7.0) == 0.0);
}

TEST_CASE("FunnelFunction rejects invalid parameters, naming them and their values") {
  using Catch::Contains;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(FunnelFunction::Constant(0.0), std::invalid_argument);
  CHECK_THROWS_WITH(FunnelFunction::Constant(-1.5), Contains("phi = -1.5"));
  CHECK_THROWS_WITH(FunnelFunction::Constant(nan), Contains("phi"));
  CHECK_THROWS_WITH(FunnelFunction::ExponentiallyShrinking(1.0, 0.0, 1.0), Contains("r_inf = 0"));
  CHECK_THROWS_WITH(FunnelFunction::ExponentiallyShrinking(1.0, -2.0, 1.0), Contains("r_inf = -2"));
  CHECK_THROWS_WITH(FunnelFunction::ExponentiallyShrinking(0.5, 1.0, 1.0), Contains("r0 = 0.5"));
  CHECK_THROWS_WITH(FunnelFunction::ExponentiallyShrinking(2.0, 1.0, -0.25), Contains("c = -0.25"));
  CHECK_THROWS_WITH(FunnelFunction::ExponentiallyShrinking(nan, 1.0, 1.0), Contains("r0"));
  CHECK_THROWS_AS(FunnelFunction::ExponentiallyShrinking(1.0, 1.0, nan), std::invalid_argument);
  CHECK_THROWS_WITH(FunnelFunction::Custom(nullptr, [](double) { return 0.0; }), Contains("phi is empty"));
  CHECK_THROWS_WITH(FunnelFunction::Custom([](double) { return 1.0; }, nullptr), Contains("phi_dot is empty"));
}

TEST_CASE("FunnelFunction::Custom calls the given functions") {
  const FunnelFunction f =
      FunnelFunction::Custom([](double t) { return 1.0 + t * t; }, [](double t) { return 2.0 * t; });
  CHECK(f.phi(2.0) == 5.0);
  CHECK(f.phi_dot(2.0) == 4.0);
  CHECK(f.radius(2.0) == 0.2);
}

}  // namespace
}  // namespace safedock
