#pragma once
/// @file
/// RunningMaximumSink: the largest value of each input element seen so far.

#include <string>

#include <Eigen/Core>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Records, for each element of input "u", the largest value at initialisation and
/// after every accepted step, and when it occurred. Stored in the context's scratch
/// storage; allocates nothing while simulating.
class RunningMaximumSink final : public LeafSystem {
 public:
  /// What has been seen in one context.
  struct Record {
    Eigen::VectorXd maximum;  ///< per element; -inf before the first sample
    Eigen::VectorXd time;     ///< when each maximum was seen [s]
  };
  /// A sink for vectors of `size` elements.
  explicit RunningMaximumSink(int size, std::string name = "");
  /// The maxima recorded in `context` (this sink's context).
  const Record& GetRecord(const Context& context) const;

 private:
  int record_;
};

}  // namespace safedock
