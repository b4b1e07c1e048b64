#pragma once
/// @file
/// UniformRandomPolicy: actions drawn uniformly from a box.

#include <Eigen/Core>

#include "safedock/systems/control/policy.h"

namespace safedock {

/// Ignores the observation and draws each action element independently and
/// uniformly from [lower_i, upper_i] (half-open up to rounding): a_i = lower_i + u_i (upper_i - lower_i) with
/// u_i = (rng() >> 11) * 2^-53, one draw of the generator per element in order. The
/// mapping is spelled out (rather than std::uniform_real_distribution) so that a
/// seed gives the same actions with every standard library. An exploration baseline.
class UniformRandomPolicy final : public Policy {
 public:
  /// A policy for observations of `observation_size` (>= 0) elements and actions in
  /// the box [lower, upper] (same sizes, finite, lower <= upper element-wise; units
  /// of the action). Throws std::invalid_argument otherwise.
  UniformRandomPolicy(int observation_size, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  /// Number of elements of an observation.
  int observation_size() const override { return observation_size_; }
  /// Number of elements of an action (the size of the box).
  int action_size() const override { return static_cast<int>(lower_.size()); }
  /// Draws an action uniformly from the box.
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
           Eigen::Ref<Eigen::VectorXd> action) const override;
  /// The box's lower corner.
  const Eigen::VectorXd& lower() const { return lower_; }
  /// The box's upper corner.
  const Eigen::VectorXd& upper() const { return upper_; }

 private:
  int observation_size_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace safedock
