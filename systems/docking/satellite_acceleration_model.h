#pragma once
/// @file
/// SatelliteAccelerationModel: the satellite's q_ddot = a(q, q_dot) + B(q) u for model-based filters.

#include "safedock/systems/control/output_acceleration_model.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {

/// The satellite with its arm as an OutputAccelerationModel: state x = (q, q_dot)
/// (18), output y = q (9), input u (9); a(x) = SatelliteDynamics::Acceleration(q,
/// q_dot, 0) and G(x) = SatelliteDynamics::InputMatrix(q) (docs/model.md).
class SatelliteAccelerationModel final : public OutputAccelerationModel {
 public:
  /// For the plant with `parameters` (the seed's by default).
  explicit SatelliteAccelerationModel(const SatelliteParameters& parameters = SatelliteParameters{});

  int state_size() const override { return 18; }
  int output_size() const override { return 9; }
  int input_size() const override { return 9; }
  void Calc(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> drift,
            Eigen::Ref<Eigen::MatrixXd> input_matrix) const override;

 private:
  SatelliteDynamics dynamics_;
};

}  // namespace safedock
