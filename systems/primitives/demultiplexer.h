#pragma once
/// @file
/// Demultiplexer: splits its input into consecutive pieces.

#include <vector>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Input "u" of size sum(sizes); outputs "y0", "y1", ... its consecutive pieces.
class Demultiplexer final : public LeafSystem {
 public:
  /// One output per entry of `sizes`.
  explicit Demultiplexer(const std::vector<int>& sizes, std::string name = "");
};

}  // namespace safedock
