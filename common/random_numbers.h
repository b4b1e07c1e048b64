#pragma once
/// @file
/// Random numbers spelled out: the same values for a seed with every standard library.

#include <cmath>
#include <cstdint>
#include <random>
#include <utility>

namespace safedock {

/// A double uniform in [0, 1) from the top 53 bits of one draw: (rng() >> 11) 2^-53.
inline double UniformUnit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Two independent standard normals from two UniformUnit draws u1, u2 (Box-Muller):
/// r = sqrt(-2 ln(1 - u1)), (r cos(2 pi u2), r sin(2 pi u2)).
inline std::pair<double, double> StandardNormalPair(std::mt19937_64& rng) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double radius = std::sqrt(-2.0 * std::log(1.0 - UniformUnit(rng)));
  const double angle = kTwoPi * UniformUnit(rng);
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

/// SplitMix64's finaliser: a well-mixed 64-bit value of `z`, for seeds derived from
/// seeds (streams that must not overlap).
inline std::uint64_t SplitMix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace safedock
