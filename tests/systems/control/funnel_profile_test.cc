#include "safedock/systems/control/funnel_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/systems/control/funnel_function.h"

namespace safedock {
namespace {

// Random knots: times with gaps in [0.3, 3] s, phi in [0.5, 40].
FunnelProfile RandomProfile(std::mt19937_64& rng, int knots) {
  std::uniform_real_distribution<double> gap(0.3, 3.0), value(0.5, 40.0);
  std::vector<double> t{gap(rng)}, phi{value(rng)};
  for (int i = 1; i < knots; ++i) {
    t.push_back(t.back() + gap(rng));
    phi.push_back(value(rng));
  }
  return FunnelProfile(t, phi);
}

TEST_CASE("FunnelProfile interpolates its knots, holds outside and is monotone between knots") {
  const FunnelProfile p({1.0, 3.0, 4.0}, {2.0, 10.0, 5.0});
  CHECK(p.phi(1.0) == 2.0);
  CHECK(p.phi(3.0) == 10.0);
  CHECK(p.phi(4.0) == 5.0);
  CHECK(p.phi(-7.0) == 2.0);
  CHECK(p.phi(100.0) == 5.0);
  CHECK(p.phi_dot(0.5) == 0.0);
  CHECK(p.phi_ddot(8.0) == 0.0);
  // Midpoint of a smootherstep piece: S(1/2) = 1/2, S'(1/2) = 15/8, S''(1/2) = 0.
  CHECK(p.phi(2.0) == Approx(6.0).epsilon(1e-15));
  CHECK(p.phi_dot(2.0) == Approx(8.0 * 15.0 / 8.0 / 2.0).epsilon(1e-15));
  CHECK(p.phi_ddot(2.0) == Approx(0.0).margin(1e-12));
  double previous = p.phi(1.0);
  for (double t = 1.001; t <= 3.0; t += 0.001) {
    CHECK(p.phi(t) >= previous);
    previous = p.phi(t);
  }
}

TEST_CASE("FunnelProfile: analytic derivatives match central differences, C2 across knots") {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const FunnelProfile p = RandomProfile(rng, 6);
    const double t0 = p.times().front() - 1.0, t1 = p.times().back() + 1.0;
    for (double t = t0; t < t1; t += 0.0137) {
      const double h = 1e-5;
      INFO("trial " << trial << ", t = " << t);
      CHECK(p.phi_dot(t) == Approx((p.phi(t + h) - p.phi(t - h)) / (2 * h)).epsilon(1e-6).margin(1e-5));
      CHECK(p.phi_ddot(t) == Approx((p.phi_dot(t + h) - p.phi_dot(t - h)) / (2 * h)).epsilon(1e-6).margin(1e-4));
    }
    for (double knot : p.times()) {  // both sides of every knot agree in phi, phi', phi''
      const double e = 1e-9;
      CHECK(p.phi(knot - e) == Approx(p.phi(knot + e)).epsilon(1e-7));
      CHECK(p.phi_dot(knot - e) == Approx(p.phi_dot(knot + e)).margin(1e-6));
      CHECK(p.phi_ddot(knot - e) == Approx(p.phi_ddot(knot + e)).margin(1e-4));
    }
  }
}

TEST_CASE("FunnelProfile: the class conditions hold with the stated bounds (dense brute force)") {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const FunnelProfile p = RandomProfile(rng, 8);
    double lo = std::numeric_limits<double>::infinity(), hi = 0, d1 = 0, d2 = 0, lr = 0;
    for (double t = p.times().front() - 1.0; t < p.times().back() + 1.0; t += 1e-3) {
      lo = std::min(lo, p.phi(t));
      hi = std::max(hi, p.phi(t));
      d1 = std::max(d1, std::abs(p.phi_dot(t)));
      d2 = std::max(d2, std::abs(p.phi_ddot(t)));
      lr = std::max(lr, std::abs(p.phi_dot(t)) / p.phi(t));
    }
    INFO("trial " << trial);
    CHECK(lo > 0.0);  // positive, bounded away from zero
    CHECK(lo >= p.min_phi() * (1 - 1e-12));  // the grid misses the knots by < 1e-3 s: S is flat there
    CHECK(hi <= p.max_phi() * (1 + 1e-12));
    CHECK(lo == Approx(p.min_phi()).epsilon(1e-8));
    CHECK(hi == Approx(p.max_phi()).epsilon(1e-8));
    CHECK(d1 <= p.max_phi_dot_bound() * (1 + 1e-12));
    CHECK(d1 >= 0.999 * p.max_phi_dot_bound());  // the bound is attained (at a piece's midpoint)
    CHECK(d2 <= p.max_phi_ddot_bound() * (1 + 1e-12));
    CHECK(d2 >= 0.99 * p.max_phi_ddot_bound());
    CHECK(lr <= p.max_log_rate_bound() * (1 + 1e-12));
  }
}

TEST_CASE("FunnelProfile::MaxRadius is the brute-force maximum of 1/phi") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const FunnelProfile p = RandomProfile(rng, 5);
    const double span = p.times().back() + 1.0;
    const double a = span * u(rng), b = a + 2.0 * u(rng);
    double brute = 0.0;
    for (int k = 0; k <= 20000; ++k) brute = std::max(brute, 1.0 / p.phi(a + (b - a) * k / 20000.0));
    INFO("trial " << trial << " [" << a << ", " << b << "]");
    CHECK(p.MaxRadius(a, b) >= brute * (1 - 1e-14));
    CHECK(p.MaxRadius(a, b) == Approx(brute).epsilon(1e-9));
  }
}

TEST_CASE("LimitFunnelLogRate only tightens and meets the rate bound") {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const FunnelProfile raw = RandomProfile(rng, 12);
    const double kappa = 0.05 + 0.5 * (trial % 5);
    const std::vector<double> limited = LimitFunnelLogRate(raw.times(), raw.phis(), kappa);
    const FunnelProfile p(raw.times(), limited);
    INFO("trial " << trial << ", kappa " << kappa);
    CHECK(p.max_log_rate_bound() <= kappa * (1 + 1e-12));
    for (size_t i = 0; i < limited.size(); ++i) CHECK(limited[i] >= raw.phis()[i]);
    // Minimal: a knot raised is raised to exactly what a neighbour demands.
    for (size_t i = 0; i < limited.size(); ++i) {
      if (limited[i] == raw.phis()[i]) continue;
      bool binding = false;
      for (size_t j : {i - 1, i + 1}) {
        if (j >= limited.size()) continue;
        const double c = 1.0 + kappa * std::abs(raw.times()[std::max(i, j)] - raw.times()[std::min(i, j)]) / (15.0 / 8.0);
        binding = binding || limited[i] == Approx(limited[j] / c).epsilon(1e-12);
      }
      CHECK(binding);
    }
  }
  CHECK_THROWS_WITH(LimitFunnelLogRate({0.0, 1.0}, {1.0, 2.0}, 0.0), Catch::Contains("max_log_rate = 0"));
}

TEST_CASE("FunnelProfile refuses bad knots, naming index and value, and FunnelFunction::Profile evaluates it") {
  using Catch::Contains;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(FunnelProfile({}, {}), Contains("at least one knot"));
  CHECK_THROWS_WITH(FunnelProfile({0.0, 1.0}, {1.0}), Contains("2 knot times but 1 values"));
  CHECK_THROWS_WITH(FunnelProfile({0.0, 1.0}, {1.0, -2.0}), Contains("phi[1] = -2"));
  CHECK_THROWS_WITH(FunnelProfile({0.0, 1.0}, {1.0, nan}), Contains("phi[1] = nan"));
  CHECK_THROWS_WITH(FunnelProfile({0.0, nan}, {1.0, 1.0}), Contains("time[1] = nan is not finite"));
  CHECK_THROWS_WITH(FunnelProfile({0.0, 2.0, 2.0}, {1.0, 1.0, 1.0}), Contains("time[2] = 2 does not exceed"));
  const FunnelFunction f = FunnelFunction::Profile(FunnelProfile({0.0, 2.0}, {3.0, 30.0}));
  REQUIRE(f.profile() != nullptr);
  CHECK(f.phi(1.0) == Approx(16.5));
  CHECK(f.phi_dot(1.0) == Approx(27.0 * 15.0 / 16.0));
  CHECK(f.phi_ddot(1.0) == Approx(0.0).margin(1e-12));
  CHECK(f.radius(5.0) == Approx(1.0 / 30.0));
  CHECK(FunnelFunction::Constant(2.0).profile() == nullptr);
}

}  // namespace
}  // namespace safedock
