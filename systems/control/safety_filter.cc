#include "safedock/systems/control/safety_filter.h"

#include <stdexcept>
#include <string>

namespace safedock {

NoSafetyFilter::NoSafetyFilter(int state_size, int output_size, int input_size)
    : n_(state_size), p_(output_size), m_(input_size) {
  if (n_ < 1 || p_ < 1 || m_ < 1) {
    throw std::invalid_argument("NoSafetyFilter: sizes must be >= 1, got state " + std::to_string(n_) + ", output " +
                                std::to_string(p_) + ", input " + std::to_string(m_));
  }
}

double NoSafetyFilter::Filter(const SafetyFilterInput& input, Eigen::Ref<Eigen::VectorXd> u) const {
  u = input.u_rl;
  return 0.0;
}

}  // namespace safedock
