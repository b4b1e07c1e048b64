#pragma once
/// @file
/// Adder: the sum of its inputs.

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Output "sum" = u0 + u1 + ... for `num_inputs` inputs "u0", "u1", ... of `size`.
class Adder final : public LeafSystem {
 public:
  /// An adder of `num_inputs` (>= 1) vectors of `size` elements.
  Adder(int num_inputs, int size, std::string name = "");
};

}  // namespace safedock
