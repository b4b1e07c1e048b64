#pragma once
/// @file
/// Trajectory: a vector-valued function of time with its first two derivatives.

#include <Eigen/Core>

namespace safedock {

/// A twice differentiable (W^{2,inf}) vector function of time, y(t) in R^size(),
/// evaluated together with y'(t) and y''(t). Implementations are immutable after
/// construction: Evaluate() is const, thread-safe and allocates no memory, so that
/// a trajectory may be shared by many contexts and evaluated in per-step paths.
/// Units and frames are those of the signal the implementation describes.
class Trajectory {
 public:
  virtual ~Trajectory() = default;

  /// Number of elements of y(t).
  virtual int size() const = 0;
  /// Start of the time interval on which the trajectory is defined, seconds.
  virtual double start_time() const = 0;
  /// End of the time interval on which the trajectory is defined, seconds.
  virtual double end_time() const = 0;
  /// Writes y(t), dy/dt(t) and d^2y/dt^2(t) (each of size()) at time `t` (seconds).
  /// What happens outside [start_time(), end_time()] is up to the implementation
  /// (and documented by it). Throws std::invalid_argument if a size differs.
  virtual void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value,
                        Eigen::Ref<Eigen::VectorXd> first_derivative,
                        Eigen::Ref<Eigen::VectorXd> second_derivative) const = 0;

 protected:
  Trajectory() = default;
  Trajectory(const Trajectory&) = default;
  Trajectory& operator=(const Trajectory&) = default;
};

}  // namespace safedock
