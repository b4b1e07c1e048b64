#include "safedock/systems/primitives/sampled_gaussian_noise.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"

namespace safedock {
namespace {

// The noise w = y - u held at time t.
Eigen::VectorXd NoiseAt(Simulator* sim, const SampledGaussianNoise& noise, const Eigen::VectorXd& u, double t) {
  sim->AdvanceTo(t);
  return noise.get_output_port(0).Eval(sim->get_context()) - u;
}

TEST_CASE("SampledGaussianNoise: the first draw is Box-Muller on the documented uniforms") {
  const Eigen::Vector3d sigma(0.5, 2.0, 3.0);
  SampledGaussianNoise noise(sigma, 0.1, 42, "noise");
  Simulator sim(noise);
  const Eigen::Vector3d u(1.0, -2.0, 0.25);
  noise.get_input_port(0).FixValue(&sim.get_mutable_context(), u);
  const Eigen::VectorXd w = NoiseAt(&sim, noise, u, 0.05);
  std::mt19937_64 rng(42);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double r1 = std::sqrt(-2.0 * std::log(1.0 - uniform())), a1 = 2.0 * M_PI * uniform();
  const double r2 = std::sqrt(-2.0 * std::log(1.0 - uniform())), a2 = 2.0 * M_PI * uniform();
  CHECK(w[0] == Approx(0.5 * r1 * std::cos(a1)).epsilon(1e-15));
  CHECK(w[1] == Approx(2.0 * r1 * std::sin(a1)).epsilon(1e-15));
  CHECK(w[2] == Approx(3.0 * r2 * std::cos(a2)).epsilon(1e-15));
}

TEST_CASE("SampledGaussianNoise: held between draws, with the stated mean, variance and independence") {
  const Eigen::Vector2d sigma(0.5, 2.0), u(1.0, -3.0);
  SampledGaussianNoise noise(sigma, 0.1, 7, "noise");
  Simulator sim(noise);
  noise.get_input_port(0).FixValue(&sim.get_mutable_context(), u);
  const int n = 20000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sum_sq = Eigen::Vector2d::Zero();
  double cross = 0.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd early = NoiseAt(&sim, noise, u, 0.1 * k + 0.01);
    const Eigen::VectorXd late = NoiseAt(&sim, noise, u, 0.1 * k + 0.09);
    REQUIRE(early == late);  // held over the period
    sum += early;
    sum_sq += early.cwiseAbs2();
    cross += early[0] * early[1];
  }
  for (int i = 0; i < 2; ++i) {
    const double mean = sum[i] / n, var = sum_sq[i] / n - mean * mean;
    // 5 standard errors: the mean's is sigma / sqrt(n), the variance's sigma^2 sqrt(2 / n).
    CHECK(std::abs(mean) < 5.0 * sigma[i] / std::sqrt(n));
    CHECK(std::abs(var / (sigma[i] * sigma[i]) - 1.0) < 5.0 * std::sqrt(2.0 / n));
  }
  CHECK(std::abs(cross / n / (sigma[0] * sigma[1])) < 5.0 / std::sqrt(n));  // uncorrelated
}

TEST_CASE("SampledGaussianNoise: a seed gives the same noise, another seed other noise") {
  const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(4, 1.0), u = Eigen::VectorXd::Zero(4);
  SampledGaussianNoise noise(sigma, 0.05, 0, "noise");
  auto run = [&](std::uint64_t seed) {
    Simulator sim(noise);
    noise.SetSeed(&sim.get_mutable_context(), seed);
    noise.get_input_port(0).FixValue(&sim.get_mutable_context(), u);
    return NoiseAt(&sim, noise, u, 1.02);
  };
  CHECK(run(3) == run(3));
  CHECK(run(3) != run(4));
}

TEST_CASE("SampledGaussianNoise: zero sigma passes the input, bad arguments are refused") {
  SampledGaussianNoise quiet(Eigen::VectorXd::Zero(2), 0.1, 1, "quiet");
  Simulator sim(quiet);
  const Eigen::Vector2d u(0.3, -0.7);
  quiet.get_input_port(0).FixValue(&sim.get_mutable_context(), u);
  CHECK(NoiseAt(&sim, quiet, u, 0.55) == Eigen::VectorXd::Zero(2));
  CHECK_THROWS_WITH(SampledGaussianNoise(Eigen::Vector2d(1.0, -1.0), 0.1), Catch::Contains("sigma[1] = -1"));
  CHECK_THROWS_WITH(SampledGaussianNoise(Eigen::Vector2d(1.0, NAN), 0.1), Catch::Contains("sigma[1] = nan"));
  CHECK_THROWS_WITH(SampledGaussianNoise(Eigen::Vector2d(1.0, 1.0), 0.0), Catch::Contains("period = 0"));
}

}  // namespace
}  // namespace safedock
