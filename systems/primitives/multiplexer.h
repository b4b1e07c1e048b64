#pragma once
/// @file
/// Multiplexer: concatenates its inputs.

#include <vector>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Output "y" = (u0, u1, ...), inputs "u0", "u1", ... of the given sizes.
class Multiplexer final : public LeafSystem {
 public:
  /// One input per entry of `sizes`.
  explicit Multiplexer(const std::vector<int>& sizes, std::string name = "");
};

}  // namespace safedock
