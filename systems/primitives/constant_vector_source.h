#pragma once
/// @file
/// ConstantVectorSource: outputs a constant vector.

#include <Eigen/Core>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Output "y" = value (a numeric parameter, so each context may change it).
class ConstantVectorSource final : public LeafSystem {
 public:
  /// A source of `value`.
  explicit ConstantVectorSource(const Eigen::VectorXd& value, std::string name = "");
  /// The parameter index of the value, for Context::get_mutable_numeric_parameter().
  int value_parameter() const { return value_; }

 private:
  int value_;
};

}  // namespace safedock
