#pragma once
/// @file
/// Policy: the interface of a (learned) control policy, observation -> action.

#include <random>

#include <Eigen/Core>

namespace safedock {

/// A stochastic or deterministic map from an observation to an action. Immutable
/// after construction: Act() is const and thread-safe; randomness comes only from
/// the caller's generator (which lives in the caller's Context), so one Policy can
/// serve many contexts and threads. Act() should not allocate (it runs once per
/// sampling period of a SampledPolicy).
class Policy {
 public:
  virtual ~Policy() = default;

  /// Number of elements of an observation.
  virtual int observation_size() const = 0;
  /// Number of elements of an action.
  virtual int action_size() const = 0;
  /// Writes the action for `observation` (size observation_size()) into `action`
  /// (size action_size()), drawing any randomness from `rng`. Throws
  /// std::invalid_argument if a size differs.
  virtual void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
                   Eigen::Ref<Eigen::VectorXd> action) const = 0;

 protected:
  Policy() = default;
  Policy(const Policy&) = default;
  Policy& operator=(const Policy&) = default;
  /// Throws std::invalid_argument naming `who` unless the sizes match this policy's.
  void CheckSizes(const char* who, Eigen::Index observation, Eigen::Index action) const;
};

}  // namespace safedock
