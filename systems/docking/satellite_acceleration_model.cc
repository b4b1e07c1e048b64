#include "safedock/systems/docking/satellite_acceleration_model.h"

#include <stdexcept>
#include <string>

namespace safedock {

SatelliteAccelerationModel::SatelliteAccelerationModel(const SatelliteParameters& parameters)
    : dynamics_(parameters) {}

void SatelliteAccelerationModel::Calc(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> drift,
                                      Eigen::Ref<Eigen::MatrixXd> input_matrix) const {
  if (x.size() != 18 || drift.size() != 9 || input_matrix.rows() != 9 || input_matrix.cols() != 9) {
    throw std::invalid_argument("SatelliteAccelerationModel::Calc: sizes " + std::to_string(x.size()) + ", " +
                                std::to_string(drift.size()) + ", " + std::to_string(input_matrix.rows()) + "x" +
                                std::to_string(input_matrix.cols()) + ", expected 18, 9, 9x9");
  }
  const Vector9d q = x.head<9>(), q_dot = x.tail<9>();
  drift = dynamics_.Acceleration(q, q_dot, Vector9d::Zero());
  input_matrix = dynamics_.InputMatrix(q);
}

}  // namespace safedock
