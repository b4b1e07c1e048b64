#pragma once
/// @file
/// SampledGaussianNoise: adds held Gaussian noise to a signal (a sampled sensor).

#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Output "y" = u + w for input "u" (n elements), where w is redrawn at t = k * period
/// (a periodic discrete update) and held in between: w_i = sigma_i z_i with z_i
/// independent standard normals. The normals come from the context's std::mt19937_64
/// through Box-Muller on uniforms spelled out as (rng() >> 11) 2^-53, so a seed gives
/// the same noise with every standard library. w = 0 before the first draw.
///
/// State: discrete state = w (n); abstract state 0 = the generator, seeded with the
/// constructor's seed in a default context (SetSeed() reseeds one context). "y"
/// depends directly on "u". No heap allocation per draw.
class SampledGaussianNoise final : public LeafSystem {
 public:
  /// Noise with standard deviations `sigma` (each finite and >= 0; units of u) drawn
  /// every `period` > 0 seconds. Throws std::invalid_argument otherwise.
  SampledGaussianNoise(const Eigen::VectorXd& sigma, double period, std::uint64_t seed = 0, std::string name = "");

  /// Reseeds the generator in `context` (this block's context). The held noise is not changed.
  void SetSeed(Context* context, std::uint64_t seed) const;
  /// Standard deviations, units of u.
  const Eigen::VectorXd& sigma() const { return sigma_; }
  /// Period of the draws [s].
  double period() const { return period_; }

 private:
  void Draw(Context* context) const;

  Eigen::VectorXd sigma_;
  double period_;
  int rng_ = -1;  // abstract state: std::mt19937_64
};

}  // namespace safedock
