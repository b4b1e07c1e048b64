#include "safedock/systems/primitives/clock.h"

#include <cmath>
#include <stdexcept>

namespace safedock {

namespace {

double CheckedScale(double scale) {
  if (!std::isfinite(scale)) {
    throw std::invalid_argument("Clock: the scale must be finite, got " + std::to_string(scale));
  }
  return scale;
}

}  // namespace

Clock::Clock(double scale, std::string name) : LeafSystem(std::move(name)), scale_(CheckedScale(scale)) {
  DeclareVectorOutputPort(
      "time", 1, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y[0] = scale_ * c.get_time(); },
      OutputDependencies::None());
}

}  // namespace safedock
