#pragma once
/// @file
/// OutputAccelerationModel: a plant's output acceleration as an affine function of its input.

#include <Eigen/Core>

namespace safedock {

/// The model a relative-degree-two safety filter needs: y_ddot = a(x) + G(x) u for
/// the plant state x (state_size), the output y (output_size) and the input u
/// (input_size), in the plant's units. Immutable; Calc() is const and thread-safe.
class OutputAccelerationModel {
 public:
  virtual ~OutputAccelerationModel() = default;

  /// Size n of the state.
  virtual int state_size() const = 0;
  /// Size p of the output.
  virtual int output_size() const = 0;
  /// Size m of the input.
  virtual int input_size() const = 0;
  /// Writes the drift a(x) (p) and the input matrix G(x) (p x m) at state `x` (n).
  virtual void Calc(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> drift,
                    Eigen::Ref<Eigen::MatrixXd> input_matrix) const = 0;

 protected:
  OutputAccelerationModel() = default;
  OutputAccelerationModel(const OutputAccelerationModel&) = default;
  OutputAccelerationModel& operator=(const OutputAccelerationModel&) = default;
};

}  // namespace safedock
