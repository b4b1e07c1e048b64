#pragma once
/// @file
/// Multiplier: element-wise product of vectors, or a scalar times a vector.

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Output "product": the element-wise product of inputs "u0", "u1", ... (kElementwise),
/// or input "scalar" (size 1) times input "vector" (kScalarTimesVector).
class Multiplier final : public LeafSystem {
 public:
  /// How the inputs are multiplied.
  enum class Mode { kElementwise, kScalarTimesVector };
  /// Element-wise product of `num_inputs` (>= 1) vectors of `size` elements.
  Multiplier(int num_inputs, int size, std::string name = "");
  /// Scalar times a vector of `size` elements.
  static std::unique_ptr<Multiplier> ScalarTimesVector(int size, std::string name = "");
  /// The mode.
  Mode mode() const { return mode_; }

 private:
  Multiplier(Mode mode, int num_inputs, int size, std::string name);
  Mode mode_;
};

}  // namespace safedock
