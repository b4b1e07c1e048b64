#include "safedock/systems/control/trajectory_source.h"

#include <stdexcept>

namespace safedock {

namespace {

std::shared_ptr<const Trajectory> NotNull(std::shared_ptr<const Trajectory> trajectory) {
  if (!trajectory) throw std::invalid_argument("TrajectorySource: the trajectory is null");
  if (trajectory->size() < 0) throw std::invalid_argument("TrajectorySource: the trajectory has a negative size");
  return trajectory;
}

}  // namespace

TrajectorySource::TrajectorySource(std::shared_ptr<const Trajectory> trajectory, std::string name)
    : LeafSystem(std::move(name)), trajectory_(NotNull(std::move(trajectory))), n_(trajectory_->size()) {
  // [value; first derivative; second derivative] at the context's time.
  cache_ = DeclareCacheEntry("y_ref_and_derivatives", 3 * n_, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> v) {
    trajectory_->Evaluate(c.get_time(), v.segment(0, n_), v.segment(n_, n_), v.segment(2 * n_, n_));
  });
  const char* names[3] = {"y_ref", "y_ref_dot", "y_ref_ddot"};
  for (int k = 0; k < 3; ++k) {
    DeclareVectorOutputPort(
        names[k], n_,
        [this, k](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = EvalCacheEntry(c, cache_).segment(k * n_, n_); },
        OutputDependencies::None());
  }
}

}  // namespace safedock
