#pragma once
/// @file
/// DeriveSeed: independent random streams named by integers (run seed, iteration, environment, ...).

#include <cstdint>
#include <initializer_list>

namespace safedock::rl {

/// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A seed for the stream named by `path` (e.g. {run_seed, iteration, env, episode}):
/// the components are mixed in order, so different paths give unrelated seeds and
/// the same path always gives the same one, whatever else ran before.
constexpr std::uint64_t DeriveSeed(std::initializer_list<std::uint64_t> path) {
  std::uint64_t h = 0x6a09e667f3bcc909ULL;
  for (std::uint64_t p : path) h = SplitMix64(h ^ SplitMix64(p));
  return h;
}

}  // namespace safedock::rl
